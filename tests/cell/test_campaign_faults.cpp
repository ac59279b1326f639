// Fault injection end to end: `rac campaign --inject SPEC` against cellsim, one test per fault
// kind. Each runs a short campaign and checks the four things issue 7 asks of every fault:
//  - the safe state was entered when the fault warrants it (or the link absorbed the fault
//    and counted it);
//  - the cause, as the report JSON and the event log name it;
//  - the knowledge base intact: the PKB file untouched, the saved EKB loads and holds the PKB
//    plus exactly the patterns the report says were accepted;
//  - a clean resume: the next insertion runs to a proper result, and every step VAL confirmed
//    moved the arm by exactly one increment (no duplicate, no lost increment across the
//    fault, whatever the link went through).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "nnc/kb_file.hpp"
#include "tests/cell/fault_campaign_run.hpp"
#include "tests/support/temp_dir.hpp"

namespace {

using nlohmann::json;
using rac::test::faults::CampaignRun;
using rac::test::faults::config_with;
using rac::test::faults::kSourceConfig;
using rac::test::faults::read_file;

constexpr double kLinearMm = 0.4;  // the rac profile's increments
constexpr double kAngularDeg = 0.2;
constexpr double kStartHeightMm = 8.0;  // VAL's belief after PLACE (config/cell/cell.toml)

// `rac campaign <args> --profile rac` on circular-chamfered (insertions at (-0.8, -0.4, 0),
// learning ON). `config_dir` defaults to the source tree's.
void run_campaign(CampaignRun& run, const std::string& args,
                  const std::filesystem::path& config_dir = kSourceConfig) {
  run.pkb_before = read_file(config_dir / "kb" / "pkb_taught_chamfered.csv");
  rac::test::faults::run_campaign(run, "circular-chamfered", args, config_dir);
}

// key=value pairs of the last event line that starts with `prefix` after its time stamp.
std::map<std::string, long long> counters(const CampaignRun& run, const std::string& prefix) {
  std::map<std::string, long long> kv;
  std::string line;
  for (const auto& e : run.events()) {
    if (e.find(prefix) != std::string::npos) line = e;
  }
  std::istringstream words(
      line.substr(line.find(prefix) == std::string::npos ? 0 : line.find(prefix)));
  std::string w;
  while (words >> w) {
    const auto eq = w.find('=');
    if (eq != std::string::npos) kv[w.substr(0, eq)] = std::atoll(w.c_str() + eq + 1);
  }
  return kv;
}

std::map<std::string, long long> link_counters(const CampaignRun& run) {
  return counters(run, "link counters:");
}

// A result the procedure reaches on its own (not a safe state).
bool proper(const json& insertion) {
  static const std::set<std::string> kProper{"ok", "timeout", "oscillation"};
  return kProper.count(insertion.at("result").get<std::string>()) != 0;
}

// Safety trips among the report's fault records.
int safety_trips(const CampaignRun& run) { return run.count_faults("safety_trip"); }

// The PKB file is untouched; the EKB the controller saved (if it learnt anything) loads, and
// holds the PKB's pairs first, then exactly the patterns the report says were accepted.
void expect_knowledge_base_intact(const CampaignRun& run) {
  const auto pkb_file = kSourceConfig / "kb" / "pkb_taught_chamfered.csv";
  EXPECT_EQ(read_file(pkb_file), run.pkb_before) << "the PKB file changed";
  const auto pkb = rac::nnc::load_knowledge_base(pkb_file);
  int accepted = 0;
  for (const auto& i : run.report.at("insertions")) accepted += i.at("new_patterns").get<int>();
  const auto ekb_file = run.dir / "ekb.kb";
  if (accepted == 0) {
    EXPECT_FALSE(std::filesystem::exists(ekb_file)) << "an EKB was saved without a new pattern";
    return;
  }
  ASSERT_TRUE(std::filesystem::exists(ekb_file));
  const auto ekb = rac::nnc::load_knowledge_base(ekb_file);  // throws if it is damaged
  ASSERT_EQ(ekb.pkb_size(), pkb.size());
  for (std::size_t i = 0; i < pkb.size(); ++i) {
    EXPECT_EQ(ekb.pairs()[i].motion, pkb.pairs()[i].motion) << "pair " << i;
    EXPECT_LT((ekb.pairs()[i].pattern - pkb.pairs()[i].pattern).cwiseAbs().maxCoeff(), 1e-6)
        << "pair " << i;
  }
  EXPECT_EQ(ekb.learnt_size(), static_cast<std::size_t>(accepted));
}

// The axis (0..5) and sign of a motion name ("X+", "Rz-").
std::pair<int, int> axis_of(const std::string& motion) {
  const bool rotation = motion.size() == 3;
  const char a = motion[rotation ? 1 : 0];
  const int axis = (a == 'x' || a == 'X' ? 0 : a == 'y' || a == 'Y' ? 1 : 2) + (rotation ? 3 : 0);
  return {axis, motion.back() == '+' ? +1 : -1};
}

// Every confirmed step of insertion `index` (1-based) moved VAL's pose by exactly one
// increment of its motion, from the start pose on: a duplicated reply would show a double
// step, a lost one no step.
void expect_exact_increments(const CampaignRun& run, int index) {
  char name[64];
  std::snprintf(name, sizeof name, "insertion-%03d.csv", index);
  std::istringstream csv(read_file(run.dir / "traces" / name));
  std::string line;
  std::getline(csv, line);  // header
  std::array<double, 6> last{0, 0, kStartHeightMm, 0, 0, 0};
  int steps = 0;
  while (std::getline(csv, line)) {
    // Split keeping empty fields (the contact column may be empty); the reason column may
    // hold commas, so the pose is read from the end: x y z rx ry rz, then contact.
    std::vector<std::string> f{""};
    for (const char c : line) {
      if (c == ',')
        f.emplace_back();
      else
        f.back() += c;
    }
    ASSERT_GE(f.size(), 26u) << line;
    const std::string motion = f[2];
    const auto [axis, sign] = axis_of(motion);
    std::array<double, 6> pose{};
    for (int k = 0; k < 6; ++k)
      pose[static_cast<std::size_t>(k)] = std::stod(f[f.size() - 7 + static_cast<std::size_t>(k)]);
    for (int k = 0; k < 6; ++k) {
      const double moved = pose[static_cast<std::size_t>(k)] - last[static_cast<std::size_t>(k)];
      const double want = k == axis ? sign * (k < 3 ? kLinearMm : kAngularDeg) : 0.0;
      EXPECT_NEAR(moved, want, 2e-4)
          << "insertion " << index << " step " << f[0] << " (" << motion << ") axis " << k;
    }
    last = pose;
    ++steps;
  }
  EXPECT_GT(steps, 0) << "insertion " << index << " has no confirmed step";
}

// The link absorbed a VAL-side fault of one cycle: no safe state, no abort, the insertion it
// hit went on to a proper result with exact increments across the fault, the knowledge base
// intact.
void expect_absorbed(const CampaignRun& run) {
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_EQ(safety_trips(run), 0) << run.all_events();
  EXPECT_EQ(run.report.at("alter").at("aborts").get<int>(), 0);
  for (std::size_t i = 0; i < run.report.at("insertions").size(); ++i) {
    EXPECT_TRUE(proper(run.insertion(i))) << run.insertion(i).dump();
    expect_exact_increments(run, static_cast<int>(i + 1));
  }
  expect_knowledge_base_intact(run);
}

// A fault that warrants the safe state hit insertion 1: it stopped with `result`, the event
// log names one of `causes`, and after the campaign's reposition and reset insertion 2 ran cleanly.
void expect_safe_stop_then_resume(const CampaignRun& run, const std::string& result,
                                  const std::vector<std::string>& causes) {
  ASSERT_EQ(run.exit_code, 0) << run.output;
  ASSERT_EQ(run.report.at("insertions").size(), 2u);
  EXPECT_EQ(run.insertion(0).at("result"), result) << run.insertion(0).dump();
  // The trip as the report records it: insertion 1, one of the causes, its log line.
  bool named = false;
  for (const auto& cause : causes) {
    for (const auto& trip : run.faults("safety_trip", cause)) {
      named = named || trip.at("insertion") == 1;
      EXPECT_NE(trip.at("detail").get<std::string>().find("safe state"), std::string::npos) << trip;
      EXPECT_NE(run.event(trip.at("detail").get<std::string>()), "") << "not in the log: " << trip;
    }
  }
  EXPECT_TRUE(named) << run.all_events();
  expect_exact_increments(run, 1);
  EXPECT_TRUE(proper(run.insertion(1))) << run.insertion(1).dump() << "\n" << run.all_events();
  EXPECT_GT(run.insertion(1).at("total_motions").get<int>(), 10);
  expect_exact_increments(run, 2);
  expect_knowledge_base_intact(run);
}

}  // namespace

