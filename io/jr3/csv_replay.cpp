#include "io/jr3/csv_replay.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <utility>

namespace rac::jr3 {
namespace {
constexpr const char* kHeader = "t,fx,fy,fz,mx,my,mz";
constexpr const char* kFields[] = {"t", "fx", "fy", "fz", "mx", "my", "mz"};

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

double parse_field(const std::string& text, const std::string& where, int field) {
  const std::string t = trim(text);
  double v = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || ec != std::errc() || end != t.data() + t.size() || !std::isfinite(v)) {
    throw CsvError(where + ": field '" + kFields[field] + "' is not a finite number: '" + t + "'");
  }
  return v;
}

TimedWrench parse_row(const std::string& line, const std::string& where) {
  std::stringstream ss(line);
  std::string cell;
  TimedWrench row;
  int field = 0;
  while (std::getline(ss, cell, ',')) {
    if (field >= 7) throw CsvError(where + ": more than 7 fields");
    const double v = parse_field(cell, where, field);
    if (field == 0) {
      row.t = v;
    } else {
      row.wrench[field - 1] = v;
    }
    ++field;
  }
  if (field != 7)
    throw CsvError(where + ": expected 7 fields (t,fx,fy,fz,mx,my,mz), got " +
                   std::to_string(field));
  return row;
}
}  // namespace

std::vector<TimedWrench> load_wrench_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw CsvError(path + ": cannot open for reading");
  std::vector<TimedWrench> rows;
  std::string line;
  int number = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++number;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const std::string where = path + ":" + std::to_string(number);
    if (!header) {
      std::string compact;
      std::remove_copy(t.begin(), t.end(), std::back_inserter(compact), ' ');
      if (compact != kHeader)
        throw CsvError(where + ": header must be '" + kHeader + "', got '" + t + "'");
      header = true;
      continue;
    }
    TimedWrench row = parse_row(t, where);
    if (!rows.empty() && row.t <= rows.back().t) {
      throw CsvError(where + ": field 't' must increase (" + std::to_string(row.t) + " after " +
                     std::to_string(rows.back().t) + ")");
    }
    rows.push_back(row);
  }
  if (!header) throw CsvError(path + ": empty file (no header '" + std::string(kHeader) + "')");
  if (rows.empty()) throw CsvError(path + ": no data rows after the header");
  return rows;
}

void write_wrench_csv(const std::string& path, const std::vector<TimedWrench>& rows) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw CsvError(path + ": cannot open for writing");
  std::fprintf(f, "%s\n", kHeader);
  for (const auto& r : rows) {
    std::fprintf(f, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", r.t, r.wrench[0], r.wrench[1],
                 r.wrench[2], r.wrench[3], r.wrench[4], r.wrench[5]);
  }
  const bool failed = std::ferror(f) != 0;
  if (std::fclose(f) != 0 || failed) throw CsvError(path + ": write failed");
}

CsvReplay::CsvReplay(const std::string& path) : CsvReplay(load_wrench_csv(path)) {}

CsvReplay::CsvReplay(std::vector<TimedWrench> rows) : rows_(std::move(rows)) {
  if (rows_.empty()) throw CsvError("CSV replay: no rows");
  const double span = rows_.back().t - rows_.front().t;
  samples_ = static_cast<std::size_t>(std::floor(span * kSampleRateHz + 1e-6)) + 1;
}

double CsvReplay::time_of(std::size_t n) const noexcept {
  return rows_.front().t + static_cast<double>(n) / kSampleRateHz;
}

Wrench CsvReplay::at(std::size_t n) const noexcept {
  const double t = time_of(n);
  const auto it = std::lower_bound(rows_.begin(), rows_.end(), t,
                                   [](const TimedWrench& r, double v) { return r.t < v; });
  if (it == rows_.end()) return rows_.back().wrench;
  if (it == rows_.begin() || it->t == t) return it->wrench;
  const auto& a = *(it - 1);
  const double u = (t - a.t) / (it->t - a.t);
  return a.wrench + u * (it->wrench - a.wrench);
}

}  // namespace rac::jr3
