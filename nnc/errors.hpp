#pragma once
// Exceptions of the NNC layer. They are thrown only outside real-time work (construction,
// parameter checks, file and CSV parsing, the command-line tool); the per-step calls
// (predict, train_one, observe) report problems through [[nodiscard]] status values instead.
#include <cstddef>
#include <stdexcept>
#include <string>

namespace rac::nnc {

/// Base of every NNC exception.
class NncError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A network or learning parameter outside its range (names the parameter and its range).
class ParameterError : public NncError {
 public:
  using NncError::NncError;
};

/// An input vector the networks refuse: wrong dimension, NaN/inf, a value outside [0, 1]
/// (Fuzzy ART) or not exactly 0/1 (ART-1). The message names the element and the value.
class InputError : public NncError {
 public:
  using NncError::NncError;
};

/// A text file (CSV data, knowledge base) that cannot be read. what() is
/// "FILE:LINE: reason"; line 0 means the file as a whole (cannot open, empty, ...).
class FileFormatError : public NncError {
 public:
  FileFormatError(std::string file, std::size_t line, std::string reason)
      : NncError(file + ":" + std::to_string(line) + ": " + reason),
        file_(std::move(file)),
        line_(line),
        reason_(std::move(reason)) {}
  [[nodiscard]] const std::string& file() const noexcept { return file_; }
  [[nodiscard]] std::size_t line() const noexcept { return line_; }
  [[nodiscard]] const std::string& reason() const noexcept { return reason_; }

 private:
  std::string file_;
  std::size_t line_;
  std::string reason_;
};

/// A knowledge-base file that is corrupted, truncated or hand-broken, or cannot be written.
class KnowledgeBaseError : public FileFormatError {
 public:
  using FileFormatError::FileFormatError;
};

/// A CSV data file (tool input) with a malformed row.
class CsvError : public FileFormatError {
 public:
  using FileFormatError::FileFormatError;
};

}  // namespace rac::nnc
