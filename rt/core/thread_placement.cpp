#include "rt/core/thread_placement.hpp"

#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace rac::rt {
namespace {

std::string policy_name(int policy) {
  switch (policy) {
    case SCHED_OTHER:
      return "SCHED_OTHER";
    case SCHED_FIFO:
      return "SCHED_FIFO";
    case SCHED_RR:
      return "SCHED_RR";
    case SCHED_BATCH:
      return "SCHED_BATCH";
    case SCHED_IDLE:
      return "SCHED_IDLE";
    default:
      return "policy" + std::to_string(policy);
  }
}

std::string short_policy(const std::string& policy) {
  if (policy == "SCHED_FIFO") return "fifo";
  if (policy == "SCHED_RR") return "rr";
  if (policy == "SCHED_OTHER") return "other";
  std::string s = policy;
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// /proc/<pid>/task/<tid>/stat: "tid (comm) state ..."; the fields after the last ')' are
// numbered from 3 (state). processor is field 39, rt_priority 40, policy 41 (proc(5)).
bool read_stat(const std::filesystem::path& stat, ThreadPlacement& p) {
  std::ifstream in(stat);
  std::string line;
  if (!std::getline(in, line)) return false;
  const auto close = line.rfind(')');
  if (close == std::string::npos) return false;
  std::istringstream fields(line.substr(close + 1));
  std::string f;
  int policy = -1;
  for (int index = 3; fields >> f; ++index) {
    if (index == 39) p.last_cpu = std::stoi(f);
    if (index == 40) p.priority = std::stoi(f);
    if (index == 41) {
      policy = std::stoi(f);
      break;
    }
  }
  if (policy < 0) return false;
  p.policy = policy_name(policy);
  return true;
}

std::string allowed_cpus(pid_t tid) {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (::sched_getaffinity(tid, sizeof set, &set) != 0) return "?";
  std::vector<int> cpus;
  for (int c = 0; c < CPU_SETSIZE; ++c) {
    if (CPU_ISSET(c, &set)) cpus.push_back(c);
  }
  return cpu_list(cpus);
}

}  // namespace

std::string cpu_list(const std::vector<int>& cpus) {
  std::string out;
  for (std::size_t i = 0; i < cpus.size();) {
    std::size_t j = i;
    while (j + 1 < cpus.size() && cpus[j + 1] == cpus[j] + 1) ++j;
    if (!out.empty()) out += ',';
    out += std::to_string(cpus[i]);
    if (j > i) out += '-' + std::to_string(cpus[j]);
    i = j + 1;
  }
  return out;
}

std::string ThreadPlacement::to_token() const {
  std::string n = name;
  std::replace(n.begin(), n.end(), ' ', '_');
  std::replace(n.begin(), n.end(), ',', '_');
  return n + ":cpu" + std::to_string(last_cpu) + "/" + allowed + ":" + short_policy(policy) +
         (priority > 0 ? std::to_string(priority) : "");
}

std::vector<ThreadPlacement> read_thread_placement(pid_t pid) {
  std::vector<ThreadPlacement> out;
  const std::filesystem::path tasks = std::filesystem::path("/proc") /
                                      (pid == 0 ? std::string("self") : std::to_string(pid)) /
                                      "task";
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(tasks, ec)) {
    ThreadPlacement p;
    try {
      p.tid = static_cast<pid_t>(std::stol(entry.path().filename().string()));
    } catch (const std::exception&) {
      continue;
    }
    std::ifstream comm(entry.path() / "comm");
    if (!std::getline(comm, p.name) || !read_stat(entry.path() / "stat", p)) continue;
    p.allowed = allowed_cpus(p.tid);
    out.push_back(std::move(p));
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.tid < b.tid; });
  return out;
}

std::string placement_tokens(pid_t pid) {
  std::string out;
  for (const auto& p : read_thread_placement(pid)) {
    if (!out.empty()) out += ',';
    out += p.to_token();
  }
  return out;
}

}  // namespace rac::rt
