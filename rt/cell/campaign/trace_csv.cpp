#include "rt/cell/campaign/trace_csv.hpp"

#include <charconv>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace rac::cell {
namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4f", v);
  return buf;
}

double parse_number(const std::string& text, const std::string& where) {
  double v = 0;
  const auto* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (ec != std::errc() || ptr != end) throw TraceError(where + ": not a number: \"" + text + "\"");
  return v;
}

}  // namespace

const std::vector<std::string>& trace_columns() {
  static const std::vector<std::string> columns{
      "step",   "time_s", "motion", "fx0", "fy0", "fz0", "mx0",      "my0",     "mz0",
      "fx1",    "fy1",    "fz1",    "mx1", "my1", "mz1", "f_before", "f_after", "decision",
      "reason", "x",      "y",      "z",   "rx",  "ry",  "rz",       "contact"};
  return columns;
}

std::string csv_field(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string trace_csv(const InsertionReport& ins) {
  std::string csv;
  for (const auto& c : trace_columns()) csv += (csv.empty() ? "" : ",") + c;
  csv += "\n";
  for (const auto& s : ins.steps) {
    std::vector<std::string> row{std::to_string(s.step), number(s.time_s), csv_field(s.motion)};
    for (double v : s.before) row.push_back(number(v));
    for (double v : s.after) row.push_back(number(v));
    row.push_back(number(s.f_before));
    row.push_back(number(s.f_after));
    row.push_back(csv_field(s.decision));
    row.push_back(csv_field(s.reason));
    for (double v : s.pose) row.push_back(number(v));
    row.push_back(csv_field(s.contact_state));
    for (std::size_t k = 0; k < row.size(); ++k) csv += (k ? "," : "") + row[k];
    csv += "\n";
  }
  return csv;
}

std::vector<std::vector<std::string>> parse_csv(std::string_view text, const std::string& source,
                                                std::vector<int>* first_lines) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string field;
  bool quoted = false, was_quoted = false;
  int line = 1, row_line = 1;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        if (c == '\n') ++line;
        field += c;
      }
    } else if (c == '"') {
      if (!field.empty() || was_quoted) {
        throw TraceError(source + ":" + std::to_string(line) + ": stray quote inside a field");
      }
      quoted = was_quoted = true;
    } else if (c == ',' || c == '\n') {
      row.push_back(std::move(field));
      field.clear();
      was_quoted = false;
      if (c == '\n') {
        rows.push_back(std::move(row));
        row.clear();
        if (first_lines != nullptr) first_lines->push_back(row_line);
        row_line = ++line;
      }
    } else if (c != '\r') {
      if (was_quoted) {
        throw TraceError(source + ":" + std::to_string(line) + ": text after a closing quote");
      }
      field += c;
    }
  }
  if (quoted) throw TraceError(source + ": unterminated quoted field");
  if (!field.empty() || !row.empty()) {
    row.push_back(std::move(field));
    rows.push_back(std::move(row));
    if (first_lines != nullptr) first_lines->push_back(row_line);
  }
  return rows;
}

std::vector<StepTrace> load_trace(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw TraceError(file.string() + ": cannot open trace");
  std::ostringstream text;
  text << in.rdbuf();
  std::vector<int> lines;
  const auto rows = parse_csv(text.str(), file.string(), &lines);
  if (rows.empty() || rows.front() != trace_columns()) {
    throw TraceError(file.string() + ":1: not a trace (header differs from " +
                     std::to_string(trace_columns().size()) + " columns step,...,contact)");
  }
  std::vector<StepTrace> steps;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const auto& f = rows[r];
    const std::string where = file.string() + ":" + std::to_string(lines[r]);
    if (f.size() != trace_columns().size()) {
      throw TraceError(where + ": " + std::to_string(f.size()) + " fields, the header has " +
                       std::to_string(trace_columns().size()));
    }
    StepTrace s;
    s.step = static_cast<int>(parse_number(f[0], where + ": step"));
    s.time_s = parse_number(f[1], where + ": time_s");
    s.motion = f[2];
    for (std::size_t k = 0; k < 6; ++k) {
      s.before[k] = parse_number(f[3 + k], where + ": " + trace_columns()[3 + k]);
      s.after[k] = parse_number(f[9 + k], where + ": " + trace_columns()[9 + k]);
      s.pose[k] = parse_number(f[19 + k], where + ": " + trace_columns()[19 + k]);
    }
    s.f_before = parse_number(f[15], where + ": f_before");
    s.f_after = parse_number(f[16], where + ": f_after");
    s.decision = f[17];
    s.reason = f[18];
    s.contact_state = f[25];
    steps.push_back(std::move(s));
  }
  return steps;
}

std::filesystem::path trace_file(const std::filesystem::path& dir, int index) {
  char name[64];
  std::snprintf(name, sizeof name, "insertion-%03d.csv", index);
  return dir / name;
}

}  // namespace rac::cell
