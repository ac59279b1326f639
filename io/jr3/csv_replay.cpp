#include "io/jr3/csv_replay.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <utility>

namespace rac::jr3 {
namespace {
constexpr const char* kHeader = "t,fx,fy,fz,mx,my,mz";
constexpr std::array<const char*, 6> kChannels = {"fx", "fy", "fz", "mx", "my", "mz"};
constexpr std::array<const char*, 6> kOutChannels = {"out_fx", "out_fy", "out_fz",
                                                     "out_mx", "out_my", "out_mz"};
// A row within this many samples of a grid point is on it (times are written to the ns).
constexpr double kOnGrid = 1e-6;

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::size_t from = 0;
  while (true) {
    const auto comma = line.find(',', from);
    cells.push_back(trim(line.substr(from, comma - from)));
    if (comma == std::string::npos) return cells;
    from = comma + 1;
  }
}

// Where each column of the header sits: a name → index map, checked against the format.
struct Columns {
  std::map<std::string, std::size_t> index;
  std::size_t count = 0;

  [[nodiscard]] bool has(const std::string& name) const { return index.count(name) != 0; }
  [[nodiscard]] std::size_t at(const std::string& name) const { return index.at(name); }
};

bool known_column(const std::string& name) {
  if (name == "t" || name == "seq" || name == "count1" || name == "flags") return true;
  const auto is = [&](const auto& names) {
    return std::find_if(names.begin(), names.end(), [&](const char* n) { return name == n; }) !=
           names.end();
  };
  return is(kChannels) || is(kOutChannels);
}

Columns parse_header(const std::string& line, const std::string& where) {
  Columns c;
  const auto names = split(line);
  c.count = names.size();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (!known_column(names[i])) {
      throw CsvError(where + ": header: unknown column '" + names[i] + "' (the format is in " +
                     "io/jr3/csv_replay.hpp; the original header is '" + kHeader + "')");
    }
    if (!c.index.emplace(names[i], i).second)
      throw CsvError(where + ": header: column '" + names[i] + "' given twice");
  }
  for (const char* required : {"t", "fx", "fy", "fz", "mx", "my", "mz"}) {
    if (!c.has(required))
      throw CsvError(where + ": header: column '" + std::string(required) + "' is missing (got '" +
                     line + "')");
  }
  const auto outs = std::count_if(kOutChannels.begin(), kOutChannels.end(),
                                  [&](const char* n) { return c.has(n); });
  if (outs != 0 && outs != 6)
    throw CsvError(where + ": header: out_fx..out_mz come all six or none");
  return c;
}

double parse_double(const std::string& t, const std::string& where, const std::string& field) {
  double v = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || ec != std::errc() || end != t.data() + t.size() || !std::isfinite(v)) {
    throw CsvError(where + ": field '" + field + "' is not a finite number: '" + t + "'");
  }
  return v;
}

std::uint64_t parse_unsigned(const std::string& t, const std::string& where,
                             const std::string& field, std::uint64_t max) {
  const bool hex = t.size() > 2 && t[0] == '0' && (t[1] == 'x' || t[1] == 'X');
  const char* from = t.data() + (hex ? 2 : 0);
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(from, t.data() + t.size(), v, hex ? 16 : 10);
  if (t.empty() || ec != std::errc() || end != t.data() + t.size() || v > max) {
    throw CsvError(where + ": field '" + field + "' is not a whole number 0.." +
                   std::to_string(max) + ": '" + t + "'");
  }
  return v;
}

