#pragma once
// The CSV data files of the command-line tool: rows of comma-separated fields, `#` comment
// lines and empty lines skipped. Every error names "FILE:LINE: what is wrong" (CsvError).
// Not real-time (allocates); used by the tool, the tests and the fuzzer.
#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace rac::nnc {

struct CsvRow {
  std::size_t line = 0;             ///< 1-based line number in the file
  std::vector<std::string> fields;  ///< trimmed fields
};

struct CsvTable {
  std::string file;  ///< the name errors use
  std::vector<CsvRow> rows;
};

/// Splits text into data rows. @throw CsvError for a NUL byte or a line longer than 64 KiB.
CsvTable read_csv(std::string_view text, const std::string& file_name);
/// Reads a file. @throw CsvError (line 0) if it cannot be read, or as read_csv().
CsvTable read_csv_file(const std::string& path);

/// ART-1 rows: every field 0 or 1, the same count on every row, at least one 1 per row.
/// @return features x rows, one column per row. @throw CsvError (empty file, bad value, ...).
Eigen::MatrixXd parse_binary_rows(const CsvTable& table);

struct LabelledRows {
  Eigen::MatrixXd inputs;           ///< features x rows, values in [0, 1]
  std::vector<std::string> labels;  ///< the last field of each row, verbatim
  std::vector<std::size_t> lines;   ///< line number of each row
};

/// Fuzzy ARTMAP rows: input values in [0, 1] then a label. @param features expected input
/// count, or -1 to take it from the first row. @throw CsvError.
LabelledRows parse_labelled_rows(const CsvTable& table, Eigen::Index features = -1);

}  // namespace rac::nnc
