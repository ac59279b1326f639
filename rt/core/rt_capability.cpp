#include "rt/core/rt_capability.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <thread>

namespace rac::rt {
namespace {

std::string read_first_line(const std::string& path, bool* exists = nullptr) {
  std::ifstream in(path);
  if (exists != nullptr) *exists = static_cast<bool>(in);
  std::string line;
  if (in) std::getline(in, line);
  return line;
}

std::string limit_text(rlim_t v) {
  return v == RLIM_INFINITY ? "unlimited" : std::to_string(static_cast<unsigned long long>(v));
}

std::string try_sched_fifo() {
  std::string result;
  std::thread probe([&] {
    sched_param p{};
    p.sched_priority = 1;
    const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p);
    result = rc == 0 ? "" : std::strerror(rc);
  });
  probe.join();
  return result;
}

std::string try_mlockall() {
  if (::mlockall(MCL_CURRENT) != 0) {
    const int err = errno;
    return std::strerror(err);
  }
  ::munlockall();
  return "";
}

}  // namespace

Capabilities probe_capabilities() {
  Capabilities c;
  auto add = [&](std::string key, std::string value, std::string advice = "") {
    c.lines.push_back({std::move(key), std::move(value), std::move(advice)});
  };

  bool has_rt_file = false;
  const std::string rt_flag = read_first_line("/sys/kernel/realtime", &has_rt_file);
  utsname u{};
  ::uname(&u);
  const std::string version = u.version;
  c.preempt_rt = (has_rt_file && rt_flag == "1") || version.find("PREEMPT_RT") != std::string::npos;
  add("kernel", std::string(u.release) + " " + version);
  add("preempt_rt", c.preempt_rt ? "yes" : "no",
      c.preempt_rt ? "" : "install a PREEMPT_RT kernel (Debian: linux-image-rt-amd64) and boot it");

  c.isolated_cpus = read_first_line("/sys/devices/system/cpu/isolated");
  add("isolated_cpus", c.isolated_cpus.empty() ? "none" : c.isolated_cpus,
      c.isolated_cpus.empty() ? "add isolcpus=1 (the ALTER core) to the kernel command line" : "");
  const std::string nohz = read_first_line("/sys/devices/system/cpu/nohz_full");
  add("nohz_full", nohz.empty() || nohz == "(null)" ? "none" : nohz,
      nohz.empty() || nohz == "(null)" ? "add nohz_full=1 rcu_nocbs=1 to the kernel command line" : "");

  const std::string runtime = read_first_line("/proc/sys/kernel/sched_rt_runtime_us");
  add("rt_throttling", runtime.empty() ? "unknown" : (runtime == "-1" ? "off" : "on (" + runtime + " us per period)"),
      runtime == "-1" || runtime.empty() ? "" : "RT throttling can stall a busy RT loop: sysctl kernel.sched_rt_runtime_us=-1 on a dedicated controller");

  rlimit rl{};
  ::getrlimit(RLIMIT_RTPRIO, &rl);
  const bool root = ::geteuid() == 0;
  add("rlimit_rtprio", limit_text(rl.rlim_cur) + (root ? " (root)" : ""),
      rl.rlim_cur >= 90 || root ? "" : "raise it: '@rac - rtprio 95' in /etc/security/limits.d/ or LimitRTPRIO=95 in the unit");
  ::getrlimit(RLIMIT_MEMLOCK, &rl);
  add("rlimit_memlock", limit_text(rl.rlim_cur),
      rl.rlim_cur == RLIM_INFINITY || root ? "" : "raise it: '@rac - memlock unlimited' or LimitMEMLOCK=infinity");

  const std::string fifo_err = try_sched_fifo();
  c.sched_fifo_works = fifo_err.empty();
  add("sched_fifo", c.sched_fifo_works ? "works" : "fails: " + fifo_err,
      c.sched_fifo_works ? "" : "run as root or give the user an RTPRIO limit (above)");
  const std::string lock_err = try_mlockall();
  c.mlockall_works = lock_err.empty();
  add("mlockall", c.mlockall_works ? "works" : "fails: " + lock_err,
      c.mlockall_works ? "" : "raise RLIMIT_MEMLOCK (above)");

  c.cpu_count = static_cast<int>(std::thread::hardware_concurrency());
  add("cpu_count", std::to_string(c.cpu_count),
      c.cpu_count >= 2 ? "" : "the ALTER loop wants a core of its own: use a machine with 2+ cores");
  const std::string governor = read_first_line("/sys/devices/system/cpu/cpu0/cpufreq/scaling_governor");
  add("cpu_governor", governor.empty() ? "unknown" : governor,
      governor.empty() || governor == "performance" ? "" : "set the governor to 'performance' to avoid frequency-change latency");
  return c;
}

}  // namespace rac::rt
