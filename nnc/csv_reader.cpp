#include "nnc/csv_reader.hpp"

#include <fstream>
#include <sstream>

#include "nnc/errors.hpp"
#include "nnc/text_fields.hpp"

namespace rac::nnc {
namespace {
constexpr std::size_t kMaxLine = std::size_t{64} * 1024;

[[noreturn]] void fail(const CsvTable& t, std::size_t line, const std::string& reason) {
  throw CsvError(t.file, line, reason);
}

void require_rows(const CsvTable& t) {
  if (t.rows.empty()) fail(t, 0, "no data rows (only comments or empty lines)");
}

void require_width(const CsvTable& t, const CsvRow& row, std::size_t width) {
  if (row.fields.size() != width) {
    fail(t, row.line,
         "row has " + std::to_string(row.fields.size()) + " fields, expected " +
             std::to_string(width) + " like line " + std::to_string(t.rows.front().line));
  }
}

double unit_value(const CsvTable& t, const CsvRow& row, std::size_t i) {
  const auto v = text::parse_double(row.fields[i]);
  if (!v) {
    fail(t, row.line,
         "field " + std::to_string(i + 1) + " is not a number: " + text::quote(row.fields[i]));
  }
  if (*v < 0.0 || *v > 1.0) {
    fail(t, row.line,
         "field " + std::to_string(i + 1) + " is " + row.fields[i] + ", outside [0, 1]");
  }
  return *v;
}
}  // namespace

CsvTable read_csv(std::string_view text, const std::string& file_name) {
  CsvTable table{file_name, {}};
  const auto lines = text::split_lines(text, nullptr);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string_view raw = lines[i];
    if (raw.find('\0') != std::string_view::npos) fail(table, i + 1, "NUL byte in a text file");
    if (raw.size() > kMaxLine) fail(table, i + 1, "line longer than 64 KiB");
    const std::string_view line = text::trim(raw);
    if (line.empty() || line.front() == '#') continue;
    CsvRow row{i + 1, {}};
    for (const auto f : text::split_fields(line)) row.fields.emplace_back(f);
    table.rows.push_back(std::move(row));
  }
  return table;
}

CsvTable read_csv_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CsvError(path, 0, "cannot open the file");
  std::ostringstream contents;
  contents << in.rdbuf();
  return read_csv(contents.str(), path);
}

Eigen::MatrixXd parse_binary_rows(const CsvTable& t) {
  require_rows(t);
  const std::size_t width = t.rows.front().fields.size();
  Eigen::MatrixXd out(static_cast<Eigen::Index>(width), static_cast<Eigen::Index>(t.rows.size()));
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const CsvRow& row = t.rows[r];
    require_width(t, row, width);
    bool any = false;
    for (std::size_t i = 0; i < width; ++i) {
      const std::string& f = row.fields[i];
      if (f != "0" && f != "1") {
        fail(t, row.line,
             "field " + std::to_string(i + 1) + " is " + text::quote(f) + ", expected 0 or 1");
      }
      any = any || f == "1";
      out(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(r)) = f == "1" ? 1.0 : 0.0;
    }
    if (!any) fail(t, row.line, "row has no 1 (ART-1 cannot code an empty pattern)");
  }
  return out;
}

LabelledRows parse_labelled_rows(const CsvTable& t, Eigen::Index features) {
  require_rows(t);
  const CsvRow& first = t.rows.front();
  if (features < 0) {
    if (first.fields.size() < 2) {
      fail(t, first.line, "row needs at least one input value and a label");
    }
    features = static_cast<Eigen::Index>(first.fields.size()) - 1;
  }
  const auto width = static_cast<std::size_t>(features) + 1;
  LabelledRows out;
  out.inputs.resize(features, static_cast<Eigen::Index>(t.rows.size()));
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const CsvRow& row = t.rows[r];
    if (row.fields.size() != width) {
      fail(t, row.line,
           "row has " + std::to_string(row.fields.size()) + " fields, expected " +
               std::to_string(width) + " (" + std::to_string(features) + " inputs and a label)");
    }
    for (std::size_t i = 0; i + 1 < width; ++i) {
      out.inputs(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(r)) =
          unit_value(t, row, i);
    }
    if (row.fields.back().empty()) fail(t, row.line, "empty label in the last field");
    out.labels.push_back(row.fields.back());
    out.lines.push_back(row.line);
  }
  return out;
}

}  // namespace rac::nnc
