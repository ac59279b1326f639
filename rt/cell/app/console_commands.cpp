#include "rt/cell/app/console_commands.hpp"

#include <cstdio>

#include "nnc/motion.hpp"
#include "rt/cell/campaign/campaign_plan.hpp"
#include "rt/cell/campaign/campaign_runner.hpp"
#include "rt/cell/faults/inject_spec.hpp"

namespace rac::cell {
namespace {

using console::ArgSpec;
using console::CommandCall;
using console::Reply;

Reply ok(std::string text) { return Reply::success(std::move(text)); }

std::string insertion_summary(const InsertionReport& r) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "insertion %d result=%s motions=%d alignment=%d exploration=%d new_patterns=%d depth_mm=%.2f max_force_lb=%.2f",
                r.index, r.result.c_str(), r.total_motions, r.alignment_motions, r.exploration_motions,
                r.new_patterns, r.depth_mm, r.max_force_lb);
  return buf;
}

void add_status(console::CommandRegistry& reg, CellController& cell, console::JobRunner& jobs) {
  reg.add_simple("status", "controller state: clock, safety, knowledge base, link, RT", [&](const CommandCall&) {
    return ok(cell.status_line() + " job=" + (jobs.running() ? jobs.running_topic() : std::string("none")));
  });
  reg.add_simple("latency", "histogram summaries of the three loops and the ALTER deadline monitor",
                 [&](const CommandCall&) { return ok(cell.latency_line()); });
  reg.add_simple("faults", "the event log (safety trips, link events)", [&](const CommandCall&) {
    const auto events = cell.faults();
    std::string out = std::to_string(events.size()) + " events";
    const std::size_t from = events.size() > 20 ? events.size() - 20 : 0;
    for (std::size_t i = from; i < events.size(); ++i) out += " | " + events[i];
    return ok(out);
  });
}

void add_safety(console::CommandRegistry& reg, CellController& cell, console::JobRunner& jobs) {
  reg.add_simple("stop", "finish the present step, then hold", [&](const CommandCall&) {
    cell.safety().trip(SafetyCause::kOperatorStop, rt::real_clock().now());
    return ok("holding after the present step");
  });
  reg.add_simple("estop", "safe state now: zero increments, NNC paused", [&](const CommandCall&) {
    cell.safety().trip(SafetyCause::kEmergencyStop, rt::real_clock().now());
    jobs.request_stop();
    return ok("safe state");
  });
  reg.add_simple("reset", "leave the safe state (only for causes that are gone)", [&](const CommandCall&) {
    return console::start_job(jobs, "reset", [&](std::stop_token) {
      const auto r = cell.reset();
      std::string out = "cleared";
      for (auto c : r.cleared) out.append(" ").append(to_string(c));
      out.append("; still active");
      for (auto c : r.still_active) out.append(" ").append(to_string(c));
      return out;
    });
  });
  reg.add({"inject", {{"spec", console::non_empty()}}, 1, 1,
           "plan a fault: KIND@WHERE[:ARG], e.g. alter-stall@cycle=120:35ms",
           [&](const CommandCall& c) {
             try {
               cell.inject(parse_inject_spec(c.args[0]));
               return ok("planned " + c.args[0]);
             } catch (const InjectSpecError& e) {
               return Reply::error(console::ErrorCode::kBadArguments, e.what());
             }
           }});
}

void add_learning(console::CommandRegistry& reg, CellController& cell, console::JobRunner& jobs,
                  ConsoleSession& s) {
  reg.add({"learn", {{"state", console::one_of({"on", "off", "start", "stop"})}}, 1, 1,
           "learning state for the next insertion: on, off (PKB only), start (drop the EKB), stop",
           [&](const CommandCall& c) {
             std::string state = c.args[0];
             for (auto& ch : state) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
             std::lock_guard lock(s.mutex);
             s.learning = state;
             return ok("learning " + state + " from the next insertion");
           }});
  reg.add({"teach", {{"motion", console::one_of({"X+", "X-", "Y+", "Y-", "Z+", "Z-", "Rx+", "Rx-", "Ry+", "Ry-", "Rz+", "Rz-"})}}, 1, 1,
           "record the present steady pattern with this motion (a primitive pair)",
           [&](const CommandCall& c) {
             const auto motion = *nnc::parse_motion(c.args[0]);
             return console::start_job(jobs, "teach", [&cell, motion](std::stop_token) {
               cell.teach(motion);
               return "taught " + std::string(nnc::to_string(motion));
             });
           }});
  reg.add({"kb load", {{"file", console::non_empty()}}, 1, 1, "load a knowledge base file (PKB or EKB)",
           [&](const CommandCall& c) {
             const std::filesystem::path file = c.args[0];
             return console::start_job(jobs, "kb", [&cell, file](std::stop_token) {
               cell.load_knowledge_base(file);
               return "loaded " + file.string();
             });
           }});
  reg.add({"kb save", {{"file", console::non_empty()}}, 1, 1, "save the knowledge base (atomic write)",
           [&](const CommandCall& c) {
             const std::filesystem::path file = c.args[0];
             return console::start_job(jobs, "kb", [&cell, file](std::stop_token) {
               cell.save_knowledge_base(file);
               return "saved " + file.string();
             });
           }});
  reg.add_simple("kb show", "knowledge base size, PKB and learnt pairs", [&](const CommandCall&) {
    return ok(cell.status_line());
  });
}

