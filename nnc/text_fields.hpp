#pragma once
// Strict little parsers for the NNC's text files (CSV data, knowledge bases): split a line on
// commas, trim blanks, read a number that must fill the whole field. Not real-time (they
// allocate); they never throw: they return nullopt and let the caller name file:line.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rac::nnc::text {

/// The fields of a comma-separated line, each trimmed of spaces and tabs.
std::vector<std::string_view> split_fields(std::string_view line);

/// Trims spaces, tabs and a trailing '\r'.
std::string_view trim(std::string_view s) noexcept;

/// A decimal number filling the whole field ("0", "0.2", "1.0", "1e-3"); nullopt for an empty
/// field, trailing characters, or a value that is not finite (nan, inf are refused).
std::optional<double> parse_double(std::string_view field) noexcept;

/// A non-negative decimal integer filling the whole field that fits in 32 bits.
std::optional<std::uint32_t> parse_uint32(std::string_view field) noexcept;

/// The shortest text that reads back as exactly the same double (std::to_chars).
std::string format_double(double value);

/// A field quoted for an error message, cut to 40 characters with non-printing bytes escaped.
std::string quote(std::string_view field);

/// Splits a text into lines on '\n' (a trailing '\r' stays for trim()); the last line may lack
/// its '\n'. `ended_with_newline` tells whether the text's last line was terminated.
std::vector<std::string_view> split_lines(std::string_view text, bool* ended_with_newline);

}  // namespace rac::nnc::text
