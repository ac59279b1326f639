#include "rt/cell/recording/recording_file.hpp"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sstream>
#include <vector>

#include "io/jr3/csv_replay.hpp"
#include "io/jr3/data_area.hpp"

namespace rac::cell {
namespace {
constexpr const char* kColumns =
    "seq,t,fx,fy,fz,mx,my,mz,count1,flags,out_fx,out_fy,out_fz,out_mx,out_my,out_mz";
// Written to the file once this much is buffered, and at every flush() (each drain pass).
constexpr std::size_t kBufferBytes = 64 * 1024;

std::string utc_stamp(const char* format) {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, format, &tm);
  return buf;
}

std::string system_reason() { return std::strerror(errno); }

// A name no other recording of this or another process has: UTC second, pid, counter.
std::string unique_name() {
  static std::atomic<int> counter{0};
  return "rac-rec-" + utc_stamp("%Y%m%dT%H%M%SZ") + "-" + std::to_string(::getpid()) + "-" +
         std::to_string(counter.fetch_add(1) + 1) + ".csv";
}

template <typename Seq>
std::string joined(const Seq& values) {
  std::string out;
  for (const double v : values) {
    if (!out.empty()) out += ',';
    jr3::append_exact(out, v);
  }
  return out;
}

std::vector<double> numbers(const std::string& text, const std::string& where) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string cell;
  while (std::getline(ss, cell, ',')) {
    double v = 0;
    const auto [end, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), v);
    if (ec != std::errc() || end != cell.data() + cell.size())
      throw RecordingError(where + ": '" + cell + "' is not a number");
    out.push_back(v);
  }
  return out;
}

void append_hex(std::string& out, std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%x", v);
  out += buf;
}
}  // namespace

RecordingFile::RecordingFile(const std::filesystem::path& dir, const RecordingSetup& setup)
    : setup_(setup) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw RecordingError("recording directory " + dir.string() + ": " + ec.message());
  const std::string name = unique_name();
  final_ = dir / name;
  part_ = dir / ("." + name + ".part");
  file_ = std::fopen(part_.c_str(), "wx");
  if (file_ == nullptr) {
    throw RecordingError("recording directory " + dir.string() + " cannot be written (" +
                         system_reason() + ")");
  }
  buffer_.reserve(2 * kBufferBytes);
  write_metadata(setup);
  flush();
}

RecordingFile::~RecordingFile() {
  if (file_ == nullptr) return;
  try {
    flush();
  } catch (const RecordingError&) {
  }
  std::fclose(file_);
}

void RecordingFile::write_metadata(const RecordingSetup& s) {
  const SamplerConfig& c = s.sampler;
  std::string to_tool = "none";
  if (c.sensor_to_tool) {
    to_tool.clear();
    for (int i = 0; i < 36; ++i) {
      if (i != 0) to_tool += ',';
      jr3::append_exact(to_tool, (*c.sensor_to_tool)(i / 6, i % 6));
    }
  }
  const auto line = [&](const std::string& key, const std::string& value) {
    buffer_ += "# " + key + "=" + value + "\n";
  };
  buffer_ +=
      "# rac-recording: the sampler's stream (format: io/jr3/csv_replay.hpp; what and "
      "why: rt/cell/recording/recording_file.hpp)\n";
  line("started_utc", utc_stamp("%Y-%m-%dT%H:%M:%SZ"));
  line("clock", s.clock);
  line("rate_hz", joined(std::array<double, 1>{s.rate_hz}));
  line("filter", std::to_string(c.filter));
  line("stale_cycles", std::to_string(c.stale_cycles));
  line("tare_samples", std::to_string(c.tare_samples));
  line("read_retries", std::to_string(c.read_retries));
  line("force_limit_lb", joined(std::array<double, 1>{c.force_limit_lb}));
  line("moment_limit_lbin", joined(std::array<double, 1>{c.moment_limit_lbin}));
  line("gravity", joined(std::array<double, 6>{c.gravity[0], c.gravity[1], c.gravity[2],
                                               c.gravity[3], c.gravity[4], c.gravity[5]}));
  line("sensor_to_tool", to_tool);
  line("default_full_scale", joined(s.default_full_scale));
  buffer_ += kColumns;
  buffer_ += '\n';
}

void RecordingFile::append(const WrenchSample& s) {
  if (counts_.first_seq && s.seq > counts_.last_seq + 1) {
    counts_.dropped += s.seq - counts_.last_seq - 1;
  }
  if (!counts_.first_seq) counts_.first_seq = s.seq;
  counts_.last_seq = s.seq;
  ++counts_.rows;
  buffer_ += std::to_string(s.seq);
  buffer_ += ',';
  char t[32];
  std::snprintf(t, sizeof t, "%.9f", rt::to_seconds(s.t));  // to the nanosecond
  buffer_ += t;
  for (int i = 0; i < 6; ++i) {
    buffer_ += ',';
    const auto u = static_cast<std::size_t>(i);
    jr3::append_exact(buffer_, jr3::counts_to_units(s.raw[u], setup_.default_full_scale[u]));
  }
  buffer_ += ',';
  buffer_ += std::to_string(s.count1);
  buffer_ += ',';
  append_hex(buffer_, s.flags);
  for (const double v : s.w) {
    buffer_ += ',';
    jr3::append_exact(buffer_, v);
  }
  buffer_ += '\n';
  if (buffer_.size() >= kBufferBytes) flush();
}