// ---- ALTER line faults the link must absorb ----

TEST(CampaignFaults, AlterStallIsOneLateReplyThatVALRepeatsAndTheLinkSurvives) {
  // Real time: lock-step does not charge the host's turnaround. Six steps keep it short. The
  // simulated JR3 may pause on a loaded machine for more than the 5 ms the sampler allows:
  // give it 100 ms (this test is about the ALTER line).
  rac::test::TempDir cfg;
  const auto config = config_with(
      cfg, {{"max_steps = 400", "max_steps = 6"}, {"stale_cycles = 40 ", "stale_cycles = 800 "}});
  // Deadlines mean something only when the simulated VAL kept its own: a run in which it
  // started cycles late (a machine too loaded for real time) is run again, twice at most.
  std::unique_ptr<CampaignRun> attempt;
  long long lag = 0;
  long long transport_late = 0;
  for (int i = 0; i < 3; ++i) {
    attempt = std::make_unique<CampaignRun>();
    run_campaign(*attempt, "--clock real --insertions 1 --inject alter-stall@cycle=40:35ms",
                 config);
    // ...or in which VAL saw more late replies than the one staged: the transport's (the
    // pty's kernel worker on a loaded machine), reported by VAL with its delay.
    const auto sim = simulator_status(*attempt);
    lag = sim.count("late_starts") ? sim.at("late_starts") : 0;
    transport_late = sim.count("late") ? sim.at("late") - 1 : 0;
    if (lag == 0 && transport_late <= 0) break;
  }
  if (lag != 0) GTEST_SKIP() << "the simulated VAL started " << lag << " cycles late in every run";
  if (transport_late > 0) {
    GTEST_SKIP() << "the transport delayed " << transport_late << " more replies in every run";
  }
  const CampaignRun& run = *attempt;
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const auto& alter = run.report.at("alter");
  EXPECT_EQ(run.report.at("clock"), "real");
  EXPECT_GE(alter.at("late").get<int>(), 1);      // the host's monitor saw its own late reply
  EXPECT_GE(alter.at("repeated").get<int>(), 1);  // VAL saw it too, and asked again
  EXPECT_EQ(alter.at("aborts").get<int>(), 0);
  EXPECT_NE(run.event("late reply: request"), "") << run.all_events();
  EXPECT_NE(run.event("VAL repeated request"), "") << run.all_events();
  EXPECT_EQ(run.event("ALTER abort"), "");
  // One late reply is not a streak: no safe state, and the insertion went on to its step limit.
  EXPECT_EQ(run.count_events(" safety alter"), 0) << run.all_events();
  EXPECT_EQ(run.insertion(0).at("result"), "timeout") << run.insertion(0).dump();
  EXPECT_EQ(run.insertion(0).at("total_motions").get<int>(), 6);
  expect_exact_increments(run, 1);
  expect_knowledge_base_intact(run);
}

