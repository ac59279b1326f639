#pragma once
// What a campaign reports: the per-insertion table the original cell printed (its rows, the
// insertion's own InsertionReport, in rt/cell/insertion/insertion_report.hpp), and a JSON
// document (its JSON Schema: docs/report.schema.json, version kReportSchemaVersion; every
// count present as an integer even when 0; null for a figure the clock cannot give).
#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "rt/cell/campaign/display_units.hpp"
#include "rt/cell/campaign/run_identity.hpp"
#include "rt/cell/insertion/insertion_report.hpp"
#include "rt/cell/report/fault_record.hpp"
#include "rt/cell/report/loop_figures.hpp"
#include "rt/core/latency_histogram.hpp"

namespace rac::cell {

/// report.json's "schema_version" (docs/report.schema.json); raised on an incompatible change.
/// 2: "faults" became structured records (FaultRecord) instead of the event log's lines.
inline constexpr int kReportSchemaVersion = 2;

struct CampaignReport {
  std::string campaign;
  std::string clock;  // real | sim
  std::string profile;
  std::vector<InsertionReport> insertions;
  AlterFigures alter;
  SamplerFigures sampler;
  rt::LatencySummary predict, retrain;
  RtFigures rt;
  std::vector<FaultRecord> faults;  // safety trips, link faults, injections, in order
  RunIdentity identity;             // seed, start, configuration, profile (when known)
};

/// What a set of insertions achieved: a random campaign's envelope, or a group of consecutive
/// insertions run under the same conditions (offset, learning state, parts).
struct GroupSummary {
  std::string name;  // "original", or "(-2.50, -2.50, 0.00) ON"
  int first_index = 0, last_index = 0;
  int insertions = 0, successes = 0;
  double success_rate = 0;              // successes / insertions
  std::map<std::string, int> failures;  // result (force_limit, timeout, ...) -> count
  double mean_alignment_motions = 0, mean_exploration_motions = 0, mean_total_motions = 0;
  double mean_force_lb = 0;      // mean over the insertions of their mean contact force
  double mean_max_force_lb = 0;  // mean over the insertions of their maximum force
  double max_force_lb = 0;       // the largest force of any insertion
};

/// A campaign's summary: per envelope when the insertions name one (random campaigns), else
/// per group of consecutive insertions with the same offset, learning state and parts.
struct CampaignSummary {
  std::string grouped_by;  // "envelope" | "group"
  std::vector<GroupSummary> groups;
  GroupSummary overall;  // every insertion
};

// The summary (campaign_summary.cpp).
[[nodiscard]] CampaignSummary summarise(const CampaignReport& report);
/// Summarises any set of insertions as one group called `name`.
[[nodiscard]] GroupSummary summarise_group(const std::string& name,
                                           const std::vector<const InsertionReport*>& insertions);

// The report's JSON and table (campaign_report.cpp).
/// The report as JSON text (pretty-printed), with its "summary" object.
std::string to_json(const CampaignReport& report);
/// The original's table: insertion, offset, learning, new patterns, alignment motions, total
/// motions, NNC processing time, result, comment; then the summary per envelope or group.
/// Forces in lb, or N with DisplayUnits::kSi (the first line then says so).
void print_table(std::ostream& out, const CampaignReport& report,
                 DisplayUnits units = DisplayUnits::kImperial);
/// The summary table alone (success rate, failure causes, mean motions, forces).
void print_summary(std::ostream& out, const CampaignSummary& summary,
                   DisplayUnits units = DisplayUnits::kImperial);
/// "(dx, dy, drz)", two decimals: an offset as group names and the comparison show it.
[[nodiscard]] std::string offset_text(const std::array<double, 3>& offset);

// Reading a report back (report_reader.cpp).

/// A report file that cannot be read back: the message names the file, the key and the
/// problem ("a.json: insertions[3].result: missing").
class ReportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads back what to_json() wrote: the campaign, clock, profile and the insertions (the loop
/// figures are not read). `source` names the text in errors. @throw ReportError
[[nodiscard]] CampaignReport parse_report(const std::string& json_text, const std::string& source);
/// parse_report() on a file's contents. @throw ReportError (also for a missing file)
[[nodiscard]] CampaignReport load_report(const std::filesystem::path& file);

// Two reports side by side (report_comparison.cpp).
/// B's figure relative to A's (B / A); empty when A's is 0 (no meaningful ratio).
[[nodiscard]] std::optional<double> ratio(double b, double a);

/// Two reports of one campaign side by side (typically profile original vs rac).
struct GroupComparison {
  GroupSummary a, b;
};
struct ReportComparison {
  std::string campaign;
  std::size_t insertions = 0;  // compared (the common first ones)
  std::vector<GroupComparison> groups;
  GroupComparison overall;
  std::vector<std::string> notes;  // e.g. "B has 2 more insertions; only the first 16 compared"
};
/// Pairs the reports' insertions by position and summarises both per group.
/// @throw ReportError when they are not of the same campaign (name, or the conditions of a
///        paired insertion: offset, learning state, parts, envelope), naming both labels.
[[nodiscard]] ReportComparison compare_reports(const CampaignReport& a, const std::string& a_label,
                                               const CampaignReport& b, const std::string& b_label);
/// The per-insertion table, the per-group table and the B/A ratios.
void print_comparison(std::ostream& out, const CampaignReport& a, const std::string& a_label,
                      const CampaignReport& b, const std::string& b_label,
                      const ReportComparison& comparison,
                      DisplayUnits units = DisplayUnits::kImperial);
// Writing a campaign's files (campaign_report.cpp, with to_json and print_table).
/// Writes `text` to `file` atomically (temp file, fsync, rename). @throw std::runtime_error
void write_file_atomically(const std::filesystem::path& file, const std::string& text);
/// One CSV per insertion with every step (time, motion, wrench before/after, F, decision,
/// reason, pose, contact state).
void write_traces(const std::filesystem::path& dir, const CampaignReport& report);

}  // namespace rac::cell