void add_motion(console::CommandRegistry& reg, CellController& cell, console::JobRunner& jobs,
                ConsoleSession& s) {
  reg.add({"place", {{"dx", console::number_in(-20, 20)}, {"dy", console::number_in(-20, 20)}, {"drz", console::number_in(-45, 45)}},
           3, 3, "simulation: the next insertion starts at this offset [mm mm deg]",
           [&](const CommandCall& c) {
             std::lock_guard lock(s.mutex);
             s.offset = {*console::parse_number(c.args[0]), *console::parse_number(c.args[1]), *console::parse_number(c.args[2])};
             return ok("next insertion at " + c.args[0] + " " + c.args[1] + " " + c.args[2]);
           }});
  reg.add({"parts", {{"name", console::non_empty()}}, 1, 1, "simulation: parts for the next insertion (config/cell/NAME.toml)",
           [&](const CommandCall& c) {
             std::lock_guard lock(s.mutex);
             s.parts = c.args[0];
             return ok("parts " + c.args[0]);
           }});
  reg.add_simple("insert", "run one insertion from the placed offset", [&](const CommandCall&) {
    InsertionPlan plan;
    int index = 0;
    {
      std::lock_guard lock(s.mutex);
      plan.parts = s.parts;
      plan.offset = s.offset;
      plan.learning = s.learning;
      index = ++s.insertions;
    }
    return console::start_job(jobs, "insert", [&cell, plan, index](std::stop_token) {
      return insertion_summary(cell.insert(plan, index));
    });
  });
  reg.add({"campaign", {{"file", console::non_empty()}}, 1, 1, "run a campaign file on this cell",
           [&](const CommandCall& c) {
             std::filesystem::path file = c.args[0];
             {
               std::lock_guard lock(s.mutex);
               if (!std::filesystem::exists(file)) file = s.config_dir / "campaigns" / (c.args[0] + ".toml");
             }
             return console::start_job(jobs, "campaign", [&cell, file](std::stop_token stop) {
               const CampaignPlan plan = load_campaign(file);
               const CampaignReport r = run_plan(cell, plan, true, [&stop] { return stop.stop_requested(); });
               int ok_count = 0;
               for (const auto& i : r.insertions) ok_count += i.result == "ok";
               return plan.name + ": " + std::to_string(ok_count) + "/" + std::to_string(r.insertions.size()) + " ok";
             });
           }});
  reg.add({"bias", {}, 0, 0, "tare the sensor in free space (next insertion re-biases too)",
           [&](const CommandCall&) {
             return console::start_job(jobs, "bias", [&cell](std::stop_token) {
               return cell.bias_now() ? std::string("biased") : std::string("bias failed");
             });
           }});
}

void add_params(console::CommandRegistry& reg, CellController& cell, ConsoleSession& s) {
  reg.add({"get", {{"param", console::one_of({"learning", "parts", "offset", "max_steps", "end_depth_mm"})}}, 1, 1,
           "read a run-time parameter", [&](const CommandCall& c) {
             std::lock_guard lock(s.mutex);
             const auto& p = c.args[0];
             if (p == "learning") return ok("learning " + s.learning);
             if (p == "parts") return ok("parts " + s.parts);
             if (p == "offset") {
               char buf[96];
               std::snprintf(buf, sizeof buf, "offset %.3f %.3f %.3f", s.offset[0], s.offset[1], s.offset[2]);
               return ok(buf);
             }
             return ok(p + " " + cell.get_param(p));
           }});
  reg.add({"set", {{"param", console::one_of({"max_steps", "end_depth_mm"})}, {"value", console::number_in(0.5, 100000)}}, 2, 2,
           "change a parameter that is safe to change at run time (applies to the next insertion)",
           [&](const CommandCall& c) {
             const auto err = cell.set_param(c.args[0], *console::parse_number(c.args[1]));
             if (!err.empty()) return Reply::error(console::ErrorCode::kBadArguments, err);
             return ok(c.args[0] + " " + c.args[1]);
           }});
}

}  // namespace

void register_console_commands(console::CommandRegistry& registry, CellController& cell,
                               console::JobRunner& jobs, ConsoleSession& session) {
  add_status(registry, cell, jobs);
  add_safety(registry, cell, jobs);
  add_learning(registry, cell, jobs, session);
  add_motion(registry, cell, jobs, session);
  add_params(registry, cell, session);
}

}  // namespace rac::cell
