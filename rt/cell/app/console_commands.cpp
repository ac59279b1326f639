#include "rt/cell/app/console_commands.hpp"

#include <cctype>
#include <cstdio>
#include <optional>
#include <set>

#include "nnc/motion.hpp"
#include "rt/cell/app/console_control.hpp"
#include "rt/cell/app/console_motion.hpp"
#include "rt/cell/app/console_queries.hpp"
#include "rt/cell/app/record_commands.hpp"
#include "rt/cell/config/kb_paths.hpp"
#include "rt/cell/console/console_params_text.hpp"
#include "rt/cell/console/console_status_text.hpp"
#include "rt/cell/faults/inject_spec.hpp"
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

// ---- command groups --------------------------------------------------------------------

void add_status(console::CommandRegistry& reg, CellController& cell, console::JobRunner& jobs,
                ConsoleSession& s) {
  reg.add_simple("status", "controller state: clock, safety, knowledge base, link, RT",
                 [&](const CommandCall&) {
                   return Reply::success(
                       status_line(cell) +
                       " job=" + (jobs.running() ? jobs.running_topic() : std::string("none")));
                 });
  reg.add_simple("result", "the last finished job's outcome (insert, campaign, kb, ...)",
                 [&](const CommandCall&) {
                   std::lock_guard lock(s.mutex);
                   return Reply::success(s.last_job);
                 });
  reg.add_simple("latency", "histogram summaries of the three loops and the ALTER deadline monitor",
                 [&](const CommandCall&) { return Reply::success(latency_line(cell)); });
  reg.add_simple("faults", "the event log (safety trips, link events)", [&](const CommandCall&) {
    const auto events = cell.event_log();
    std::string out = std::to_string(events.size()) + " events";
    const std::size_t from = events.size() > 20 ? events.size() - 20 : 0;
    for (std::size_t i = from; i < events.size(); ++i) out += " | " + events[i];
    return Reply::success(out);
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
                      return Reply::success("holding after the present step");
                    });
  reg.add_emergency("estop", "safe state now: zero increments, NNC paused, jobs stopped",
                    [&](const CommandCall&) {
                      cell.safety().trip(SafetyCause::kEmergencyStop, cell.clock().now());
                      (void)jobs.cancel_waiting("by the operator's estop");
                      jobs.request_stop();
                      return Reply::success("safe state");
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
               return Reply::success("planned " + c.args[0]);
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
             return Reply::success("learning " + std::string(nnc::to_string(cell.learning())) +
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
}

// kb load, kb save (jobs: the file stays inside the KB directory), kb show (the view the job
// thread took last).
void add_kb_commands(console::CommandRegistry& reg, CellController& cell, console::JobRunner& jobs,
                     ConsoleSession& s) {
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
               return Reply::success("learning " + std::string(nnc::to_string(cell.learning())));
             if (p == "parts") return Reply::success("parts " + s.parts);
             if (p == "offset") {
               char buf[96];
               std::snprintf(buf, sizeof buf, "offset %.3f %.3f %.3f", s.offset[0], s.offset[1],
                             s.offset[2]);
               return Reply::success(buf);
             }
             return Reply::success(p + " " + get_param(cell, p));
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
             return Reply::success(c.args[0] + " " + c.args[1]);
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
                   return Reply::success(out);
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
               return Reply::success("jobs queue off: a job while another runs gets ERR busy");
             }
             s.refuse_when_busy.erase(c.client);
             return Reply::success("jobs queue on: a job while another runs waits its turn");
           }});
  reg.add_simple("jobs cancel", "drop the waiting jobs (the running one goes on; 'stop' ends it)",
                 [&](const CommandCall&) {
                   return Reply::success("cancelled " +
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
  add_kb_commands(all, cell, jobs, session);
  add_motion_commands(all, cell, jobs, session);
  add_params(all, cell, session);
  add_jobs(all, jobs, session);
  add_record_commands(all, cell, session);
  for (const auto* spec : all.commands()) registry.add(gate_by_control(*spec, session));
}

}  // namespace rac::cell
