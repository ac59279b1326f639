#include "rt/cell/campaign/campaign_report.hpp"

#include <fcntl.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "rt/cell/campaign/trace_csv.hpp"

namespace rac::cell {
namespace {

nlohmann::json latency_json(const rt::LatencySummary& s) {
  return {{"count", s.count}, {"min", s.min_us},   {"mean", s.mean_us}, {"p50", s.p50_us},
          {"p99", s.p99_us},  {"p999", s.p999_us}, {"max", s.max_us}};
}

// A latency a clock cannot give (a lock-step simulated clock has no wake-up jitter or
// turnaround to measure) is null, not 0.
nlohmann::json measured_latency_json(const rt::LatencySummary& s, const std::string& clock) {
  if (clock == "sim") return nullptr;
  return latency_json(s);
}

nlohmann::json software_json() {
  return {{"name", "rac"}, {"version", RAC_VERSION}, {"git_revision", RAC_GIT_REVISION}};
}

bool kernel_is_preempt_rt(const struct utsname& u) {
  std::ifstream realtime("/sys/kernel/realtime");
  int flag = 0;
  if (realtime >> flag && flag == 1) return true;
  return std::strstr(u.version, "PREEMPT_RT") != nullptr;
}

nlohmann::json host_json() {
  struct utsname u {};
  if (::uname(&u) != 0) return {{"kernel", nullptr}, {"preempt_rt", nullptr}, {"cpus", nullptr}};
  return {{"kernel", std::string(u.sysname) + " " + u.release + " " + u.version},
          {"machine", u.machine},
          {"preempt_rt", kernel_is_preempt_rt(u)},
          {"cpus", ::sysconf(_SC_NPROCESSORS_ONLN)}};
}

nlohmann::json json_or_null(const std::string& text) {
  return text.empty() ? nlohmann::json(nullptr) : nlohmann::json::parse(text);
}

nlohmann::json insertion_json(const InsertionReport& r) {
  nlohmann::json j = {{"index", r.index},
                      {"parts", r.parts},
                      {"offset", r.offset},
                      {"learning", r.learning},
                      {"new_patterns", r.new_patterns},
                      {"learnt_motions", r.learnt_motions},
                      {"alignment_motions", r.alignment_motions},
                      {"exploration_motions", r.exploration_motions},
                      {"total_motions", r.total_motions},
                      {"processing_time_s", r.processing_time_s},
                      {"insertion_time_s", r.insertion_time_s},
                      {"result", r.result},
                      {"max_force_lb", r.max_force_lb},
                      {"mean_force_lb", r.mean_force_lb},
                      {"depth_mm", r.depth_mm},
                      {"kb_size", r.kb_size},
                      {"comment", r.comment}};
  if (!r.envelope.empty()) j["envelope"] = r.envelope;
  if (r.settle) {
    const SettleFigures& s = *r.settle;
    j["settle"] = {{"reads", s.reads},       {"min_ms", s.min_ms}, {"p10_ms", s.p10_ms},
                   {"p50_ms", s.p50_ms},     {"p90_ms", s.p90_ms}, {"max_ms", s.max_ms},
                   {"adaptive", s.adaptive}, {"fixed", s.fixed},   {"timeout", s.timeout},
                   {"shaved", s.shaved}};
  }
  return j;
}

nlohmann::json fault_json(const FaultRecord& f) {
  return {{"kind", to_string(f.kind)},
          {"insertion", f.insertion ? nlohmann::json(*f.insertion) : nlohmann::json(nullptr)},
          {"time_s", f.time_s},
          {"cause", f.cause},
          {"value", f.value ? nlohmann::json(*f.value) : nlohmann::json(nullptr)},
          {"flags", f.flags},
          {"injected", f.injected},
          {"detail", f.detail}};
}

std::string offset_text(const std::array<double, 3>& o) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%.2f, %.2f, %.2f)", o[0], o[1], o[2]);
  return buf;
}

// Consecutive insertions belong to one group while their conditions stay the same.
bool same_conditions(const InsertionReport& a, const InsertionReport& b) {
  return a.offset == b.offset && a.learning == b.learning && a.parts == b.parts;
}

bool several_parts(const CampaignReport& r) {
  for (const auto& i : r.insertions) {
    if (i.parts != r.insertions.front().parts) return true;
  }
  return false;
}