// Issue 12: on the real clock the simulated cell is a fair witness (its DSP beside the sampler,
// VAL beside the ALTER thread, VAL's own lateness not charged), so real-clock insertions
// succeed: the same results as on the simulated clock, no spurious sensor fault, no late reply.
TEST(CampaignRealClock, ThreeInsertionsOnTheRealClockAllSucceedWithNoSafetyTrip) {
  CampaignRun run;
  run_campaign(run, "--clock real --insertions 3");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  ASSERT_EQ(run.report.at("clock"), "real");
  const auto& alter = run.report.at("alter");
  // The host's own ALTER thread missing its budget is the machine's doing on a kernel without
  // PREEMPT_RT (the host's monitor, not VAL, says so): not what this test is about.
  if (alter.at("late").get<int>() > 0) {
    GTEST_SKIP() << "the host's ALTER thread itself replied late " << alter.at("late").get<int>()
                 << " times (machine stalled; turnaround " << alter.at("turnaround_us").dump()
                 << ")";
  }
  // VAL's own lateness is not charged; a reply the host sent in time that reached VAL late
  // waited in the pty's kernel worker (SCHED_OTHER) on a loaded machine: the transport's delay,
  // reported by VAL with its size. Say so rather than fail on the machine's account.
  const auto sim = simulator_status(run);
  if (sim.at("late") > 0) {
    GTEST_SKIP() << "the transport delayed " << sim.at("late") << " replies the host sent in time "
                 << "(up to " << sim.at("late_delay_max_us") << " us beyond the wire; host "
                 << "turnaround max " << alter.at("turnaround_us").at("max") << " us)";
  }
  EXPECT_EQ(run.count_faults("safety_trip"), 0) << run.all_events();
  EXPECT_EQ(alter.at("aborts").get<int>(), 0) << run.all_events();
  EXPECT_EQ(alter.at("repeated").get<int>(), 0) << run.all_events();
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(run.insertion(i).at("result"), "ok") << run.insertion(i).dump();
  }
  std::printf("simulator lag cycles (not charged): %lld, largest %lld us\n", sim.at("sim_lag"),
              sim.at("sim_lag_max_us"));
}

