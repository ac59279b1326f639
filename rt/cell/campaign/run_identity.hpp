#pragma once
// What makes a report reproducible and comparable: the seed, when it started (UTC), the
// effective configuration (rac.toml after defaults) and the learning profile's settings as
// read. The software version and the host (kernel, PREEMPT_RT, CPUs) are added by to_json()
// itself, so every report carries them.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "rt/cell/config/rac_config.hpp"

namespace rac::cell {

struct RunIdentity {
  std::optional<std::uint64_t> seed;
  std::string started_utc;   // ISO 8601, "2026-12-17T14:20:03Z"
  std::string config_json;   // the effective RacConfig as a JSON object
  std::string profile_json;  // the profile file's settings as a JSON object
};

/// Taken when a campaign starts: now, the seed, the configuration and the profile file.
/// @throw ConfigError when the profile file does not parse (it was loaded before, so rarely)
[[nodiscard]] RunIdentity identify_run(const RacConfig& config,
                                       const std::filesystem::path& profile_file,
                                       std::optional<std::uint64_t> seed);

/// The effective configuration as a JSON object (every section and key of config/rac.toml).
[[nodiscard]] std::string config_to_json(const RacConfig& config);

/// Now, UTC, ISO 8601 to the second.
[[nodiscard]] std::string utc_now_iso8601();

}  // namespace rac::cell