std::string group_name(const InsertionReport& i, bool with_parts) {
  return offset_text(i.offset) + " " + i.learning + (with_parts ? " " + i.parts : "");
}

std::vector<GroupSummary> by_envelope(const CampaignReport& r) {
  std::vector<std::string> order;  // envelopes in the order they first appear
  std::map<std::string, std::vector<const InsertionReport*>> members;
  for (const auto& i : r.insertions) {
    if (members.find(i.envelope) == members.end()) order.push_back(i.envelope);
    members[i.envelope].push_back(&i);
  }
  std::vector<GroupSummary> out;
  for (const auto& name : order) out.push_back(summarise_group(name, members[name]));
  return out;
}

std::vector<GroupSummary> by_conditions(const CampaignReport& r) {
  const bool with_parts = several_parts(r);
  std::vector<GroupSummary> out;
  std::vector<const InsertionReport*> run;
  for (std::size_t k = 0; k < r.insertions.size(); ++k) {
    run.push_back(&r.insertions[k]);
    const bool last = k + 1 == r.insertions.size();
    if (last || !same_conditions(r.insertions[k], r.insertions[k + 1])) {
      out.push_back(summarise_group(group_name(r.insertions[k], with_parts), run));
      run.clear();
    }
  }
  return out;
}

bool is_random(const CampaignReport& r) {
  for (const auto& i : r.insertions) {
    if (!i.envelope.empty()) return true;
  }
  return false;
}

nlohmann::json group_json(const GroupSummary& g) {
  return {{"name", g.name},
          {"first_index", g.first_index},
          {"last_index", g.last_index},
          {"insertions", g.insertions},
          {"successes", g.successes},
          {"success_rate", g.success_rate},
          {"failures", g.failures},
          {"mean_alignment_motions", g.mean_alignment_motions},
          {"mean_exploration_motions", g.mean_exploration_motions},
          {"mean_total_motions", g.mean_total_motions},
          {"mean_force_lb", g.mean_force_lb},
          {"mean_max_force_lb", g.mean_max_force_lb},
          {"max_force_lb", g.max_force_lb}};
}

nlohmann::json summary_json(const CampaignSummary& s) {
  nlohmann::json groups = nlohmann::json::array();
  for (const auto& g : s.groups) groups.push_back(group_json(g));
  return {{"grouped_by", s.grouped_by}, {"groups", groups}, {"overall", group_json(s.overall)}};
}

std::string failures_text(const std::map<std::string, int>& failures) {
  std::string out;
  for (const auto& [cause, count] : failures) {
    out += (out.empty() ? "" : ", ") + cause + " " + std::to_string(count);
  }
  return out.empty() ? "-" : out;
}

void print_group_row(std::ostream& out, const GroupSummary& g, DisplayUnits units) {
  char line[512];
  std::snprintf(line, sizeof line,
                "%-34s %3d-%-3d %4d %4d %5.1f%% %6.1f %6.1f %6.1f %6.2f %6.2f  %s\n",
                g.name.c_str(), g.first_index, g.last_index, g.insertions, g.successes,
                100.0 * g.success_rate, g.mean_alignment_motions, g.mean_exploration_motions,
                g.mean_total_motions, force_in(units, g.mean_force_lb),
                force_in(units, g.max_force_lb), failures_text(g.failures).c_str());
  out << line;
}

}  // namespace

GroupSummary summarise_group(const std::string& name,
                             const std::vector<const InsertionReport*>& insertions) {
  GroupSummary g;
  g.name = name;
  if (insertions.empty()) return g;
  g.first_index = insertions.front()->index;
  g.last_index = insertions.back()->index;
  g.insertions = static_cast<int>(insertions.size());
  double alignment = 0, exploration = 0, total = 0, mean_force = 0, max_force = 0;
  for (const auto* i : insertions) {
    if (i->result == "ok") {
      ++g.successes;
    } else {
      ++g.failures[i->result];
    }
    alignment += i->alignment_motions;
    exploration += i->exploration_motions;
    total += i->total_motions;
    mean_force += i->mean_force_lb;
    max_force += i->max_force_lb;
    g.max_force_lb = std::max(g.max_force_lb, i->max_force_lb);
  }
  const double n = g.insertions;
  g.success_rate = g.successes / n;
  g.mean_alignment_motions = alignment / n;
  g.mean_exploration_motions = exploration / n;
  g.mean_total_motions = total / n;
  g.mean_force_lb = mean_force / n;
  g.mean_max_force_lb = max_force / n;
  return g;
}

