// The summary of a campaign: its insertions grouped per envelope (random campaigns) or per run
// of consecutive insertions under the same conditions, and the summary table.
#include <algorithm>
#include <cstdio>

#include "rt/cell/campaign/campaign_report.hpp"

namespace rac::cell {

std::string offset_text(const std::array<double, 3>& o) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%.2f, %.2f, %.2f)", o[0], o[1], o[2]);
  return buf;
}

namespace {

// Consecutive insertions belong to one group while their conditions stay the same.
bool same_conditions(const InsertionReport& a, const InsertionReport& b) {
  return a.offset == b.offset && a.learning == b.learning && a.parts == b.parts;
}

bool several_parts(const CampaignReport& r) {
  for (const auto& i : r.insertions) {
    if (i.parts != r.insertions.front().parts) return true;
  }
  return false;
}

std::string group_name(const InsertionReport& i, bool with_parts) {
  return offset_text(i.offset) + " " + i.learning + (with_parts ? " " + i.parts : "");
}

std::vector<GroupSummary> by_envelope(const CampaignReport& r) {
  std::vector<std::string> order;  // envelopes in the order they first appear
  std::map<std::string, std::vector<const InsertionReport*>> members;
  for (const auto& i : r.insertions) {
    if (members.find(i.envelope) == members.end()) order.push_back(i.envelope);
    members[i.envelope].push_back(&i);
  }
  std::vector<GroupSummary> out;
  for (const auto& name : order) out.push_back(summarise_group(name, members[name]));
  return out;
}

std::vector<GroupSummary> by_conditions(const CampaignReport& r) {
  const bool with_parts = several_parts(r);
  std::vector<GroupSummary> out;
  std::vector<const InsertionReport*> run;
  for (std::size_t k = 0; k < r.insertions.size(); ++k) {
    run.push_back(&r.insertions[k]);
    const bool last = k + 1 == r.insertions.size();
    if (last || !same_conditions(r.insertions[k], r.insertions[k + 1])) {
      out.push_back(summarise_group(group_name(r.insertions[k], with_parts), run));
      run.clear();
    }
  }
  return out;
}

bool is_random(const CampaignReport& r) {
  for (const auto& i : r.insertions) {
    if (!i.envelope.empty()) return true;
  }
  return false;
}

std::string failures_text(const std::map<std::string, int>& failures) {
  std::string out;
  for (const auto& [cause, count] : failures) {
    out += (out.empty() ? "" : ", ") + cause + " " + std::to_string(count);
  }
  return out.empty() ? "-" : out;
}

void print_group_row(std::ostream& out, const GroupSummary& g, DisplayUnits units) {
  char line[512];
  std::snprintf(line, sizeof line,
                "%-34s %3d-%-3d %4d %4d %5.1f%% %6.1f %6.1f %6.1f %6.2f %6.2f  %s\n",
                g.name.c_str(), g.first_index, g.last_index, g.insertions, g.successes,
                100.0 * g.success_rate, g.mean_alignment_motions, g.mean_exploration_motions,
                g.mean_total_motions, force_in(units, g.mean_force_lb),
                force_in(units, g.max_force_lb), failures_text(g.failures).c_str());
  out << line;
}

}  // namespace

GroupSummary summarise_group(const std::string& name,
                             const std::vector<const InsertionReport*>& insertions) {
  GroupSummary g;
  g.name = name;
  if (insertions.empty()) return g;
  g.first_index = insertions.front()->index;
  g.last_index = insertions.back()->index;
  g.insertions = static_cast<int>(insertions.size());
  double alignment = 0, exploration = 0, total = 0, mean_force = 0, max_force = 0;
  for (const auto* i : insertions) {
    if (i->result == "ok") {
      ++g.successes;
    } else {
      ++g.failures[i->result];
    }
    alignment += i->alignment_motions;
    exploration += i->exploration_motions;
    total += i->total_motions;
    mean_force += i->mean_force_lb;
    max_force += i->max_force_lb;
    g.max_force_lb = std::max(g.max_force_lb, i->max_force_lb);
  }
  const double n = g.insertions;
  g.success_rate = g.successes / n;
  g.mean_alignment_motions = alignment / n;
  g.mean_exploration_motions = exploration / n;
  g.mean_total_motions = total / n;
  g.mean_force_lb = mean_force / n;
  g.mean_max_force_lb = max_force / n;
  return g;
}

CampaignSummary summarise(const CampaignReport& r) {
  CampaignSummary s;
  const bool random = is_random(r);
  s.grouped_by = random ? "envelope" : "group";
  s.groups = random ? by_envelope(r) : by_conditions(r);
  std::vector<const InsertionReport*> all;
  for (const auto& i : r.insertions) all.push_back(&i);
  s.overall = summarise_group("all", all);
  return s;
}

void print_summary(std::ostream& out, const CampaignSummary& s, DisplayUnits units) {
  char line[512];
  std::snprintf(line, sizeof line, "%-34s %7s %4s %4s %6s %6s %6s %6s %6s %6s  %s\n",
                s.grouped_by == "envelope" ? "envelope" : "group (offset, learning)", "#", "n",
                "ok", "rate", "align", "expl", "total", "Fmean", "Fmax", "failures");
  out << line;
  for (const auto& g : s.groups) print_group_row(out, g, units);
  if (s.groups.size() > 1) print_group_row(out, s.overall, units);
}

}  // namespace rac::cell
