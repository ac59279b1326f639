#include "rt/cell/app/console_commands.hpp"

#include <cctype>
#include <cstdio>
#include <optional>
#include <set>

#include "nnc/motion.hpp"
#include "rt/cell/app/console_control.hpp"
#include "rt/cell/console/console_params_text.hpp"
#include "rt/cell/app/console_queries.hpp"
#include "rt/cell/console/console_status_text.hpp"
#include "rt/cell/app/record_commands.hpp"
#include "rt/cell/campaign/campaign_loop.hpp"
#include "rt/cell/campaign/campaign_plan.hpp"
#include "rt/cell/campaign/campaign_report.hpp"
#include "rt/cell/config/kb_paths.hpp"
#include "rt/cell/faults/inject_spec.hpp"
#include "rt/cell/insertion/insertion_procedure.hpp"
#include "rt/core/rt_capability.hpp"

namespace rac::cell {

bool ConsoleSession::record_job(std::string_view topic, std::string_view outcome) {
  // Only a job's end (done|failed|cancelled ...), not progress or control events.
  const bool ran = outcome.starts_with("done") || outcome.starts_with("failed");
  if (!ran && !outcome.starts_with("cancelled")) return false;
  std::lock_guard lock(mutex);
  last_job = std::string(topic) + " " + std::string(outcome);
  return ran;
}

void refresh_kb_view(CellController& cell, ConsoleSession& s, std::string taken) {
  std::filesystem::path file;
  {
    std::lock_guard lock(s.mutex);
    file = s.kb_file;
  }
  KbView view = describe_knowledge_base(cell.nnc(), file);
  std::lock_guard lock(s.mutex);
  s.kb_view = std::move(view);
  s.kb_view_taken = std::move(taken);
}

console::JobWait ConsoleSession::wait_for(console::ClientId client) {
  std::lock_guard lock(mutex);
  return refuse_when_busy.contains(client) ? console::JobWait::kRefuse : console::JobWait::kQueue;
}

namespace {

using console::CommandCall;
using console::ErrorCode;
using console::Reply;

Reply ok(std::string text) { return Reply::success(std::move(text)); }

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

// ---- command groups --------------------------------------------------------------------

void add_status(console::CommandRegistry& reg, CellController& cell, console::JobRunner& jobs,
                ConsoleSession& s) {
  reg.add_simple("status", "controller state: clock, safety, knowledge base, link, RT",
                 [&](const CommandCall&) {
                   return ok(status_line(cell) + " job=" +
                             (jobs.running() ? jobs.running_topic() : std::string("none")));
                 });
  reg.add_simple("result", "the last finished job's outcome (insert, campaign, kb, ...)",
                 [&](const CommandCall&) {
                   std::lock_guard lock(s.mutex);
                   return ok(s.last_job);
                 });
  reg.add_simple("latency", "histogram summaries of the three loops and the ALTER deadline monitor",
                 [&](const CommandCall&) { return ok(latency_line(cell)); });
  reg.add_simple("faults", "the event log (safety trips, link events)", [&](const CommandCall&) {
    const auto events = cell.event_log();
    std::string out = std::to_string(events.size()) + " events";
    const std::size_t from = events.size() > 20 ? events.size() - 20 : 0;
    for (std::size_t i = from; i < events.size(); ++i) out += " | " + events[i];
    return ok(out);
  });
}

void add_safety(console::CommandRegistry& reg, CellController& cell, console::JobRunner& jobs,
                ConsoleSession& s) {
  // Jobs queued behind the present one would only meet the safe state: they are dropped, and
  // each one's client is told (EVENT <topic> cancelled ...).
  reg.add_emergency("stop", "finish the present step, then hold (waiting jobs are cancelled)",
                    [&](const CommandCall&) {
                      cell.safety().trip(SafetyCause::kOperatorStop, cell.clock().now());
                      (void)jobs.cancel_waiting("by the operator's stop");
                      return ok("holding after the present step");
                    });
  reg.add_emergency("estop", "safe state now: zero increments, NNC paused, jobs stopped",
                    [&](const CommandCall&) {
                      cell.safety().trip(SafetyCause::kEmergencyStop, cell.clock().now());
                      (void)jobs.cancel_waiting("by the operator's estop");
                      jobs.request_stop();
                      return ok("safe state");
                    });
  reg.add_simple("reset",
                 "leave the safe state (only for causes that are gone; never the e-stop: "
                 "'acknowledge estop')",
                 [&](const CommandCall& call) {
                   return console::start_job(
                       jobs, "reset",
                       [&](std::stop_token) {
                         const auto r = cell.reset();
                         std::string out = "cleared";
                         for (auto c : r.cleared) out.append(" ").append(to_string(c));
                         out.append("; still active");
                         for (auto c : r.still_active) out.append(" ").append(to_string(c));
                         if (cell.safety().active(SafetyCause::kEmergencyStop)) {
                           out +=
                               " (the e-stop needs 'acknowledge estop' from the client holding "
                               "control)";
                         }
                         if (!r.still_active.empty()) throw console::JobFailed(out);
                         return out;
                       },
                       s.wait_for(call.client));
                 });
  reg.add({"inject",
           {{"spec", console::non_empty()}},
           1,
           1,
           "plan a fault: KIND@WHERE[:ARG], e.g. alter-stall@cycle=120:35ms",
           [&](const CommandCall& c) {
             try {
               cell.inject(parse_inject_spec(c.args[0]));
               return ok("planned " + c.args[0]);
             } catch (const InjectSpecError& e) {
               return Reply::error(ErrorCode::kBadArguments, e.what());
             }
           }});
}

void add_learning(console::CommandRegistry& reg, CellController& cell, console::JobRunner& jobs,
                  ConsoleSession& s) {
  reg.add({"learn",
           {console::choice("state", {"on", "off", "start", "stop"})},
           1,
           1,
           "learning state for the next insertion: on, off (PKB only), start (drop the EKB), stop",
           [&](const CommandCall& c) {
             // One parser (nnc's) and one field (the cell's): `get learning` and `status` read it.
             cell.set_learning(*nnc::parse_learning_state(c.args[0]));
             return ok("learning " + std::string(nnc::to_string(cell.learning())) +
                       " from the next insertion");
           }});
  reg.add({"teach",
           {console::choice("motion", {"X+", "X-", "Y+", "Y-", "Z+", "Z-", "Rx+", "Rx-", "Ry+",
                                       "Ry-", "Rz+", "Rz-"})},
           1,
           1,
           "record the present steady pattern with this motion (a primitive pair)",
           [&](const CommandCall& c) {
             const auto motion = *nnc::parse_motion(c.args[0]);
             return console::start_job(
                 jobs, "teach",
                 [&cell, motion](std::stop_token) {
                   cell.teach(motion);
                   return "taught " + std::string(nnc::to_string(motion));
                 },
                 s.wait_for(c.client));
           }});
  reg.add({"kb load",
           {{"file", console::non_empty()}},
           1,
           1,
           "load a knowledge base file (PKB or EKB) from the KB directory (the telemetry dir)",
           [&](const CommandCall& c) {
             std::filesystem::path file;
             try {
               file = confined_kb_path(s.kb_dir, c.args[0]);
             } catch (const KbPathError& e) {
               return Reply::error(ErrorCode::kNotAllowed, e.what());
             }
             if (!std::filesystem::is_regular_file(file)) {
               return Reply::error(ErrorCode::kBadArguments, "kb load: no file " + c.args[0]);
             }
             return console::start_job(
                 jobs, "kb",
                 [&cell, &s, file, name = c.args[0]](std::stop_token) {
                   cell.load_knowledge_base(file);
                   std::lock_guard lock(s.mutex);
                   s.kb_file = file;
                   return "loaded " + name;
                 },
                 s.wait_for(c.client));
           }});
  reg.add({"kb save",
           {{"file", console::non_empty()}, console::choice("--force", {"--force"})},
           1,
           2,
           "save the knowledge base into the KB directory (atomic; --force replaces a non-KB file)",
           [&](const CommandCall& c) {
             std::filesystem::path file;
             try {
               file = confined_kb_path(s.kb_dir, c.args[0]);
               check_kb_save_target(file, c.args.size() == 2);
             } catch (const KbPathError& e) {
               return Reply::error(ErrorCode::kNotAllowed, e.what());
             }
             return console::start_job(
                 jobs, "kb",
                 [&cell, file, name = c.args[0]](std::stop_token) {
                   cell.save_knowledge_base(file);
                   return "saved " + name;
                 },
                 s.wait_for(c.client));
           }});
  reg.add_simple(
      "kb show", "the knowledge base: file, pairs (PKB, learnt), categories per motion, checksum",
      [&](const CommandCall&) {
        const std::string running = jobs.running_topic();
        std::lock_guard lock(s.mutex);
        auto lines = s.kb_view.lines;
        lines.push_back("as of " + s.kb_view_taken +
                        (running.empty() ? "" : "; " + running + " runs and may change it"));
        return Reply::multiline(std::move(lines), s.kb_view.last);
      });
}

void add_motion(console::CommandRegistry& reg, CellController& cell, console::JobRunner& jobs,
                ConsoleSession& s) {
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
             return ok("next insertion at " + c.args[0] + " " + c.args[1] + " " + c.args[2]);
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
             return ok("parts " + c.args[0]);
           }});
  reg.add_simple("insert", "run one insertion from the placed offset",
                 [&](const CommandCall& call) {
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
                 });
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