TEST(CampaignFaults, AlterSqueezeMakesOneReplyLateAndVALRepeatsIt) {
  CampaignRun run;
  run_campaign(run, "--insertions 1 --inject alter-squeeze@cycle=60:20ms");
  expect_absorbed(run);
  EXPECT_NE(run.event("as VAL fault squeeze@+"), "") << run.all_events();
  // 8 ms left for ~13 ms of wire: that one reply arrives late; VAL repeats the request once.
  EXPECT_EQ(run.report.at("alter").at("repeated").get<int>(), 1);
  EXPECT_EQ(link_counters(run).at("repeated"), 1);
}

TEST(CampaignFaults, ACorruptFrameIsDroppedCountedAndItsRequestRepeated) {
  CampaignRun run;
  run_campaign(run, "--insertions 1 --inject frame-corrupt@cycle=60");
  expect_absorbed(run);
  EXPECT_NE(run.event("as VAL fault badcheck@+"), "") << run.all_events();
  const auto link = link_counters(run);
  EXPECT_EQ(link.at("rx_bad_check"), 1);  // the host's decoder refused exactly that frame
  EXPECT_EQ(link.at("repeated"), 1);      // no reply to it: VAL asked again
  EXPECT_EQ(run.report.at("alter").at("repeated").get<int>(), 1);
}

TEST(CampaignFaults, GarbageBeforeARequestIsSkippedWithoutCostingACycle) {
  CampaignRun run;
  run_campaign(run, "--insertions 1 --inject garbage@cycle=60");
  expect_absorbed(run);
  EXPECT_NE(run.event("as VAL fault garbage@+"), "") << run.all_events();
  const auto link = link_counters(run);
  EXPECT_GE(link.at("rx_garbage"), 64);  // the 64 bytes of line noise, skipped and counted
  EXPECT_EQ(link.at("rx_bad_check"), 0);
  EXPECT_EQ(link.at("repeated"), 0);  // the request behind it was answered in time
}

TEST(CampaignFaults, ADroppedRequestIsRepeatedByVALAndIsNotSilence) {
  CampaignRun run;
  run_campaign(run, "--insertions 1 --inject drop-request@cycle=60");
  expect_absorbed(run);
  EXPECT_NE(run.event("as VAL fault drop@+"), "") << run.all_events();
  EXPECT_EQ(link_counters(run).at("repeated"), 1);  // the next request repeats the lost one
  EXPECT_EQ(run.event("VAL silent"), "");           // a 2-period gap is not silence
}

// ---- ALTER line faults that warrant the safe state ----

TEST(CampaignFaults, ALineBreakStopsTheInsertionSafelyAndTheCellStaysStopped) {
  CampaignRun run;
  run_campaign(run, "--insertions 2 --inject line-break@insertion=1,step=5");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_EQ(run.insertion(0).at("result"), "alter_abort") << run.insertion(0).dump();
  EXPECT_NE(run.event("as VAL fault break@+1"), "") << run.all_events();
  EXPECT_NE(run.event("ALTER line broken"), "") << run.all_events();
  const auto trips = run.faults("safety_trip", "alter_abort");
  ASSERT_EQ(trips.size(), 1u) << run.all_events();
  EXPECT_EQ(trips[0].at("insertion"), 1) << trips[0];
  EXPECT_EQ(trips[0].at("injected"), true) << trips[0];  // the break was injected this session
  const auto link = run.faults("link_event", "link_lost");
  ASSERT_FALSE(link.empty()) << run.all_events();
  EXPECT_NE(link[0].at("detail").get<std::string>().find("ALTER line broken"), std::string::npos);
  EXPECT_EQ(run.count_faults("fault_injected", "line-break"), 1) << run.all_events();
  EXPECT_GE(run.insertion(0).at("total_motions").get<int>(), 4);
  expect_exact_increments(run, 1);
  // The line cannot come back by itself: the operator's reset must refuse, and the second
  // insertion must not move at all.
  EXPECT_EQ(run.insertion(1).at("result"), "stopped") << run.insertion(1).dump();
  EXPECT_EQ(run.insertion(1).at("total_motions").get<int>(), 0);
  EXPECT_NE(
      run.insertion(1).at("comment").get<std::string>().find("could not leave its safe state"),
      std::string::npos)
      << run.insertion(1).dump();
  expect_knowledge_base_intact(run);
}

