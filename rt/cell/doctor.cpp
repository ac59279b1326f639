#include "rt/cell/doctor.hpp"

#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <string>
#include <vector>

#include "rt/cell/campaign/cellsim_links.hpp"
#include "rt/cell/config/rac_config.hpp"
#include "rt/core/realtime_thread.hpp"
#include "rt/core/rt_capability.hpp"
#include "rt/core/thread_placement.hpp"

namespace rac::cell {
namespace {

// The placement rac.toml asks for (defaults when it cannot be read), the simulator's
// threads as rac starts them on the real clock (cellsim_links.hpp).
std::vector<rt::ThreadSetup> planned_threads() {
  RacConfig config;
  try {
    config = load_rac_config(find_config_dir("") / "rac.toml");
  } catch (const std::exception&) {
    // defaults: the doctor reports the machine, a broken config is rac's own error
  }
  const ThreadsConfig& t = config.threads;
  std::vector<rt::ThreadSetup> out{{"rac-sampler", t.sampler_cpu, t.sampler_priority},
                                   {"rac-alter", t.alter_cpu, t.alter_priority},
                                   {"rac-nnc", t.nnc_cpu, t.nnc_priority}};
  const auto sim =
      simulator_placement(t);  // --dsp-cpu C --dsp-priority P --val-cpu C --val-priority P
  out.push_back({"cellsim-jr3", std::stoi(sim[1]), std::stoi(sim[3])});
  out.push_back({"cellsim-val", std::stoi(sim[5]), std::stoi(sim[7])});
  return out;
}

// Starts a thread with `setup`, reads what the kernel gave it, ends it.
std::string trial(const rt::ThreadSetup& setup) {
  std::atomic<pid_t> tid{0};
  std::atomic<bool> done{false};
  rt::RtThread thread;
  thread.start({setup.name, setup.cpu, setup.priority, 0}, [&] {
    tid.store(static_cast<pid_t>(::syscall(SYS_gettid)));
    while (!done.load()) ::usleep(1000);
  });
  std::string got = "not found";
  for (const auto& p : rt::read_thread_placement()) {
    if (p.tid != tid.load()) continue;
    got = "cpu ";
    got += p.allowed;
    got += ' ';
    got += p.policy;
    if (p.priority > 0) got += ' ' + std::to_string(p.priority);
  }
  done.store(true);
  thread.join();
  std::string line = "asked cpu ";
  line += setup.cpu < 0 ? std::string("any") : std::to_string(setup.cpu);
  line += setup.priority > 0 ? " SCHED_FIFO " + std::to_string(setup.priority)
                             : std::string(" SCHED_OTHER");
  line += "; got ";
  line += got;
  if (!thread.report().affinity.ok || !thread.report().scheduler.ok) {
    line += " (";
    line += thread.report().to_text();
    line += ')';
  }
  return line;
}

}  // namespace

int run_doctor(std::ostream& out) {
  const rt::Capabilities caps = rt::probe_capabilities();
  for (const auto& line : caps.lines) out << line.key << ": " << line.value << "\n";
  for (const auto& setup : planned_threads())
    out << "thread." << setup.name << ": " << trial(setup) << "\n";
  int shortfalls = 0;
  for (const auto& line : caps.lines) shortfalls += !line.advice.empty();
  out << "shortfalls: " << shortfalls << "\n";
  for (const auto& line : caps.lines) {
    if (!line.advice.empty()) out << "advice." << line.key << ": " << line.advice << "\n";
  }
  return 0;
}

}  // namespace rac::cell
