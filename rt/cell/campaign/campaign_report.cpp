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

}  // namespace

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

}  // namespace rac::cell
