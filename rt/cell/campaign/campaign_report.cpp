#include "rt/cell/campaign/campaign_report.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace rac::cell {
namespace {

nlohmann::json latency_json(const rt::LatencySummary& s) {
  return {{"count", s.count}, {"min", s.min_us}, {"mean", s.mean_us}, {"p50", s.p50_us},
          {"p99", s.p99_us},  {"p999", s.p999_us}, {"max", s.max_us}};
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
  return j;
}

}  // namespace

std::string to_json(const CampaignReport& r) {
  nlohmann::json j;
  j["campaign"] = r.campaign;
  j["clock"] = r.clock;
  j["profile"] = r.profile;
  j["insertions"] = nlohmann::json::array();
  for (const auto& ins : r.insertions) j["insertions"].push_back(insertion_json(ins));
  j["alter"] = {{"cycles", r.alter.cycles},
                {"late", r.alter.late},
                {"repeated", r.alter.repeated},
                {"aborts", r.alter.aborts},
                {"near_misses", r.alter.near_misses},
                {"host_budget_us", r.alter.host_budget_us},
                {"turnaround_us", latency_json(r.alter.turnaround)}};
  j["sampler"] = {{"rate_hz", r.sampler.rate_hz},
                  {"samples", r.sampler.samples},
                  {"overruns", r.sampler.overruns},
                  {"wakeup_latency_us", latency_json(r.sampler.wakeup)}};
  j["nnc"] = {{"predict_us", latency_json(r.predict)}, {"retrain_us", latency_json(r.retrain)}};
  j["rt"] = {{"sched_fifo", r.rt.sched_fifo},
             {"mlockall", r.rt.mlockall},
             {"isolated_cpus", r.rt.isolated_cpus},
             {"preempt_rt", r.rt.preempt_rt}};
  j["faults"] = r.faults;
  return j.dump(2) + "\n";
}

void print_table(std::ostream& out, const CampaignReport& r) {
  char line[512];
  std::snprintf(line, sizeof line, "campaign %s  profile %s  clock %s\n", r.campaign.c_str(),
                r.profile.c_str(), r.clock.c_str());
  out << line;
  std::snprintf(line, sizeof line, "%3s  %-24s %-8s %4s %5s %5s %5s %8s %7s %-12s %s\n", "#",
                "offset (dx,dy mm; dRz deg)", "learning", "new", "align", "expl", "total",
                "nnc [s]", "Fmax", "result", "comment");
  out << line;
  for (const auto& i : r.insertions) {
    char offset[64];
    std::snprintf(offset, sizeof offset, "(%.2f, %.2f, %.2f)", i.offset[0], i.offset[1], i.offset[2]);
    std::snprintf(line, sizeof line, "%3d  %-24s %-8s %4d %5d %5d %5d %8.4f %7.2f %-12s %s\n",
                  i.index, offset, i.learning.c_str(), i.new_patterns, i.alignment_motions,
                  i.exploration_motions, i.total_motions, i.processing_time_s, i.max_force_lb,
                  i.result.c_str(), i.comment.c_str());
    out << line;
  }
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
  for (const auto& ins : r.insertions) {
    std::string csv =
        "step,time_s,motion,fx0,fy0,fz0,mx0,my0,mz0,fx1,fy1,fz1,mx1,my1,mz1,f_before,f_after,"
        "decision,reason,x,y,z,rx,ry,rz,contact\n";
    for (const auto& s : ins.steps) {
      char buf[768];
      std::snprintf(buf, sizeof buf,
                    "%d,%.4f,%s,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,"
                    "%.4f,%s,%s,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%s\n",
                    s.step, s.time_s, s.motion.c_str(), s.before[0], s.before[1], s.before[2],
                    s.before[3], s.before[4], s.before[5], s.after[0], s.after[1], s.after[2],
                    s.after[3], s.after[4], s.after[5], s.f_before, s.f_after, s.decision.c_str(),
                    s.reason.c_str(), s.pose[0], s.pose[1], s.pose[2], s.pose[3], s.pose[4],
                    s.pose[5], s.contact_state.c_str());
      csv += buf;
    }
    char name[64];
    std::snprintf(name, sizeof name, "insertion-%03d.csv", ins.index);
    write_file_atomically(dir / name, csv);
  }
}

}  // namespace rac::cell