void RecordingFile::flush() {
  if (buffer_.empty() || file_ == nullptr) return;
  const std::size_t wrote = std::fwrite(buffer_.data(), 1, buffer_.size(), file_);
  const bool ok = wrote == buffer_.size() && std::fflush(file_) == 0;
  buffer_.clear();
  if (!ok) throw RecordingError(part_.string() + ": write failed (" + system_reason() + ")");
}

std::filesystem::path RecordingFile::finish(std::uint64_t ring_drops) {
  counts_.ring_drops = ring_drops;
  char trailer[200];
  std::snprintf(trailer, sizeof trailer,
                "# end rows=%llu dropped=%llu ring_drops=%llu first_seq=%llu last_seq=%llu\n",
                static_cast<unsigned long long>(counts_.rows),
                static_cast<unsigned long long>(counts_.dropped),
                static_cast<unsigned long long>(ring_drops),
                static_cast<unsigned long long>(counts_.first_seq.value_or(0)),
                static_cast<unsigned long long>(counts_.last_seq));
  buffer_ += trailer;
  flush();
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!closed) throw RecordingError(part_.string() + ": close failed (" + system_reason() + ")");
  std::error_code ec;
  std::filesystem::rename(part_, final_, ec);
  if (ec)
    throw RecordingError(part_.string() + ": rename to " + final_.string() + ": " + ec.message());
  return final_;
}

namespace {
void parse_trailer(const std::string& text, const std::string& where, RecordingCounts& c) {
  std::stringstream ss(text);
  std::string word;
  const auto value = [&](const std::string& w, const char* key) -> std::optional<std::uint64_t> {
    const std::string prefix = std::string(key) + "=";
    if (w.rfind(prefix, 0) != 0) return std::nullopt;
    std::uint64_t v = 0;
    const char* b = w.data() + prefix.size();
    const auto [end, ec] = std::from_chars(b, w.data() + w.size(), v);
    if (ec != std::errc() || end != w.data() + w.size())
      throw RecordingError(where + ": trailer: bad " + w);
    return v;
  };
  while (ss >> word) {
    if (const auto v = value(word, "rows")) c.rows = *v;
    if (const auto v = value(word, "dropped")) c.dropped = *v;
    if (const auto v = value(word, "ring_drops")) c.ring_drops = *v;
    if (const auto v = value(word, "first_seq")) c.first_seq = *v;
    if (const auto v = value(word, "last_seq")) c.last_seq = *v;
  }
}

const std::string& setting(const RecordingInfo& info, const std::string& key,
                           const std::string& file) {
  const auto it = info.meta.find(key);
  if (it == info.meta.end())
    throw RecordingError(file + ": metadata line '# " + key + "=...' is missing");
  return it->second;
}

double one_number(const RecordingInfo& info, const std::string& key, const std::string& file) {
  const auto v = numbers(setting(info, key, file), file + ": " + key);
  if (v.size() != 1) throw RecordingError(file + ": " + key + ": expected one number");
  return v[0];
}

void fill_setup(RecordingInfo& info, const std::string& file) {
  RecordingSetup& s = info.setup;
  s.clock = setting(info, "clock", file);
  s.rate_hz = one_number(info, "rate_hz", file);
  s.sampler.filter = static_cast<int>(one_number(info, "filter", file));
  s.sampler.stale_cycles = static_cast<int>(one_number(info, "stale_cycles", file));
  s.sampler.tare_samples = static_cast<int>(one_number(info, "tare_samples", file));
  s.sampler.read_retries = static_cast<int>(one_number(info, "read_retries", file));
  s.sampler.force_limit_lb = one_number(info, "force_limit_lb", file);
  s.sampler.moment_limit_lbin = one_number(info, "moment_limit_lbin", file);
  const auto g = numbers(setting(info, "gravity", file), file + ": gravity");
  const auto fs = numbers(setting(info, "default_full_scale", file), file + ": default_full_scale");
  if (g.size() != 6 || fs.size() != 6)
    throw RecordingError(file + ": gravity and default_full_scale need six numbers each");
  for (int i = 0; i < 6; ++i) {
    s.sampler.gravity[i] = g[static_cast<std::size_t>(i)];
    s.default_full_scale[static_cast<std::size_t>(i)] = fs[static_cast<std::size_t>(i)];
  }
  const std::string& to_tool = setting(info, "sensor_to_tool", file);
  if (to_tool != "none") {
    const auto m = numbers(to_tool, file + ": sensor_to_tool");
    if (m.size() != 36) throw RecordingError(file + ": sensor_to_tool needs 36 numbers or none");
    jr3::WrenchMatrix t;
    for (int i = 0; i < 36; ++i) t(i / 6, i % 6) = m[static_cast<std::size_t>(i)];
    s.sampler.sensor_to_tool = t;
  }
  try {
    s.sampler.validate();
  } catch (const SamplerConfigError& e) {
    throw RecordingError(file + ": sampler settings: " + e.what());
  }
}
}  // namespace

RecordingInfo read_recording_info(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw RecordingError(file.string() + ": cannot open for reading");
  RecordingInfo info;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.rfind("# ", 0) != 0) continue;
    const std::string where = file.string() + ":" + std::to_string(number);
    const std::string text = line.substr(2);
    if (text.rfind("end ", 0) == 0) {
      info.trailer.emplace();
      parse_trailer(text.substr(4), where, *info.trailer);
      continue;
    }
    const auto eq = text.find('=');
    if (eq == std::string::npos || text.find(' ') < eq) continue;  // prose, not a setting
    info.meta[text.substr(0, eq)] = text.substr(eq + 1);
  }
  fill_setup(info, file.string());
  return info;
}

}  // namespace rac::cell