void add_params(console::CommandRegistry& reg, CellController& cell, ConsoleSession& s) {
  reg.add({"get",
           {console::choice("param", {"learning", "parts", "offset", "max_steps", "end_depth_mm"})},
           1,
           1,
           "read a run-time parameter",
           [&](const CommandCall& c) {
             std::lock_guard lock(s.mutex);
             const auto& p = c.args[0];
             if (p == "learning")
               return ok("learning " + std::string(nnc::to_string(cell.learning())));
             if (p == "parts") return ok("parts " + s.parts);
             if (p == "offset") {
               char buf[96];
               std::snprintf(buf, sizeof buf, "offset %.3f %.3f %.3f", s.offset[0], s.offset[1],
                             s.offset[2]);
               return ok(buf);
             }
             return ok(p + " " + get_param(cell, p));
           }});
  reg.add({"set",
           {console::choice("param", {"max_steps", "end_depth_mm"}),
            {"value", console::number_in(0.5, 100000)}},
           2,
           2,
           "change a parameter that is safe to change at run time (applies to the next insertion)",
           [&](const CommandCall& c) {
             const auto err = set_param(cell, c.args[0], *console::parse_number(c.args[1]));
             if (!err.empty()) return Reply::error(ErrorCode::kBadArguments, err);
             return ok(c.args[0] + " " + c.args[1]);
           }});
}

