#include "rt/cell/app/console_motion.hpp"

#include <cstdio>
#include <optional>
#include <set>

#include "rt/cell/campaign/campaign_loop.hpp"
#include "rt/cell/campaign/campaign_plan.hpp"
#include "rt/cell/campaign/campaign_report.hpp"
#include "rt/cell/insertion/insertion_procedure.hpp"

namespace rac::cell {
namespace {

using console::CommandCall;
using console::ErrorCode;
using console::Reply;

std::string insertion_summary(const InsertionReport& r) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "insertion %d result=%s motions=%d alignment=%d exploration=%d new_patterns=%d "
                "depth_mm=%.2f max_force_lb=%.2f",
                r.index, r.result.c_str(), r.total_motions, r.alignment_motions,
                r.exploration_motions, r.new_patterns, r.depth_mm, r.max_force_lb);
  return buf;
}

// "EVENT insertion job=campaign campaign=NAME index=1 of=2 result=ok ..." after every insertion
// a console job runs (or, held, does not run: ran=no): key=value words a script can split.
void publish_insertion(console::JobRunner& jobs, const InsertionReport& r, std::string_view job,
                       std::string_view campaign, std::size_t of, bool ran) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                " index=%d of=%zu ran=%s result=%s motions=%d new_patterns=%d depth_mm=%.2f "
                "max_force_lb=%.2f",
                r.index, of, ran ? "yes" : "no", r.result.c_str(), r.total_motions, r.new_patterns,
                r.depth_mm, r.max_force_lb);
  std::string text = "job=" + std::string(job);
  if (!campaign.empty()) text += " campaign=" + std::string(campaign);
  jobs.publish("insertion", text + buf);
}

// The insert job: its event says done when the insertion succeeded, failed otherwise (a script
// waiting for it with rac-console --wait-event insert then exits 1).
std::string insertion_outcome(const InsertionReport& r) {
  if (r.result != "ok") throw console::JobFailed(insertion_summary(r));
  return insertion_summary(r);
}

// Commands that move the arm are refused in the safe state: the operator resets first, so a
// stop or e-stop is never left behind by the next command.
std::optional<Reply> refuse_motion_in_safe_state(CellController& cell) {
  if (cell.safety().motion_allowed()) return std::nullopt;
  return Reply::error(ErrorCode::kNotAllowed, "safe state (" + cell.safety().describe_active() +
                                                  "): no motion until 'reset' clears it");
}

// ---- campaigns -------------------------------------------------------------------------

// A campaign checked and ready to start: everything that can be wrong with the operator's
// request is found here, on the console thread, and answered with ERR at once.
struct ConsoleCampaign {
  CampaignPlan plan;
  std::filesystem::path kb;   // the knowledge base the campaign starts from
  std::filesystem::path dir;  // report.json and traces/ go here
};

std::filesystem::path find_campaign_file(const std::string& arg,
                                         const std::filesystem::path& config_dir) {
  if (std::filesystem::is_regular_file(arg)) return arg;
  const auto named = config_dir / "campaigns" / (arg + ".toml");
  if (std::filesystem::is_regular_file(named)) return named;
  throw CampaignError("campaign " + arg + ": no such file (nor " + named.string() + ")");
}

void check_parts_exist(const CampaignPlan& plan, const std::filesystem::path& config_dir) {
  std::set<std::string> parts;
  for (const auto& i : plan.insertions) parts.insert(i.parts);
  for (const auto& p : parts) {
    const auto file = config_dir / "cell" / (p + ".toml");
    if (!std::filesystem::is_regular_file(file)) {
      throw CampaignError(plan.name + ": parts " + p + ": no " + file.string());
    }
  }
}