CampaignSummary summarise(const CampaignReport& r) {
  CampaignSummary s;
  const bool random = is_random(r);
  s.grouped_by = random ? "envelope" : "group";
  s.groups = random ? by_envelope(r) : by_conditions(r);
  std::vector<const InsertionReport*> all;
  for (const auto& i : r.insertions) all.push_back(&i);
  s.overall = summarise_group("all", all);
  return s;
}

void print_summary(std::ostream& out, const CampaignSummary& s, DisplayUnits units) {
  char line[512];
  std::snprintf(line, sizeof line, "%-34s %7s %4s %4s %6s %6s %6s %6s %6s %6s  %s\n",
                s.grouped_by == "envelope" ? "envelope" : "group (offset, learning)", "#", "n",
                "ok", "rate", "align", "expl", "total", "Fmean", "Fmax", "failures");
  out << line;
  for (const auto& g : s.groups) print_group_row(out, g, units);
  if (s.groups.size() > 1) print_group_row(out, s.overall, units);
}

std::string to_json(const CampaignReport& r) {
  nlohmann::json j;
  j["schema_version"] = kReportSchemaVersion;
  j["software"] = software_json();
  j["campaign"] = r.campaign;
  j["clock"] = r.clock;
  j["profile"] = r.profile;
  j["seed"] = r.identity.seed ? nlohmann::json(*r.identity.seed) : nlohmann::json(nullptr);
  j["started_utc"] = r.identity.started_utc.empty() ? nlohmann::json(nullptr)
                                                    : nlohmann::json(r.identity.started_utc);
  j["host"] = host_json();
  j["config"] = json_or_null(r.identity.config_json);
  j["profile_settings"] = json_or_null(r.identity.profile_json);
  j["insertions"] = nlohmann::json::array();
  for (const auto& ins : r.insertions) j["insertions"].push_back(insertion_json(ins));
  j["alter"] = {{"cycles", r.alter.cycles},
                {"late", r.alter.late},
                {"repeated", r.alter.repeated},
                {"aborts", r.alter.aborts},
                {"near_misses", r.alter.near_misses},
                {"host_budget_us", r.alter.host_budget_us},
                {"turnaround_us", measured_latency_json(r.alter.turnaround, r.clock)},
                {"link",
                 {{"rx_frames", r.alter.rx_frames},
                  {"rx_garbage", r.alter.rx_garbage},
                  {"rx_bad_check", r.alter.rx_bad_check},
                  {"rx_bad_escape", r.alter.rx_bad_escape},
                  {"rx_oversize", r.alter.rx_oversize},
                  {"rx_truncated", r.alter.rx_truncated},
                  {"bad_messages", r.alter.bad_messages}}}};
  j["sampler"] = {{"rate_hz", r.sampler.rate_hz},
                  {"samples", r.sampler.samples},
                  {"overruns", r.sampler.overruns},
                  {"wakeup_latency_us", measured_latency_json(r.sampler.wakeup, r.clock)}};
  j["nnc"] = {{"predict_us", latency_json(r.predict)}, {"retrain_us", latency_json(r.retrain)}};
  j["rt"] = {{"sched_fifo", r.rt.sched_fifo},
             {"mlockall", r.rt.mlockall},
             {"isolated_cpus", r.rt.isolated_cpus},
             {"preempt_rt", r.rt.preempt_rt}};
  j["faults"] = nlohmann::json::array();
  for (const auto& f : r.faults) j["faults"].push_back(fault_json(f));
  j["summary"] = summary_json(summarise(r));
  return j.dump(2) + "\n";
}

