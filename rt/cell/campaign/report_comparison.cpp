// Two reports of one campaign side by side: paired by position, summarised per group, printed
// with the B/A ratios (rac compare).
#include <algorithm>
#include <cstdio>

#include "rt/cell/campaign/campaign_report.hpp"

namespace rac::cell {
namespace {

// The first difference in the conditions of two paired insertions, or "".
std::string condition_difference(const InsertionReport& a, const InsertionReport& b) {
  if (a.offset != b.offset)
    return "offset " + offset_text(a.offset) + " vs " + offset_text(b.offset);
  if (a.learning != b.learning) return "learning " + a.learning + " vs " + b.learning;
  if (a.parts != b.parts) return "parts " + a.parts + " vs " + b.parts;
  if (a.envelope != b.envelope) return "envelope '" + a.envelope + "' vs '" + b.envelope + "'";
  return "";
}

std::string ratio_text(std::optional<double> r) {
  if (!r) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", *r);
  return buf;
}

std::string result_cell(const InsertionReport& i, DisplayUnits u) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%-12s %5d %4d %5d %6.2f", i.result.c_str(), i.alignment_motions,
                i.exploration_motions, i.total_motions, force_in(u, i.max_force_lb));
  return buf;
}

std::string group_cell(const GroupSummary& g, DisplayUnits u) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%3d/%-3d %6.1f %5.1f %6.1f %6.2f %6.2f", g.successes,
                g.insertions, g.mean_alignment_motions, g.mean_exploration_motions,
                g.mean_total_motions, force_in(u, g.mean_force_lb), force_in(u, g.max_force_lb));
  return buf;
}

std::string ratios_cell(const GroupComparison& c) {
  char buf[128];
  std::snprintf(
      buf, sizeof buf, "%5s %5s %5s %5s %5s",
      ratio_text(ratio(c.b.mean_alignment_motions, c.a.mean_alignment_motions)).c_str(),
      ratio_text(ratio(c.b.mean_exploration_motions, c.a.mean_exploration_motions)).c_str(),
      ratio_text(ratio(c.b.mean_total_motions, c.a.mean_total_motions)).c_str(),
      ratio_text(ratio(c.b.mean_force_lb, c.a.mean_force_lb)).c_str(),
      ratio_text(ratio(c.b.max_force_lb, c.a.max_force_lb)).c_str());
  return buf;
}

void print_insertion_rows(std::ostream& out, const CampaignReport& a, const CampaignReport& b,
                          std::size_t n, DisplayUnits u) {
  char line[512];
  std::snprintf(line, sizeof line,
                "%3s  %-22s %-8s | %-12s %5s %4s %5s %6s | %-12s %5s %4s %5s %6s\n", "#", "offset",
                "learning", "A result", "align", "expl", "total", "Fmax", "B result", "align",
                "expl", "total", "Fmax");
  out << line;
  for (std::size_t k = 0; k < n; ++k) {
    const auto& ia = a.insertions[k];
    std::snprintf(line, sizeof line, "%3d  %-22s %-8s | %s | %s\n", ia.index,
                  offset_text(ia.offset).c_str(), ia.learning.c_str(), result_cell(ia, u).c_str(),
                  result_cell(b.insertions[k], u).c_str());
    out << line;
  }
}

void print_group_rows(std::ostream& out, const ReportComparison& c, DisplayUnits u) {
  char line[512];
  std::snprintf(
      line, sizeof line,
      "%-34s | %-7s %6s %5s %6s %6s %6s | %-7s %6s %5s %6s %6s %6s | B/A: %5s %5s %5s %5s %5s\n",
      "group", "A ok", "align", "expl", "total", "Fmean", "Fmax", "B ok", "align", "expl", "total",
      "Fmean", "Fmax", "align", "expl", "total", "Fmean", "Fmax");
  out << line;
  auto row = [&](const GroupComparison& g) {
    std::snprintf(line, sizeof line, "%-34s | %s | %s |      %s\n", g.a.name.c_str(),
                  group_cell(g.a, u).c_str(), group_cell(g.b, u).c_str(), ratios_cell(g).c_str());
    out << line;
  };
  for (const auto& g : c.groups) row(g);
  if (c.groups.size() > 1) row(c.overall);
}

}  // namespace

std::optional<double> ratio(double b, double a) {
  if (a == 0) return std::nullopt;
  return b / a;
}

ReportComparison compare_reports(const CampaignReport& a, const std::string& a_label,
                                 const CampaignReport& b, const std::string& b_label) {
  if (a.campaign != b.campaign) {
    throw ReportError(b_label + ": campaign '" + b.campaign + "' is not " + a_label +
                      "'s campaign '" + a.campaign +
                      "': reports of different campaigns cannot be compared");
  }
  ReportComparison c;
  c.campaign = a.campaign;
  c.insertions = std::min(a.insertions.size(), b.insertions.size());
  for (std::size_t k = 0; k < c.insertions; ++k) {
    const auto diff = condition_difference(a.insertions[k], b.insertions[k]);
    if (!diff.empty()) {
      throw ReportError(b_label + ": insertion " + std::to_string(k + 1) +
                        " was run under other conditions than in " + a_label + " (" + diff +
                        "): not the same campaign");
    }
  }
  if (a.insertions.size() != b.insertions.size()) {
    c.notes.push_back(a_label + " has " + std::to_string(a.insertions.size()) + " insertions, " +
                      b_label + " has " + std::to_string(b.insertions.size()) + ": the first " +
                      std::to_string(c.insertions) + " are compared");
  }
  CampaignReport ta = a, tb = b;  // the common insertions only
  ta.insertions.resize(c.insertions);
  tb.insertions.resize(c.insertions);
  const CampaignSummary sa = summarise(ta), sb = summarise(tb);
  for (std::size_t k = 0; k < sa.groups.size(); ++k)
    c.groups.push_back({sa.groups[k], sb.groups[k]});
  c.overall = {sa.overall, sb.overall};
  return c;
}

void print_comparison(std::ostream& out, const CampaignReport& a, const std::string& a_label,
                      const CampaignReport& b, const std::string& b_label,
                      const ReportComparison& c, DisplayUnits units) {
  out << "compare campaign " << c.campaign << ", " << c.insertions << " insertions, forces in "
      << force_unit(units) << "\n"
      << "  A: profile " << a.profile << " (" << a_label << ", clock " << a.clock << ")\n"
      << "  B: profile " << b.profile << " (" << b_label << ", clock " << b.clock << ")\n";
  for (const auto& note : c.notes) out << "  note: " << note << "\n";
  out << "\n";
  print_insertion_rows(out, a, b, c.insertions, units);
  out << "\n";
  print_group_rows(out, c, units);
  out << "B/A: B's mean (or max) divided by A's; below 1 means B needed fewer motions or less force"
         " ('-': A's figure is 0). Failures count in the means with the motions they made.\n";
}

}  // namespace rac::cell
