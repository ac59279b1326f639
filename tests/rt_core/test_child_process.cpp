// rt::ChildProcess, rt::run_to_end and rt::LineReader against real programs (/bin/sh, cat,
// sleep): exit codes, signals, pipes, files, environment, the wait's deadline, and that no
// descriptor is left open on any path, failures included.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

#include "rt/core/process/child_process.hpp"
#include "rt/core/process/line_reader.hpp"
#include "tests/support/temp_dir.hpp"

namespace {
using namespace std::chrono_literals;
using rac::rt::ChildProcess;
using rac::rt::ExitStatus;
using rac::rt::LineReader;
using rac::rt::ProcessError;
using rac::rt::SpawnOptions;
using rac::rt::Stdio;

std::size_t open_fds() {
  return static_cast<std::size_t>(std::distance(
      std::filesystem::directory_iterator("/proc/self/fd"), std::filesystem::directory_iterator{}));
}

SpawnOptions shell(const std::string& script) {
  return SpawnOptions{.argv = {"/bin/sh", "-c", script}};
}

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), {}};
}

// A process that has not ended (a zombie waiting for whoever adopted it has ended).
bool alive(pid_t pid) {
  const std::string stat = read_text("/proc/" + std::to_string(pid) + "/stat");
  const auto state = stat.rfind(") ");
  return state != std::string::npos && stat.at(state + 2) != 'Z';
}

TEST(ChildProcess, ReportsTheExitCodeOfTheProgram) {
  ChildProcess child(shell("exit 7"));
  EXPECT_GT(child.pid(), 0);
  const ExitStatus s = child.wait();
  EXPECT_TRUE(s.exited());
  EXPECT_EQ(s.code, 7);
  EXPECT_FALSE(s.success());
  EXPECT_EQ(s.describe(), "exit 7");
  EXPECT_FALSE(child.running());
  EXPECT_EQ(child.status()->code, 7);
}

TEST(ChildProcess, ReportsTheSignalThatEndedIt) {
  ChildProcess child(shell("exec sleep 60"));
  EXPECT_TRUE(child.running());
  EXPECT_TRUE(child.signal(SIGKILL));
  const ExitStatus s = child.wait();
  EXPECT_FALSE(s.exited());
  EXPECT_EQ(s.signal, SIGKILL);
  EXPECT_EQ(s.shell_code(), 128 + SIGKILL);
  EXPECT_EQ(s.describe(), "killed by SIGKILL");
  EXPECT_FALSE(child.signal(SIGTERM)) << "a reaped child takes no signal";
}

TEST(ChildProcess, WaitForReturnsAtTheDeadlineWhileTheChildRunsAndAtTheExitWhenItEnds) {
  ChildProcess child(
      SpawnOptions{.argv = {"/bin/sh", "-c", "read line; exit 3"}, .in = Stdio::pipe()});
  ASSERT_FALSE(child.wait_for(50ms)) << "the child waits for its stdin";
  EXPECT_TRUE(child.running());
  ASSERT_EQ(::write(child.stdin_pipe().get(), "go\n", 3), 3);
  // The exit wakes the wait: on a loaded machine it may take long, never the whole minute.
  const auto start = std::chrono::steady_clock::now();
  const auto s = child.wait_for(60s);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->code, 3);
  EXPECT_LT(std::chrono::steady_clock::now() - start, 30s);
}

TEST(ChildProcess, StopEndsAChildThatIgnoresSigtermWithSigkillAfterTheGrace) {
  ChildProcess child(
      SpawnOptions{.argv = {"/bin/sh", "-c", "trap '' TERM; echo armed; while :; do sleep 1; done"},
                   .out = Stdio::pipe()});
  LineReader out(child.stdout_pipe().get());
  ASSERT_EQ(out.next(30s), "armed");
  EXPECT_EQ(child.stop(100ms).signal, SIGKILL);
  EXPECT_EQ(child.stop().signal, SIGKILL) << "stop is idempotent";
}

TEST(ChildProcess, PipesRoundTripThroughTheChild) {
  ChildProcess cat(SpawnOptions{.argv = {"/bin/cat"}, .in = Stdio::pipe(), .out = Stdio::pipe()});
  LineReader out(cat.stdout_pipe().get());
  ASSERT_EQ(::write(cat.stdin_pipe().get(), "one\ntwo\n", 8), 8);
  EXPECT_EQ(out.next(30s), "one");
  EXPECT_EQ(out.next(30s), "two");
  EXPECT_EQ(out.next(20ms), std::nullopt) << "nothing more written yet";
  EXPECT_FALSE(out.ended());
  cat.stdin_pipe().reset();  // cat ends at the end of its input
  EXPECT_EQ(out.next(30s), std::nullopt);
  EXPECT_TRUE(out.ended());
  EXPECT_TRUE(cat.wait().success());
}