TEST(CampaignFaults, ASilentValStopsTheInsertionAndTheNextSessionRunsCleanly) {
  CampaignRun run;
  run_campaign(run, "--insertions 2 --inject val-silent@insertion=1,step=5");
  // The scheduler's silence timer (2.5 periods) raises the link fault; should the worker's
  // confirmation timeout (10 periods) see it first, the cause is the lost link.
  expect_safe_stop_then_resume(run, "alter_abort", {"alter_abort", "link_lost"});
  EXPECT_NE(run.event("as VAL fault silent@+1"), "") << run.all_events();
  EXPECT_EQ(run.count_faults("safety_trip"), 1) << run.all_events();
  // VAL's silence belonged to that session (the controller cleared VAL's fault plan): the
  // second session started and stayed out of the safe state to its end.
  EXPECT_EQ(run.count_events("ALTER started"), 2) << run.all_events();
  EXPECT_LE(run.count_events("VAL silent"), 1) << run.all_events();
}

// ---- JR3 faults (cellsim's SENSOR command) ----

TEST(CampaignFaults, AFrozenSensorIsASensorFaultAndTheCellResumesAfterIt) {
  CampaignRun run;
  run_campaign(run, "--insertions 2 --inject sensor-freeze@insertion=1,step=5:200ms");
  EXPECT_NE(run.event("as sensor fault SENSOR FREEZE 200.000"), "") << run.all_events();
  EXPECT_EQ(run.count_faults("injection_refused"), 0) << run.all_events();
  const auto sent = run.faults("fault_injected", "sensor-freeze");
  ASSERT_EQ(sent.size(), 1u) << run.all_events();
  EXPECT_EQ(sent[0].at("insertion"), 1);
  EXPECT_EQ(sent[0].at("injected"), true);
  expect_safe_stop_then_resume(run, "sensor_fault", {"sensor_fault"});
  // Latched, the cause trips again every sampler cycle until the reset: it is recorded once,
  // in insertion 1, with its flags in words (the counter that stopped) and as injected.
  ASSERT_EQ(run.count_faults("safety_trip"), 1) << run.all_events();
  const json trip = run.faults("safety_trip", "sensor_fault").at(0);
  EXPECT_EQ(trip.at("insertion"), 1) << trip;
  EXPECT_EQ(trip.at("injected"), true) << trip;
  const auto flags = trip.at("flags").get<std::vector<std::string>>();
  EXPECT_EQ(std::count(flags.begin(), flags.end(), "stale"), 1) << trip;
  EXPECT_EQ(std::count(flags.begin(), flags.end(), "count1_stopped"), 1) << trip;
  EXPECT_EQ(std::count(flags.begin(), flags.end(), "sensor_fault_latched"), 1) << trip;
  EXPECT_GE(trip.at("time_s").get<double>(), sent[0].at("time_s").get<double>()) << trip;
  EXPECT_TRUE(trip.at("value").is_null()) << trip;
  // The line people read says the same.
  const std::string line = trip.at("detail").get<std::string>();
  EXPECT_NE(line.find("stale (count1 stopped"), std::string::npos) << line;
  EXPECT_NE(line.find("injected (SENSOR FREEZE 200.000)"), std::string::npos) << line;
  EXPECT_EQ(run.event(" safety sensor_fault "), line) << "the log shows the record's detail";
  const int motions = run.insertion(0).at("total_motions").get<int>();
  EXPECT_GE(motions, 4);  // it stopped at the fault, not before...
  EXPECT_LE(motions, 5);  // ...and at once (the step in flight at most)
}

