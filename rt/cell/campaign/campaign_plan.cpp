#include "rt/cell/campaign/campaign_plan.hpp"

#include <cmath>
#include <random>
#include <set>
#include <toml++/toml.h>

namespace rac::cell {
namespace {

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& key,
                       const std::string& why) {
  throw CampaignError(file.string() + ": " + key + ": " + why);
}

void check_keys(const std::filesystem::path& file, const std::string& where,
                const toml::table& t, const std::set<std::string>& allowed) {
  for (const auto& [k, v] : t) {
    if (allowed.count(std::string(k.str())) == 0) {
      fail(file, where + std::string(k.str()), "unknown key");
    }
  }
}

std::string learning_of(const std::filesystem::path& file, const std::string& key,
                        const toml::node_view<const toml::node>& node, const std::string& dflt) {
  if (!node) return dflt;
  const auto v = node.value<std::string>();
  if (!v || (*v != "ON" && *v != "OFF" && *v != "START" && *v != "STOP")) {
    fail(file, key, "must be one of ON, OFF, START, STOP");
  }
  return *v;
}

std::array<double, 3> offset_of(const std::filesystem::path& file, const std::string& key,
                                const toml::node_view<const toml::node>& node) {
  const toml::array* a = node.as_array();
  if (a == nullptr || a->size() != 3) fail(file, key, "must be [dx_mm, dy_mm, drz_deg]");
  std::array<double, 3> out{};
  for (std::size_t i = 0; i < 3; ++i) {
    const auto v = (*a)[i].value<double>();
    if (!v || !std::isfinite(*v)) fail(file, key, "element " + std::to_string(i + 1) + " is not a number");
    out[i] = *v;
  }
  if (std::hypot(out[0], out[1]) > 20.0) fail(file, key, "offset beyond 20 mm is off the block's chamfer region");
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
    InsertionPlan ins;
    ins.parts = (*t)["parts"].value_or(parts);
    ins.offset = offset_of(file, key + "offset", (*t)["offset"]);
    ins.learning = learning_of(file, key + "learning", (*t)["learning"], "ON");
    const auto repeat = (*t)["repeat"].value_or<std::int64_t>(1);
    if (repeat < 1 || repeat > 10000) fail(file, key + "repeat", "must be 1..10000");
    for (std::int64_t r = 0; r < repeat; ++r) plan.insertions.push_back(ins);
  }
}

void read_random(const std::filesystem::path& file, const toml::table& random, CampaignPlan& plan,
                 const std::string& parts) {
  check_keys(file, "random.", random, {"count", "learning", "envelope"});
  const auto count = random["count"].value_or<std::int64_t>(200);
  if (count < 1 || count > 100000) fail(file, "random.count", "must be 1..100000");
  const std::string learning = learning_of(file, "random.learning", random["learning"], "ON");
  const toml::array* envs = random["envelope"].as_array();
  if (envs == nullptr || envs->empty()) fail(file, "random.envelope", "needs at least one [[random.envelope]]");
  std::mt19937_64 rng(plan.seed);
  for (std::size_t e = 0; e < envs->size(); ++e) {
    const std::string key = "random.envelope[" + std::to_string(e + 1) + "].";
    const toml::table* t = (*envs)[e].as_table();
    if (t == nullptr) fail(file, key, "must be a table");
    check_keys(file, key, *t, {"name", "xy_mm", "rz_deg"});
    const auto name = (*t)["name"].value<std::string>();
    const auto xy = (*t)["xy_mm"].value<double>();
    const auto rz = (*t)["rz_deg"].value<double>();
    if (!name || name->empty()) fail(file, key + "name", "missing");
    if (!xy || *xy < 0 || *xy > 20) fail(file, key + "xy_mm", "must be 0..20");
    if (!rz || *rz < 0 || *rz > 45) fail(file, key + "rz_deg", "must be 0..45");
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

CampaignPlan load_campaign(const std::filesystem::path& file) {
  toml::table root;
  try {
    root = toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    throw CampaignError(file.string() + ":" + std::to_string(e.source().begin.line) + ": " +
                        std::string(e.description()));
  }
  check_keys(file, "", root, {"name", "parts", "kb", "profile", "seed", "insertion", "random"});
  CampaignPlan plan;
  plan.name = root["name"].value_or(file.stem().string());
  const auto parts = root["parts"].value<std::string>();
  if (!parts) fail(file, "parts", "missing (e.g. parts = \"circular-chamfered\")");
  const auto kb = root["kb"].value<std::string>();
  if (!kb) fail(file, "kb", "missing (the knowledge base to start from)");
  plan.kb = *kb;
  plan.profile = root["profile"].value_or(std::string("original"));
  const auto seed = root["seed"].value_or<std::int64_t>(1);
  if (seed < 0) fail(file, "seed", "must be >= 0");
  plan.seed = static_cast<std::uint64_t>(seed);
  const bool has_list = root.contains("insertion");
  const bool has_random = root.contains("random");
  if (has_list == has_random) fail(file, "insertion", "give either [[insertion]] tables or one [random] table");
  if (has_list) {
    read_insertions(file, root, plan, *parts);
  } else {
    const toml::table* random = root["random"].as_table();
    if (random == nullptr) fail(file, "random", "must be a table");
    read_random(file, *random, plan, *parts);
  }
  return plan;
}

}  // namespace rac::cell