void print_table(std::ostream& out, const CampaignReport& r, DisplayUnits units) {
  char line[512];
  std::snprintf(line, sizeof line, "campaign %s  profile %s  clock %s%s\n", r.campaign.c_str(),
                r.profile.c_str(), r.clock.c_str(),
                units == DisplayUnits::kSi ? "  forces in N" : "");
  out << line;
  std::snprintf(line, sizeof line, "%3s  %-24s %-8s %4s %5s %5s %5s %8s %7s %-12s %s\n", "#",
                "offset (dx,dy mm; dRz deg)", "learning", "new", "align", "expl", "total",
                "nnc [s]", "Fmax", "result", "comment");
  out << line;
  for (const auto& i : r.insertions) {
    char offset[64];
    std::snprintf(offset, sizeof offset, "(%.2f, %.2f, %.2f)", i.offset[0], i.offset[1],
                  i.offset[2]);
    std::snprintf(line, sizeof line, "%3d  %-24s %-8s %4d %5d %5d %5d %8.4f %7.2f %-12s %s\n",
                  i.index, offset, i.learning.c_str(), i.new_patterns, i.alignment_motions,
                  i.exploration_motions, i.total_motions, i.processing_time_s,
                  force_in(units, i.max_force_lb), i.result.c_str(), i.comment.c_str());
    out << line;
  }
  if (r.insertions.empty()) return;
  out << "\n";
  print_summary(out, summarise(r), units);
}

void write_file_atomically(const std::filesystem::path& file, const std::string& text) {
  const std::filesystem::path tmp = file.string() + ".tmp." + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    const int err = errno;
    throw std::runtime_error("cannot write " + tmp.string() + ": " + std::strerror(err));
  }
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      throw std::runtime_error("cannot write " + tmp.string() + ": " + std::strerror(err));
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw std::runtime_error("cannot sync " + tmp.string() + ": " + std::strerror(err));
  }
  if (::rename(tmp.c_str(), file.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw std::runtime_error("cannot rename to " + file.string() + ": " + std::strerror(err));
  }
}

void write_traces(const std::filesystem::path& dir, const CampaignReport& r) {
  std::filesystem::create_directories(dir);
  for (const auto& ins : r.insertions)
    write_file_atomically(trace_file(dir, ins.index), trace_csv(ins));
}

namespace {

// Reads one report's JSON, naming the file and the key in every error.
class ReportReader {
 public:
  explicit ReportReader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& why) const {
    throw ReportError(source_ + ": " + key + ": " + why);
  }

  const nlohmann::json& field(const nlohmann::json& obj, const std::string& where,
                              const char* key) const {
    const auto it = obj.find(key);
    if (it == obj.end()) fail(where + key, "missing");
    return *it;
  }

  std::string text(const nlohmann::json& obj, const std::string& where, const char* key) const {
    const auto& v = field(obj, where, key);
    if (!v.is_string()) fail(where + key, "must be a string");
    return v.get<std::string>();
  }

  // Counts must be integers (the report's promise); an absent optional count is 0.
  int count(const nlohmann::json& obj, const std::string& where, const char* key,
            bool required) const {
    if (!required && !obj.contains(key)) return 0;
    const auto& v = field(obj, where, key);
    if (!v.is_number_integer()) fail(where + key, "must be an integer");
    return v.get<int>();
  }

  double number(const nlohmann::json& obj, const std::string& where, const char* key) const {
    if (!obj.contains(key)) return 0;
    const auto& v = obj[key];
    if (!v.is_number()) fail(where + key, "must be a number");
    return v.get<double>();
  }

  std::array<double, 3> offset(const nlohmann::json& obj, const std::string& where) const {
    const auto& v = field(obj, where, "offset");
    if (!v.is_array() || v.size() != 3) fail(where + "offset", "must be [dx, dy, drz]");
    std::array<double, 3> out{};
    for (std::size_t k = 0; k < 3; ++k) {
      if (!v[k].is_number())
        fail(where + "offset", "element " + std::to_string(k + 1) + " is not a number");
      out[k] = v[k].get<double>();
    }
    return out;
  }

