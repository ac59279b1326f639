#pragma once
// A campaign: the sequence of insertions an operator would run, read from
// config/campaigns/<name>.toml. The file format (every key is checked; unknown keys are errors):
//
//   name    = "circular-chamfered"      # optional, defaults to the file's stem
//   parts   = "circular-chamfered"      # config/cell/<parts>.toml, default for every insertion
//   kb      = "kb/pkb-chamfered.kb"     # knowledge base to start from (relative to config dir)
//   profile = "original"                # learning profile, config/profiles/<profile>.toml
//   seed    = 1                         # simulator seed (arm errors, noise)
//   [[insertion]]                       # one table per insertion, or per run of equal ones
//   offset   = [-0.8, -0.4, 0.0]        # dx [mm], dy [mm], dRz [deg] from the hole centre
//   learning = "ON"                     # ON | OFF | START | STOP (nnc::parse_learning_state)
//   repeat   = 9                        # optional, default 1
//   parts    = "square-chamfered"       # optional override
//
//   [random]                            # instead of [[insertion]]: seeded random offsets
//   count = 200                         # per envelope
//   learning = "ON"
//   [[random.envelope]]
//   name = "original"  xy_mm = 1.5  rz_deg = 3.0
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "rt/cell/insertion/insertion_plan.hpp"

namespace rac::cell {

class CampaignError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CampaignPlan {
  std::string name;
  std::string kb;
  std::string profile = "original";
  std::uint64_t seed = 1;
  std::vector<InsertionPlan> insertions;
};

/// Reads and validates a campaign file. @throw CampaignError "FILE: key: reason".
CampaignPlan load_campaign(const std::filesystem::path& file);

}  // namespace rac::cell
