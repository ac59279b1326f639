// Reading a report back (rac compare, rac plot): strict about what it reads, naming the file
// and the key in every error.
#include <cerrno>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "rt/cell/campaign/campaign_report.hpp"

namespace rac::cell {
namespace {

// Reads one report's JSON, naming the file and the key in every error.
class ReportReader {
 public:
  explicit ReportReader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& why) const {
    throw ReportError(source_ + ": " + key + ": " + why);
  }

  const nlohmann::json& field(const nlohmann::json& obj, const std::string& where,
                              const char* key) const {
    const auto it = obj.find(key);
    if (it == obj.end()) fail(where + key, "missing");
    return *it;
  }

  std::string text(const nlohmann::json& obj, const std::string& where, const char* key) const {
    const auto& v = field(obj, where, key);
    if (!v.is_string()) fail(where + key, "must be a string");
    return v.get<std::string>();
  }

  // Counts must be integers (the report's promise); an absent optional count is 0.
  int count(const nlohmann::json& obj, const std::string& where, const char* key,
            bool required) const {
    if (!required && !obj.contains(key)) return 0;
    const auto& v = field(obj, where, key);
    if (!v.is_number_integer()) fail(where + key, "must be an integer");
    return v.get<int>();
  }

  double number(const nlohmann::json& obj, const std::string& where, const char* key) const {
    if (!obj.contains(key)) return 0;
    const auto& v = obj[key];
    if (!v.is_number()) fail(where + key, "must be a number");
    return v.get<double>();
  }

  std::array<double, 3> offset(const nlohmann::json& obj, const std::string& where) const {
    const auto& v = field(obj, where, "offset");
    if (!v.is_array() || v.size() != 3) fail(where + "offset", "must be [dx, dy, drz]");
    std::array<double, 3> out{};
    for (std::size_t k = 0; k < 3; ++k) {
      if (!v[k].is_number())
        fail(where + "offset", "element " + std::to_string(k + 1) + " is not a number");
      out[k] = v[k].get<double>();
    }
    return out;
  }

  InsertionReport insertion(const nlohmann::json& j, std::size_t k) const {
    const std::string where = "insertions[" + std::to_string(k + 1) + "].";
    if (!j.is_object()) fail(where.substr(0, where.size() - 1), "must be an object");
    InsertionReport r;
    r.index = count(j, where, "index", true);
    r.parts = j.contains("parts") ? text(j, where, "parts") : std::string();
    r.offset = offset(j, where);
    r.learning = text(j, where, "learning");
    r.envelope = j.contains("envelope") ? text(j, where, "envelope") : std::string();
    r.result = text(j, where, "result");
    r.new_patterns = count(j, where, "new_patterns", false);
    r.alignment_motions = count(j, where, "alignment_motions", true);
    r.exploration_motions = count(j, where, "exploration_motions", false);
    r.total_motions = count(j, where, "total_motions", true);
    r.kb_size = count(j, where, "kb_size", false);
    r.max_force_lb = number(j, where, "max_force_lb");
    r.mean_force_lb = number(j, where, "mean_force_lb");
    r.depth_mm = number(j, where, "depth_mm");
    r.processing_time_s = number(j, where, "processing_time_s");
    r.insertion_time_s = number(j, where, "insertion_time_s");
    return r;
  }

  CampaignReport report(const nlohmann::json& j) const {
    if (!j.is_object()) fail("(top level)", "must be an object (a campaign report)");
    CampaignReport r;
    r.campaign = text(j, "", "campaign");
    r.profile = text(j, "", "profile");
    r.clock = j.contains("clock") ? text(j, "", "clock") : std::string();
    const auto& list = field(j, "", "insertions");
    if (!list.is_array()) fail("insertions", "must be an array");
    if (list.empty()) fail("insertions", "is empty: nothing to compare");
    for (std::size_t k = 0; k < list.size(); ++k) r.insertions.push_back(insertion(list[k], k));
    if (j.contains("config") && j["config"].is_object())
      r.identity.config_json = j["config"].dump();
    return r;
  }

 private:
  std::string source_;
};

}  // namespace

CampaignReport parse_report(const std::string& json_text, const std::string& source) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(json_text);
  } catch (const nlohmann::json::parse_error& e) {
    throw ReportError(source + ": not JSON (" + std::string(e.what()) + ")");
  }
  return ReportReader(source).report(j);
}

CampaignReport load_report(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw ReportError(file.string() + ": cannot open (" + std::strerror(errno) + ")");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_report(text.str(), file.string());
}

}  // namespace rac::cell