  InsertionReport insertion(const nlohmann::json& j, std::size_t k) const {
    const std::string where = "insertions[" + std::to_string(k + 1) + "].";
    if (!j.is_object()) fail(where.substr(0, where.size() - 1), "must be an object");
    InsertionReport r;
    r.index = count(j, where, "index", true);
    r.parts = j.contains("parts") ? text(j, where, "parts") : std::string();
    r.offset = offset(j, where);
    r.learning = text(j, where, "learning");
    r.envelope = j.contains("envelope") ? text(j, where, "envelope") : std::string();
    r.result = text(j, where, "result");
    r.new_patterns = count(j, where, "new_patterns", false);
    r.alignment_motions = count(j, where, "alignment_motions", true);
    r.exploration_motions = count(j, where, "exploration_motions", false);
    r.total_motions = count(j, where, "total_motions", true);
    r.kb_size = count(j, where, "kb_size", false);
    r.max_force_lb = number(j, where, "max_force_lb");
    r.mean_force_lb = number(j, where, "mean_force_lb");
    r.depth_mm = number(j, where, "depth_mm");
    r.processing_time_s = number(j, where, "processing_time_s");
    r.insertion_time_s = number(j, where, "insertion_time_s");
    return r;
  }

  CampaignReport report(const nlohmann::json& j) const {
    if (!j.is_object()) fail("(top level)", "must be an object (a campaign report)");
    CampaignReport r;
    r.campaign = text(j, "", "campaign");
    r.profile = text(j, "", "profile");
    r.clock = j.contains("clock") ? text(j, "", "clock") : std::string();
    const auto& list = field(j, "", "insertions");
    if (!list.is_array()) fail("insertions", "must be an array");
    if (list.empty()) fail("insertions", "is empty: nothing to compare");
    for (std::size_t k = 0; k < list.size(); ++k) r.insertions.push_back(insertion(list[k], k));
    if (j.contains("config") && j["config"].is_object())
      r.identity.config_json = j["config"].dump();
    return r;
  }

 private:
  std::string source_;
};

// The first difference in the conditions of two paired insertions, or "".
std::string condition_difference(const InsertionReport& a, const InsertionReport& b) {
  if (a.offset != b.offset)
    return "offset " + offset_text(a.offset) + " vs " + offset_text(b.offset);
  if (a.learning != b.learning) return "learning " + a.learning + " vs " + b.learning;
  if (a.parts != b.parts) return "parts " + a.parts + " vs " + b.parts;
  if (a.envelope != b.envelope) return "envelope '" + a.envelope + "' vs '" + b.envelope + "'";
  return "";
}

std::string ratio_text(std::optional<double> r) {
  if (!r) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", *r);
  return buf;
}

std::string result_cell(const InsertionReport& i, DisplayUnits u) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%-12s %5d %4d %5d %6.2f", i.result.c_str(), i.alignment_motions,
                i.exploration_motions, i.total_motions, force_in(u, i.max_force_lb));
  return buf;
}

std::string group_cell(const GroupSummary& g, DisplayUnits u) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%3d/%-3d %6.1f %5.1f %6.1f %6.2f %6.2f", g.successes,
                g.insertions, g.mean_alignment_motions, g.mean_exploration_motions,
                g.mean_total_motions, force_in(u, g.mean_force_lb), force_in(u, g.max_force_lb));
  return buf;
}

std::string ratios_cell(const GroupComparison& c) {
  char buf[128];
  std::snprintf(
      buf, sizeof buf, "%5s %5s %5s %5s %5s",
      ratio_text(ratio(c.b.mean_alignment_motions, c.a.mean_alignment_motions)).c_str(),
      ratio_text(ratio(c.b.mean_exploration_motions, c.a.mean_exploration_motions)).c_str(),
      ratio_text(ratio(c.b.mean_total_motions, c.a.mean_total_motions)).c_str(),
      ratio_text(ratio(c.b.mean_force_lb, c.a.mean_force_lb)).c_str(),
      ratio_text(ratio(c.b.max_force_lb, c.a.max_force_lb)).c_str());
  return buf;
}

void print_insertion_rows(std::ostream& out, const CampaignReport& a, const CampaignReport& b,
                          std::size_t n, DisplayUnits u) {
  char line[512];
  std::snprintf(line, sizeof line,
                "%3s  %-22s %-8s | %-12s %5s %4s %5s %6s | %-12s %5s %4s %5s %6s\n", "#", "offset",
                "learning", "A result", "align", "expl", "total", "Fmax", "B result", "align",
                "expl", "total", "Fmax");
  out << line;
  for (std::size_t k = 0; k < n; ++k) {
    const auto& ia = a.insertions[k];
    std::snprintf(line, sizeof line, "%3d  %-22s %-8s | %s | %s\n", ia.index,
                  offset_text(ia.offset).c_str(), ia.learning.c_str(), result_cell(ia, u).c_str(),
                  result_cell(b.insertions[k], u).c_str());
    out << line;
  }
}