// @throw CampaignError naming the file and the problem.
ConsoleCampaign prepare_campaign(ConsoleSession& s, const std::string& arg,
                                 std::optional<std::int64_t> count) {
  std::filesystem::path config_dir, out_dir;
  {
    std::lock_guard lock(s.mutex);
    config_dir = s.config_dir;
    out_dir = s.out_dir;
  }
  ConsoleCampaign c;
  c.plan = load_campaign(find_campaign_file(arg, config_dir));
  if (count && static_cast<std::size_t>(*count) < c.plan.insertions.size()) {
    c.plan.insertions.resize(static_cast<std::size_t>(*count));
  }
  check_parts_exist(c.plan, config_dir);
  c.kb = config_dir / c.plan.kb;
  if (!std::filesystem::is_regular_file(c.kb)) {
    throw CampaignError(c.plan.name + ": kb " + c.plan.kb + ": no " + c.kb.string());
  }
  char folder[160];
  {
    std::lock_guard lock(s.mutex);
    std::snprintf(folder, sizeof folder, "campaign-%03d-%s", ++s.campaigns, c.plan.name.c_str());
  }
  c.dir = out_dir / folder;
  return c;
}

// The console's campaign job runs the one campaign loop; its hooks publish an event after
// every insertion and the progress, and the job's stop holds the rest.
CampaignReport run_console_campaign(CellController& cell, console::JobRunner& jobs,
                                    const CampaignPlan& plan, const std::stop_token& stop) {
  int done = 0, successes = 0;
  CampaignLoopHooks hooks;
  hooks.cancelled = [&stop]() -> std::string {
    return stop.stop_requested() ? "the campaign job was stopped" : "";
  };
  hooks.after_insertion = [&](const InsertionReport& r, std::size_t total, bool ran) {
    ++done;
    successes += r.result == "ok" ? 1 : 0;
    publish_insertion(jobs, r, "campaign", plan.name, total, ran);
    jobs.publish("progress", "job=campaign campaign=" + plan.name +
                                 " done=" + std::to_string(done) + " of=" + std::to_string(total) +
                                 " ok=" + std::to_string(successes) +
                                 " failed=" + std::to_string(done - successes));
  };
  return run_plan(cell, plan, hooks);
}

// The campaign job: start from the campaign's knowledge base, run, write the report like
// `rac campaign` does (report.json and one trace CSV per insertion).
std::string campaign_job(CellController& cell, console::JobRunner& jobs, ConsoleSession& s,
                         const ConsoleCampaign& c, const std::stop_token& stop) {
  cell.load_knowledge_base(c.kb);
  {
    std::lock_guard lock(s.mutex);
    s.kb_file = c.kb;
  }
  const CampaignReport report = run_console_campaign(cell, jobs, c.plan, stop);
  std::filesystem::create_directories(c.dir);
  const auto json = c.dir / "report.json";
  write_file_atomically(json, to_json(report));
  write_traces(c.dir / "traces", report);
  const auto summary = summarise(report).overall;
  return c.plan.name + ": " + std::to_string(summary.successes) + "/" +
         std::to_string(summary.insertions) + " ok, profile " + report.profile + "; report " +
         json.string();
}

Reply start_campaign(CellController& cell, console::JobRunner& jobs, ConsoleSession& s,
                     const CommandCall& call) {
  if (auto refusal = refuse_motion_in_safe_state(cell)) return *refusal;
  // Checked before the campaign is numbered, so a refused one leaves no gap in the folders.
  const console::JobWait wait = s.wait_for(call.client);
  if (const std::string other = jobs.running_topic(); !other.empty()) {
    if (wait == console::JobWait::kRefuse)
      return Reply::error(ErrorCode::kBusy, other + " is running");
    if (jobs.waiting_topics().size() >= console::JobRunner::kMaxWaiting) {
      return Reply::error(ErrorCode::kBusy, other + " is running and " +
                                                std::to_string(console::JobRunner::kMaxWaiting) +
                                                " jobs wait (the queue's limit)");
    }
  }
  std::optional<std::int64_t> count;
  if (call.args.size() > 1) count = console::parse_integer(call.args[1]);
  ConsoleCampaign c;
  try {
    c = prepare_campaign(s, call.args[0], count);
  } catch (const CampaignError& e) {
    return Reply::error(ErrorCode::kBadArguments, e.what());
  }
  Reply reply = console::start_job(
      jobs, "campaign",
      [&cell, &jobs, &s, c](std::stop_token stop) { return campaign_job(cell, jobs, s, c, stop); },
      wait);
  if (!reply.ok) return reply;
  reply.text += " " + c.plan.name + ": " + std::to_string(c.plan.insertions.size()) +
                " insertions from " + c.plan.kb + ", profile " + cell.profile().name;
  if (c.plan.profile != cell.profile().name) {
    reply.text += " (the campaign names profile " + c.plan.profile + ")";
  }
  reply.text += "; report " + (c.dir / "report.json").string();
  return reply;
}