TimedWrench parse_row(const std::string& line, const Columns& c, const std::string& where) {
  const auto cells = split(line);
  if (cells.size() != c.count) {
    throw CsvError(where + ": expected " + std::to_string(c.count) +
                   " fields (as the header), got " + std::to_string(cells.size()));
  }
  TimedWrench row;
  row.t = parse_double(cells[c.at("t")], where, "t");
  for (int i = 0; i < kAxes; ++i) {
    const std::string name = kChannels[static_cast<std::size_t>(i)];
    row.wrench[i] = parse_double(cells[c.at(name)], where, name);
  }
  if (c.has("seq")) row.seq = parse_unsigned(cells[c.at("seq")], where, "seq", UINT64_MAX);
  if (c.has("count1"))
    row.count1 = static_cast<std::uint16_t>(
        parse_unsigned(cells[c.at("count1")], where, "count1", UINT16_MAX));
  if (c.has("flags"))
    row.flags = static_cast<std::uint32_t>(
        parse_unsigned(cells[c.at("flags")], where, "flags", UINT32_MAX));
  if (c.has("out_fx")) {
    Wrench out;
    for (int i = 0; i < kAxes; ++i) {
      const std::string name = kOutChannels[static_cast<std::size_t>(i)];
      out[i] = parse_double(cells[c.at(name)], where, name);
    }
    row.out = out;
  }
  return row;
}

void check_order(const TimedWrench& row, const TimedWrench& before, const std::string& where) {
  if (row.t <= before.t) {
    throw CsvError(where + ": field 't' must increase (" + std::to_string(row.t) + " after " +
                   std::to_string(before.t) + ")");
  }
  if (row.seq && before.seq && *row.seq <= *before.seq) {
    throw CsvError(where + ": field 'seq' must increase (" + std::to_string(*row.seq) + " after " +
                   std::to_string(*before.seq) + ")");
  }
}
}  // namespace

void append_exact(std::string& out, double v) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, ec == std::errc() ? end : buf);
}

std::vector<TimedWrench> load_wrench_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw CsvError(path + ": cannot open for reading");
  std::vector<TimedWrench> rows;
  std::optional<Columns> columns;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const std::string where = path + ":" + std::to_string(number);
    if (!columns) {
      columns = parse_header(t, where);
      continue;
    }
    TimedWrench row = parse_row(t, *columns, where);
    if (!rows.empty()) check_order(row, rows.back(), where);
    rows.push_back(std::move(row));
  }
  if (!columns) throw CsvError(path + ": empty file (no header '" + std::string(kHeader) + "')");
  if (rows.empty()) throw CsvError(path + ": no data rows after the header");
  return rows;
}

void write_wrench_csv(const std::string& path, const std::vector<TimedWrench>& rows) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw CsvError(path + ": cannot open for writing");
  std::fprintf(f, "%s\n", kHeader);
  std::string line;
  for (const auto& r : rows) {
    line.clear();
    append_exact(line, r.t);
    for (int i = 0; i < kAxes; ++i) {
      line += ',';
      append_exact(line, r.wrench[i]);
    }
    line += '\n';
    std::fputs(line.c_str(), f);
  }
  const bool failed = std::ferror(f) != 0;
  if (std::fclose(f) != 0 || failed) throw CsvError(path + ": write failed");
}

CsvReplay::CsvReplay(const std::string& path) : CsvReplay(load_wrench_csv(path)) {}

CsvReplay::CsvReplay(std::vector<TimedWrench> rows) : rows_(std::move(rows)) {
  if (rows_.empty()) throw CsvError("CSV replay: no rows");
  grid_.reserve(rows_.size());
  for (const auto& r : rows_) grid_.push_back((r.t - rows_.front().t) * kSampleRateHz);
  samples_ = static_cast<std::size_t>(std::floor(grid_.back() + kOnGrid)) + 1;
}

double CsvReplay::time_of(std::size_t n) const noexcept {
  return rows_.front().t + static_cast<double>(n) / kSampleRateHz;
}

Wrench CsvReplay::at(std::size_t n) const noexcept {
  const double x = static_cast<double>(n);
  const auto it = std::lower_bound(grid_.begin(), grid_.end(), x - kOnGrid);
  if (it == grid_.end()) return rows_.back().wrench;
  const auto i = static_cast<std::size_t>(it - grid_.begin());
  if (*it <= x + kOnGrid || i == 0) return rows_[i].wrench;  // on the grid: the row itself
  const double u = (x - grid_[i - 1]) / (grid_[i] - grid_[i - 1]);
  return rows_[i - 1].wrench + u * (rows_[i].wrench - rows_[i - 1].wrench);
}

}  // namespace rac::jr3
