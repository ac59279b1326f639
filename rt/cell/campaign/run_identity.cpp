#include "rt/cell/campaign/run_identity.hpp"

#include <toml++/toml.h>

#include <ctime>
#include <nlohmann/json.hpp>
#include <sstream>

#include "rt/cell/config/toml_reader.hpp"

namespace rac::cell {

std::string config_to_json(const RacConfig& c) {
  const auto& t = c.threads;
  const auto& s = c.sensor;
  const auto& a = c.alter;
  const auto& v = c.supervisor;
  const auto& i = c.insertion;
  nlohmann::json j;
  j["threads"] = {{"sampler_cpu", t.sampler_cpu}, {"sampler_priority", t.sampler_priority},
                  {"alter_cpu", t.alter_cpu},     {"alter_priority", t.alter_priority},
                  {"nnc_cpu", t.nnc_cpu},         {"nnc_priority", t.nnc_priority},
                  {"lock_memory", t.lock_memory}};
  j["sensor"] = {{"source", s.source},
                 {"pci_device", s.pci_device},
                 {"filter", s.filter},
                 {"rate_hz", s.rate_hz},
                 {"sim_rate_hz", s.sim_rate_hz},
                 {"force_limit_lb", s.force_limit_lb},
                 {"moment_limit_lbin", s.moment_limit_lbin},
                 {"stale_cycles", s.stale_cycles},
                 {"settle_s", s.settle_s},
                 {"window_s", s.window_s},
                 {"adaptive_settle", s.adaptive_settle},
                 {"steady_spread_lb", s.steady_spread_lb},
                 {"steady_span_s", s.steady_span_s},
                 {"bias_drift_warn_lb", s.bias_drift_warn_lb}};
  j["alter"] = {{"device", a.device},
                {"baud", a.baud},
                {"period_ms", a.period_ms},
                {"near_miss_fraction", a.near_miss_fraction},
                {"max_linear_mm", a.max_linear_mm},
                {"max_angular_deg", a.max_angular_deg}};
  j["supervisor"] = {{"device", v.device}, {"baud", v.baud}, {"timeout_s", v.timeout_s}};
  j["insertion"] = {{"end_depth_mm", i.end_depth_mm},
                    {"start_height_mm", i.start_height_mm},
                    {"max_steps", i.max_steps},
                    {"oscillation_steps", i.oscillation_steps},
                    {"free_space_lb", i.free_space_lb}};
  j["nnc"] = {{"profile", c.nnc.profile}, {"kb", c.nnc.kb}, {"ekb_file", c.nnc.ekb_file}};
  // The console token is a secret: only whether one is set.
  j["console"] = {{"socket", c.console.socket},
                  {"tcp_port", c.console.tcp_port},
                  {"token_set", !c.console.token.empty()}};
  j["telemetry"] = {{"dir", c.telemetry.dir}};
  return j.dump();
}

std::string utc_now_iso8601() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return buf;
}

RunIdentity identify_run(const RacConfig& config, const std::filesystem::path& profile_file,
                         std::optional<std::uint64_t> seed) {
  RunIdentity id;
  id.seed = seed;
  id.started_utc = utc_now_iso8601();
  id.config_json = config_to_json(config);
  std::ostringstream json;
  json << toml::json_formatter{parse_toml_file(profile_file)};
  id.profile_json = json.str();
  return id;
}

}  // namespace rac::cell