// The insert job: one insertion from the placed offset, numbered only when it started.
Reply start_insertion(CellController& cell, console::JobRunner& jobs, ConsoleSession& s,
                      const CommandCall& call) {
  if (auto refusal = refuse_motion_in_safe_state(cell)) return *refusal;
  InsertionPlan plan;
  int index = 0;
  {
    std::lock_guard lock(s.mutex);
    plan.parts = s.parts;
    plan.offset = s.offset;
    plan.learning = cell.learning();
    index = s.insertions + 1;
  }
  Reply reply = console::start_job(
      jobs, "insert",
      [&cell, &jobs, plan, index](std::stop_token) {
        const InsertionReport r = cell.insert(plan, index);
        publish_insertion(jobs, r, "insert", "", 1, true);
        return insertion_outcome(r);
      },
      s.wait_for(call.client));
  if (reply.ok) {
    std::lock_guard lock(s.mutex);
    s.insertions = index;  // counted only when it started
  }
  return reply;
}

// place, parts: where and with what the next insertion starts (simulation).
void add_placement(console::CommandRegistry& reg, ConsoleSession& s) {
  reg.add({"place",
           {{"dx", console::number_in(-20, 20)},
            {"dy", console::number_in(-20, 20)},
            {"drz", console::number_in(-45, 45)}},
           3,
           3,
           "simulation: the next insertion starts at this offset [mm mm deg]",
           [&](const CommandCall& c) {
             std::lock_guard lock(s.mutex);
             s.offset = {*console::parse_number(c.args[0]), *console::parse_number(c.args[1]),
                         *console::parse_number(c.args[2])};
             return Reply::success("next insertion at " + c.args[0] + " " + c.args[1] + " " +
                                   c.args[2]);
           }});
  reg.add({"parts",
           {{"name", console::non_empty()}},
           1,
           1,
           "simulation: parts for the next insertion (config/cell/NAME.toml)",
           [&](const CommandCall& c) {
             std::lock_guard lock(s.mutex);
             const auto file = s.config_dir / "cell" / (c.args[0] + ".toml");
             if (c.args[0].find('/') != std::string::npos ||
                 !std::filesystem::is_regular_file(file)) {
               return Reply::error(ErrorCode::kBadArguments,
                                   "parts " + c.args[0] + ": no " + file.string());
             }
             s.parts = c.args[0];
             return Reply::success("parts " + c.args[0]);
           }});
}

// insert, campaign, bias: the jobs that move the arm or the sensor.
void add_motion_jobs(console::CommandRegistry& reg, CellController& cell, console::JobRunner& jobs,
                     ConsoleSession& s) {
  reg.add_simple("insert", "run one insertion from the placed offset",
                 [&](const CommandCall& call) { return start_insertion(cell, jobs, s, call); });
  reg.add({"campaign",
           {{"file", console::non_empty()}, {"insertions", console::integer_in(1, 100000)}},
           1,
           2,
           "run a campaign (config/campaigns/NAME.toml or a path) from its knowledge base, only "
           "the first N insertions when given (report JSON under the daemon's --out)",
           [&](const CommandCall& c) { return start_campaign(cell, jobs, s, c); }});
  reg.add({"bias",
           {},
           0,
           0,
           "tare the sensor in free space (next insertion re-biases too)",
           [&](const CommandCall& call) {
             return console::start_job(
                 jobs, "bias",
                 [&cell](std::stop_token) {
                   if (!cell.bias_now()) throw console::JobFailed("bias failed (sensor fault)");
                   return std::string("biased");
                 },
                 s.wait_for(call.client));
           }});
}

}  // namespace

void add_motion_commands(console::CommandRegistry& registry, CellController& cell,
                         console::JobRunner& jobs, ConsoleSession& session) {
  add_placement(registry, session);
  add_motion_jobs(registry, cell, jobs, session);
}

}  // namespace rac::cell
