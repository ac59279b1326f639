#include "rt/cell/campaign/campaign_plan.hpp"

#include <toml++/toml.h>

#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <set>

#include "rt/cell/config/toml_reader.hpp"

namespace rac::cell {
namespace {

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& key,
                       const std::string& why) {
  throw CampaignError(file.string() + ": " + key + ": " + why);
}

void check_keys(const std::filesystem::path& file, const std::string& where, const toml::table& t,
                const std::set<std::string>& allowed) {
  for (const auto& [k, v] : t) {
    if (allowed.count(std::string(k.str())) == 0) {
      fail(file, where + std::string(k.str()), "unknown key");
    }
  }
}

// The one learning-state parser (nnc's); the file and key name what it refused.
nnc::LearningState learning_of(const std::filesystem::path& file, const std::string& key,
                               const toml::node_view<const toml::node>& node) {
  if (!node) return nnc::LearningState::kOn;
  const auto text = node.value<std::string>();
  const auto state = text ? nnc::parse_learning_state(*text) : std::nullopt;
  if (!state) {
    fail(file, key,
         "must be one of " + std::string(nnc::learning_state_names()) +
             (text ? " (not \"" + *text + "\")" : " (a string)"));
  }
  return *state;
}

std::array<double, 3> offset_of(const std::filesystem::path& file, const std::string& key,
                                const toml::node_view<const toml::node>& node) {
  const toml::array* a = node.as_array();
  if (a == nullptr || a->size() != 3) fail(file, key, "must be [dx_mm, dy_mm, drz_deg]");
  std::array<double, 3> out{};
  for (std::size_t i = 0; i < 3; ++i) {
    const auto v = (*a)[i].value<double>();
    if (!v || !std::isfinite(*v))
      fail(file, key, "element " + std::to_string(i + 1) + " is not a number");
    out[i] = *v;
  }
  if (std::hypot(out[0], out[1]) > 20.0)
    fail(file, key, "offset beyond 20 mm is off the block's chamfer region");
  if (std::fabs(out[2]) > 45.0) fail(file, key, "dRz beyond 45 degrees");
  return out;
}

void read_insertions(const std::filesystem::path& file, const toml::table& root, CampaignPlan& plan,
                     const std::string& parts) {
  const toml::array* list = root["insertion"].as_array();
  if (list == nullptr) fail(file, "insertion", "must be an array of tables ([[insertion]])");
  for (std::size_t i = 0; i < list->size(); ++i) {
    const std::string key = "insertion[" + std::to_string(i + 1) + "].";
    const toml::table* t = (*list)[i].as_table();
    if (t == nullptr) fail(file, key, "must be a table");
    check_keys(file, key, *t, {"offset", "learning", "repeat", "parts"});
    TomlReader r(file, *t, key);
    InsertionPlan ins;
    ins.parts = parts;
    r.text("parts", ins.parts);
    ins.offset = offset_of(file, key + "offset", (*t)["offset"]);
    ins.learning = learning_of(file, key + "learning", (*t)["learning"]);
    std::int64_t repeat = 1;
    r.integer64("repeat", repeat, 1, 10000);
    for (std::int64_t r = 0; r < repeat; ++r) plan.insertions.push_back(ins);
  }
}

void read_random(const std::filesystem::path& file, const toml::table& random, CampaignPlan& plan,
                 const std::string& parts) {
  check_keys(file, "random.", random, {"count", "learning", "envelope"});
  TomlReader r(file, random, "random.");
  std::int64_t count = 200;
  r.integer64("count", count, 1, 100000);
  const nnc::LearningState learning = learning_of(file, "random.learning", random["learning"]);
  const toml::array* envs = random["envelope"].as_array();
  if (envs == nullptr || envs->empty())
    fail(file, "random.envelope", "needs at least one [[random.envelope]]");
  std::mt19937_64 rng(plan.seed);
  for (std::size_t e = 0; e < envs->size(); ++e) {
    const std::string key = "random.envelope[" + std::to_string(e + 1) + "].";
    const toml::table* t = (*envs)[e].as_table();
    if (t == nullptr) fail(file, key, "must be a table");
    check_keys(file, key, *t, {"name", "xy_mm", "rz_deg"});
    TomlReader er(file, *t, key);
    for (const char* required : {"name", "xy_mm", "rz_deg"}) {
      if (!er.has(required)) fail(file, key + required, "missing");
    }
    std::optional<std::string> name{std::string()};
    std::optional<double> xy{0.0};
    std::optional<double> rz{0.0};
    er.text("name", *name);
    er.number("xy_mm", *xy, 0, 20);
    er.number("rz_deg", *rz, 0, 45);
    if (name->empty()) fail(file, key + "name", "must not be empty");
    std::uniform_real_distribution<double> dxy(-*xy, *xy);
    std::uniform_real_distribution<double> drz(-*rz, *rz);
    for (std::int64_t i = 0; i < count; ++i) {
      InsertionPlan ins;
      ins.parts = parts;
      ins.offset = {dxy(rng), dxy(rng), drz(rng)};
      ins.learning = learning;
      ins.envelope = *name;
      plan.insertions.push_back(ins);
    }
  }
}

}  // namespace

namespace {
CampaignPlan read_campaign(const std::filesystem::path& file);
}  // namespace

CampaignPlan load_campaign(const std::filesystem::path& file) {
  try {
    return read_campaign(file);
  } catch (const ConfigError& e) {
    throw CampaignError(e.what());  // the strict reader's message: file, key, type, value
  }
}

namespace {
CampaignPlan read_campaign(const std::filesystem::path& file) {
  const toml::table root = parse_toml_file(file);
  check_keys(file, "", root, {"name", "parts", "kb", "profile", "seed", "insertion", "random"});
  TomlReader r(file, root);
  CampaignPlan plan;
  plan.name = file.stem().string();
  r.text("name", plan.name);
  if (!r.has("parts")) fail(file, "parts", "missing (e.g. parts = \"circular-chamfered\")");
  auto parts = std::optional<std::string>(std::string());
  r.text("parts", *parts);
  if (!r.has("kb")) fail(file, "kb", "missing (the knowledge base to start from)");
  r.text("kb", plan.kb);
  plan.profile = "original";
  r.text("profile", plan.profile);
  std::int64_t seed = 1;
  r.integer64("seed", seed, 0, std::numeric_limits<std::int64_t>::max());
  plan.seed = static_cast<std::uint64_t>(seed);
  const bool has_list = root.contains("insertion");
  const bool has_random = root.contains("random");
  if (has_list == has_random)
    fail(file, "insertion", "give either [[insertion]] tables or one [random] table");
  if (has_list) {
    read_insertions(file, root, plan, *parts);
  } else {
    const toml::table* random = root["random"].as_table();
    if (random == nullptr) fail(file, "random", "must be a table");
    read_random(file, *random, plan, *parts);
  }
  return plan;
}

}  // namespace

}  // namespace rac::cell