// One job runs at a time; others queue behind it (at most JobRunner::kMaxWaiting), unless the
// client asked to be told "busy" instead.
void add_jobs(console::CommandRegistry& reg, console::JobRunner& jobs, ConsoleSession& s) {
  reg.add_simple("jobs show", "the running job and the jobs waiting behind it, in order",
                 [&](const CommandCall&) {
                   const std::string running = jobs.running_topic();
                   std::string out = "running=" + (running.empty() ? "none" : running);
                   const auto waiting = jobs.waiting_topics();
                   out += " waiting=" + std::to_string(waiting.size()) +
                          " limit=" + std::to_string(console::JobRunner::kMaxWaiting);
                   for (const auto& topic : waiting) out += " " + topic;
                   return ok(out);
                 });
  reg.add({"jobs queue",
           {console::choice("on|off", {"on", "off"})},
           1,
           1,
           "this connection's jobs wait behind a running one (on, the default) or are refused "
           "with ERR busy (off)",
           [&](const CommandCall& c) {
             std::lock_guard lock(s.mutex);
             if (c.args[0] == "off") {
               s.refuse_when_busy.insert(c.client);
               return ok("jobs queue off: a job while another runs gets ERR busy");
             }
             s.refuse_when_busy.erase(c.client);
             return ok("jobs queue on: a job while another runs waits its turn");
           }});
  reg.add_simple("jobs cancel", "drop the waiting jobs (the running one goes on; 'stop' ends it)",
                 [&](const CommandCall&) {
                   return ok("cancelled " +
                             std::to_string(jobs.cancel_waiting("by 'jobs cancel'")) +
                             " waiting job(s)");
                 });
}

}  // namespace

void register_console_commands(console::CommandRegistry& registry, CellController& cell,
                               console::JobRunner& jobs, ConsoleSession& session) {
  // Every command goes through the control gate (console_control.hpp): a command added here
  // changes the cell, and is refused to read-only clients, unless the gate lists it as
  // read-only.
  console::CommandRegistry all;
  add_status(all, cell, jobs, session);
  register_query_commands(all, cell, jobs, session.units);
  add_safety(all, cell, jobs, session);
  add_control_commands(all, cell, jobs, session);
  add_learning(all, cell, jobs, session);
  add_motion(all, cell, jobs, session);
  add_params(all, cell, session);
  add_jobs(all, jobs, session);
  add_record_commands(all, cell, session);
  for (const auto* spec : all.commands()) registry.add(gate_by_control(*spec, session));
}

}  // namespace rac::cell