TEST(ChildProcess, RunToEndCollectsStdoutAndStderrApartOrTogether) {
  const auto apart = rac::rt::run_to_end(shell("cat; echo err >&2; exit 4"), "in\n", 60s);
  EXPECT_EQ(apart.out, "in\n");
  EXPECT_EQ(apart.err, "err\n");
  EXPECT_EQ(apart.status.code, 4);
  SpawnOptions joined = shell("echo a; echo b >&2; echo c");
  joined.err = Stdio::same_as_stdout();
  const auto together = rac::rt::run_to_end(joined, "", 60s);
  EXPECT_EQ(together.out, "a\nb\nc\n");
  EXPECT_EQ(together.err, "");
}

TEST(ChildProcess, RunToEndServesInputLargerThanAPipeWhileReadingTheOutput) {
  const std::string big(1 << 20, 'x');  // 16 pipe buffers: a writer-first parent would deadlock
  const auto r = rac::rt::run_to_end(SpawnOptions{.argv = {"/bin/cat"}}, big, 60s);
  EXPECT_EQ(r.out.size(), big.size());
  EXPECT_TRUE(r.status.success());
}

TEST(ChildProcess, RunToEndSurvivesAChildThatClosesItsStdinEarly) {
  const auto r = rac::rt::run_to_end(shell("exec 0<&-; echo done"), std::string(1 << 20, 'x'), 60s);
  EXPECT_EQ(r.out, "done\n");
  EXPECT_TRUE(r.status.success());
}

TEST(ChildProcess, RunToEndKillsAChildThatOutlivesTheTimeoutAndSaysSo) {
  try {
    (void)rac::rt::run_to_end(shell("exec sleep 60"), "", 100ms);
    FAIL() << "no timeout";
  } catch (const ProcessError& e) {
    EXPECT_EQ(e.error_number(), ETIMEDOUT);
    EXPECT_NE(std::string(e.what()).find("/bin/sh did not end in"), std::string::npos) << e.what();
  }
}

TEST(ChildProcess, StreamsGoToFilesAndTheWorkingDirectoryIsTheOneAsked) {
  rac::test::TempDir dir;
  std::ofstream(dir / "input.txt") << "from a file\n";
  SpawnOptions o = shell("cat; pwd; echo oops >&2");
  o.in = Stdio::from_file(dir / "input.txt");
  o.out = Stdio::to_file(dir / "log.txt");
  o.err = Stdio::same_as_stdout();
  o.working_dir = dir.path();
  EXPECT_TRUE(ChildProcess(o).wait().success());
  EXPECT_EQ(read_text(dir / "log.txt"),
            "from a file\n" + std::filesystem::canonical(dir.path()).string() + "\noops\n");
}

TEST(ChildProcess, TheEnvironmentIsReplacedOrExtendedAsAsked) {
  ::setenv("RAC_CHILD_PROCESS_TEST", "parent", 1);
  SpawnOptions only = shell("echo \"[$RAC_CHILD_PROCESS_TEST][$RAC_EXTRA]\"");
  only.env = std::vector<std::string>{"RAC_EXTRA=x"};
  EXPECT_EQ(rac::rt::run_to_end(only, "", 60s).out, "[][x]\n");
  SpawnOptions extended = only;
  extended.env = rac::rt::environment_with({"RAC_EXTRA=y", "RAC_CHILD_PROCESS_TEST=child"});
  EXPECT_EQ(rac::rt::run_to_end(extended, "", 60s).out, "[child][y]\n");
  EXPECT_EQ(rac::rt::run_to_end(shell("echo $RAC_CHILD_PROCESS_TEST"), "", 60s).out, "parent\n");
  ::unsetenv("RAC_CHILD_PROCESS_TEST");
}

TEST(ChildProcess, SearchPathFindsAProgramByName) {
  SpawnOptions o{.argv = {"sh", "-c", "exit 5"}, .search_path = true};
  EXPECT_EQ(ChildProcess(o).wait().code, 5);
}

TEST(ChildProcess, TheChildStartsWithSigtermDeliverableEvenWhenTheParentBlocksIt) {
  sigset_t term, old;
  sigemptyset(&term);
  sigaddset(&term, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &term, &old);  // as `rac run` does in every thread
  ChildProcess child(shell("exec sleep 60"));
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  EXPECT_EQ(child.stop(30s).signal, SIGTERM) << "SIGTERM reached it, no SIGKILL needed";
}