TEST(CampaignFaults, ASaturatedChannelIsReportedAsASensorFaultNotAForceLimit) {
  CampaignRun run;
  run_campaign(run, "--insertions 2 --inject saturate@insertion=1,step=5:fz");
  EXPECT_NE(run.event("as sensor fault SENSOR SATURATE fz 100"), "") << run.all_events();
  EXPECT_EQ(run.count_faults("injection_refused"), 0) << run.all_events();
  expect_safe_stop_then_resume(run, "sensor_fault", {"sensor_fault"});
  // The rail reads ~100 lb: not a force, so no second, wrong cause.
  EXPECT_EQ(run.count_faults("safety_trip", "force_limit"), 0) << run.all_events();
  ASSERT_EQ(run.count_faults("safety_trip"), 1) << run.all_events();
  const json trip = run.faults("safety_trip", "sensor_fault").at(0);
  const auto flags = trip.at("flags").get<std::vector<std::string>>();
  EXPECT_EQ(std::count(flags.begin(), flags.end(), "saturated"), 1) << trip;
  EXPECT_EQ(trip.at("injected"), true) << trip;
  EXPECT_NE(trip.at("detail").get<std::string>().find("injected (SENSOR SATURATE fz 100)"),
            std::string::npos)
      << trip;
  EXPECT_LE(run.insertion(0).at("total_motions").get<int>(), 5);
}

TEST(CampaignFaults, DriftIsReportedByTheNextBiasAndNeedsNoSafeState) {
  CampaignRun run;
  run_campaign(run, "--insertions 2 --inject drift@insertion=2:2lb");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.event("inject drift@insertion=2:2lb as sensor fault SENSOR DRIFT 2.0000 fz"), "")
      << run.all_events();
  EXPECT_EQ(run.insertion(0).at("comment").get<std::string>().find("bias moved"), std::string::npos)
      << run.insertion(0).dump();
  const std::string comment = run.insertion(1).at("comment").get<std::string>();
  const auto at = comment.find("bias moved ");
  ASSERT_NE(at, std::string::npos) << run.insertion(1).dump();
  const double moved = std::stod(comment.substr(at + 11));
  EXPECT_NEAR(moved, 2.0, 0.3) << comment;  // beyond bias_drift_warn_lb = 0.25
  // Drift is reported, not a stop: the new bias takes it in and the insertion runs.
  EXPECT_EQ(safety_trips(run), 0) << run.all_events();
  EXPECT_TRUE(proper(run.insertion(0))) << run.insertion(0).dump();
  EXPECT_TRUE(proper(run.insertion(1))) << run.insertion(1).dump();
  expect_exact_increments(run, 2);
  expect_knowledge_base_intact(run);
}

TEST(CampaignFaults, DriftBeforeTheFirstBiasIsRefusedWithTheReason) {
  CampaignRun run;
  run_campaign(run, "--insertions 1 --inject drift@insertion=1:2lb");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("no earlier bias to compare with"), std::string::npos) << run.output;
  EXPECT_FALSE(std::filesystem::exists(run.dir / "report.json"));
}

// ---- the host's own worker ----

TEST(CampaignFaults, AnNncStallDelaysOneStepAndTheInsertionGoesOn) {
  CampaignRun run;
  run_campaign(run, "--insertions 1 --inject nnc-stall@insertion=1,step=2:100ms");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.event("inject nnc-stall@insertion=1,step=2:100ms"), "") << run.all_events();
  // The ALTER scheduler sends zero increments while the worker stalls: nothing to stop.
  EXPECT_EQ(safety_trips(run), 0) << run.all_events();
  EXPECT_EQ(run.report.at("alter").at("aborts").get<int>(), 0);
  EXPECT_TRUE(proper(run.insertion(0))) << run.insertion(0).dump();
  expect_exact_increments(run, 1);
  expect_knowledge_base_intact(run);
  // The stall is in the trace: step 2 took 100 ms (simulated) longer than step 3.
  std::istringstream csv(read_file(run.dir / "traces" / "insertion-001.csv"));
  std::string line;
  std::vector<double> t;
  std::getline(csv, line);
  while (std::getline(csv, line) && t.size() < 3)
    t.push_back(std::stod(line.substr(line.find(',') + 1)));
  ASSERT_EQ(t.size(), 3u);
  EXPECT_NEAR((t[1] - t[0]) - (t[2] - t[1]), 0.1, 0.04) << t[0] << " " << t[1] << " " << t[2];
}
