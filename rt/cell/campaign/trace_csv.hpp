#pragma once
// The per-insertion trace CSV (traces/insertion-NNN.csv): one row per step, RFC 4180 quoting
// (a field with a comma, quote or line break is quoted, quotes doubled), so Python's csv
// module, pandas or any strict reader sees the same number of fields on every row.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "rt/cell/campaign/campaign_report.hpp"

namespace rac::cell {

/// The header row's column names, in order.
[[nodiscard]] const std::vector<std::string>& trace_columns();

/// One CSV field, quoted when it must be.
[[nodiscard]] std::string csv_field(std::string_view text);

/// The whole CSV text (header and one row per step) of one insertion.
[[nodiscard]] std::string trace_csv(const InsertionReport& insertion);

/// A trace file that does not read back: the message names the file, the line and the column.
class TraceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Splits CSV text into rows of fields (RFC 4180). `source` names the text in errors; when
/// `first_lines` is given it receives each row's first line number (a quoted line break makes
/// a row span several). @throw TraceError on an unterminated quote or a stray quote
[[nodiscard]] std::vector<std::vector<std::string>> parse_csv(
    std::string_view text, const std::string& source, std::vector<int>* first_lines = nullptr);

/// Reads a trace file back into steps. @throw TraceError (missing file, wrong header, a row
/// with another field count, a number that is not one)
[[nodiscard]] std::vector<StepTrace> load_trace(const std::filesystem::path& file);

/// The trace file of insertion `index` in `dir` ("insertion-007.csv").
[[nodiscard]] std::filesystem::path trace_file(const std::filesystem::path& dir, int index);

}  // namespace rac::cell