TEST(ChildProcess, ItsOwnGroupIsSignalledWhole) {
  SpawnOptions o = shell("sleep 60 & echo $!; wait");
  o.out = Stdio::pipe();
  o.group = SpawnOptions::Group::kOwnGroup;
  ChildProcess child(o);
  LineReader out(child.stdout_pipe().get());
  const auto grandchild = out.next(30s);
  ASSERT_TRUE(grandchild);
  EXPECT_EQ(::getpgid(std::stoi(*grandchild)), child.pid());
  EXPECT_EQ(child.stop(30s).signal, SIGTERM);
  // The grandchild is reparented; its group got SIGTERM and SIGKILL: it ends.
  // Polled: its exit is no event this process can wait on (it is not our child).
  for (int i = 0; i < 3000 && alive(std::stoi(*grandchild)); ++i) ::usleep(10'000);
  EXPECT_FALSE(alive(std::stoi(*grandchild))) << "the grandchild outlived its group's stop";
}

TEST(ChildProcess, ANonexistentProgramIsAClearErrorNamingItAndLeaksNothing) {
  const std::size_t before = open_fds();
  try {
    ChildProcess child(SpawnOptions{.argv = {"/nonexistent/rac-no-such-program"},
                                    .in = Stdio::pipe(),
                                    .out = Stdio::pipe(),
                                    .err = Stdio::pipe()});
    FAIL() << "started " << child.pid();
  } catch (const ProcessError& e) {
    EXPECT_EQ(e.error_number(), ENOENT);
    EXPECT_EQ(std::string(e.what()),
              "cannot start /nonexistent/rac-no-such-program: No such file or directory");
  }
  EXPECT_EQ(open_fds(), before);
}

TEST(ChildProcess, AFileThatCannotBeOpenedIsNamedAndLeaksNothing) {
  const std::size_t before = open_fds();
  SpawnOptions o = shell("exit 0");
  o.in = Stdio::pipe();
  o.out = Stdio::to_file("/nonexistent-dir/log.txt");
  try {
    ChildProcess child(o);
    FAIL() << "started";
  } catch (const ProcessError& e) {
    EXPECT_EQ(std::string(e.what()),
              "/bin/sh: cannot open /nonexistent-dir/log.txt: No such file or directory");
  }
  EXPECT_EQ(open_fds(), before);
  EXPECT_THROW(ChildProcess(SpawnOptions{}), ProcessError) << "an empty argv";
  EXPECT_EQ(open_fds(), before);
}

// With no descriptor left for the pidfd the child cannot be waited for with a deadline: it is
// killed and reaped before the error, and nothing stays open.
TEST(ChildProcess, AChildThatCannotBeWatchedIsEndedAndTheErrorSaysWhy) {
#if defined(RAC_UBSAN)
  // The sanitizer build runs UBSan too, and its vptr check needs a free descriptor of its own:
  // with none left it reports the ProcessError being built as "invalid vptr, memory cannot be
  // printed" (seen in the fresh-clone ASan stage). The Release build runs this test.
  GTEST_SKIP() << "UBSan's vptr check cannot run with no free file descriptor";
#endif
  const std::size_t before = open_fds();
  rlimit old{};
  ASSERT_EQ(::getrlimit(RLIMIT_NOFILE, &old), 0);
  const int lowest_free = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  ASSERT_GE(lowest_free, 0);
  ::close(lowest_free);
  rlimit low = old;
  low.rlim_cur = static_cast<rlim_t>(lowest_free);  // no new descriptor at all
  ASSERT_EQ(::setrlimit(RLIMIT_NOFILE, &low), 0);
  std::string error;
  int error_number = 0;
  try {
    ChildProcess child(shell("exec sleep 60"));
  } catch (const ProcessError& e) {
    error = e.what();
    error_number = e.error_number();
  }
  ASSERT_EQ(::setrlimit(RLIMIT_NOFILE, &old), 0);
  EXPECT_EQ(error_number, EMFILE);
  EXPECT_EQ(error, "/bin/sh: pidfd_open: Too many open files");
  errno = 0;
  EXPECT_EQ(::waitpid(-1, nullptr, WNOHANG), -1) << "a child was left behind";
  EXPECT_EQ(errno, ECHILD);
  EXPECT_EQ(open_fds(), before);
}

TEST(ChildProcess, NoDescriptorOutlivesAChildAndNoneLeaksIntoIt) {
  const std::size_t before = open_fds();
  // What the test runner left open without close-on-exec reaches every child; the baseline
  // is a child with all streams inherited. Three pipes (six descriptors in the parent while
  // it starts) must add none.
  const auto count = [](SpawnOptions o) {
    o.argv = {"/bin/sh", "-c", "ls /proc/self/fd | wc -l"};
    o.out = Stdio::pipe();
    ChildProcess child(o);
    LineReader out(child.stdout_pipe().get());
    const auto n = out.next(30s);
    EXPECT_TRUE(child.wait().success());
    return n.value_or("none");
  };
  const std::string baseline = count(SpawnOptions{});
  EXPECT_EQ(count(SpawnOptions{.in = Stdio::pipe(), .err = Stdio::pipe()}), baseline);
  { ChildProcess running(shell("exec sleep 60")); }  // the destructor stops and reaps it
  EXPECT_EQ(open_fds(), before);
}

TEST(ChildProcess, AMovedChildIsOwnedOnceAndStoppedOnce) {
  ChildProcess a(shell("exec sleep 60"));
  const pid_t pid = a.pid();
  ChildProcess b(std::move(a));
  EXPECT_EQ(b.pid(), pid);
  EXPECT_EQ(a.pid(), -1);  // NOLINT(bugprone-use-after-move): the moved-from state is the test
  EXPECT_FALSE(a.running());
  EXPECT_TRUE(b.running());
  EXPECT_EQ(b.stop(30s).signal, SIGTERM);
}

}  // namespace