void print_group_rows(std::ostream& out, const ReportComparison& c, DisplayUnits u) {
  char line[512];
  std::snprintf(
      line, sizeof line,
      "%-34s | %-7s %6s %5s %6s %6s %6s | %-7s %6s %5s %6s %6s %6s | B/A: %5s %5s %5s %5s %5s\n",
      "group", "A ok", "align", "expl", "total", "Fmean", "Fmax", "B ok", "align", "expl", "total",
      "Fmean", "Fmax", "align", "expl", "total", "Fmean", "Fmax");
  out << line;
  auto row = [&](const GroupComparison& g) {
    std::snprintf(line, sizeof line, "%-34s | %s | %s |      %s\n", g.a.name.c_str(),
                  group_cell(g.a, u).c_str(), group_cell(g.b, u).c_str(), ratios_cell(g).c_str());
    out << line;
  };
  for (const auto& g : c.groups) row(g);
  if (c.groups.size() > 1) row(c.overall);
}

}  // namespace

CampaignReport parse_report(const std::string& json_text, const std::string& source) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(json_text);
  } catch (const nlohmann::json::parse_error& e) {
    throw ReportError(source + ": not JSON (" + std::string(e.what()) + ")");
  }
  return ReportReader(source).report(j);
}

CampaignReport load_report(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw ReportError(file.string() + ": cannot open (" + std::strerror(errno) + ")");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_report(text.str(), file.string());
}

std::optional<double> ratio(double b, double a) {
  if (a == 0) return std::nullopt;
  return b / a;
}

ReportComparison compare_reports(const CampaignReport& a, const std::string& a_label,
                                 const CampaignReport& b, const std::string& b_label) {
  if (a.campaign != b.campaign) {
    throw ReportError(b_label + ": campaign '" + b.campaign + "' is not " + a_label +
                      "'s campaign '" + a.campaign +
                      "': reports of different campaigns cannot be compared");
  }
  ReportComparison c;
  c.campaign = a.campaign;
  c.insertions = std::min(a.insertions.size(), b.insertions.size());
  for (std::size_t k = 0; k < c.insertions; ++k) {
    const auto diff = condition_difference(a.insertions[k], b.insertions[k]);
    if (!diff.empty()) {
      throw ReportError(b_label + ": insertion " + std::to_string(k + 1) +
                        " was run under other conditions than in " + a_label + " (" + diff +
                        "): not the same campaign");
    }
  }
  if (a.insertions.size() != b.insertions.size()) {
    c.notes.push_back(a_label + " has " + std::to_string(a.insertions.size()) + " insertions, " +
                      b_label + " has " + std::to_string(b.insertions.size()) + ": the first " +
                      std::to_string(c.insertions) + " are compared");
  }
  CampaignReport ta = a, tb = b;  // the common insertions only
  ta.insertions.resize(c.insertions);
  tb.insertions.resize(c.insertions);
  const CampaignSummary sa = summarise(ta), sb = summarise(tb);
  for (std::size_t k = 0; k < sa.groups.size(); ++k)
    c.groups.push_back({sa.groups[k], sb.groups[k]});
  c.overall = {sa.overall, sb.overall};
  return c;
}

void print_comparison(std::ostream& out, const CampaignReport& a, const std::string& a_label,
                      const CampaignReport& b, const std::string& b_label,
                      const ReportComparison& c, DisplayUnits units) {
  out << "compare campaign " << c.campaign << ", " << c.insertions << " insertions, forces in "
      << force_unit(units) << "\n"
      << "  A: profile " << a.profile << " (" << a_label << ", clock " << a.clock << ")\n"
      << "  B: profile " << b.profile << " (" << b_label << ", clock " << b.clock << ")\n";
  for (const auto& note : c.notes) out << "  note: " << note << "\n";
  out << "\n";
  print_insertion_rows(out, a, b, c.insertions, units);
  out << "\n";
  print_group_rows(out, c, units);
  out << "B/A: B's mean (or max) divided by A's; below 1 means B needed fewer motions or less force"
         " ('-': A's figure is 0). Failures count in the means with the motions they made.\n";
}

}  // namespace rac::cell
