#include "rt/cell/campaign/campaign_plots.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "rt/core/process/child_process.hpp"

namespace rac::cell {
namespace {

struct PlotOptions {
  DisplayUnits units = DisplayUnits::kImperial;
  double force_limit_lb = 0;  // 0: unknown (a report without its configuration)
};

const char* const kMotions[] = {"X+",  "X-",  "Y+",  "Y-",  "Z+",  "Z-",
                                "Rx+", "Rx-", "Ry+", "Ry-", "Rz+", "Rz-"};

void set_insertion_axis(std::ostream& g, const CampaignReport& r);

int motion_row(const std::string& m) {
  for (int i = 0; i < 12; ++i) {
    if (m == kMotions[i]) return i + 1;
  }
  return 0;  // none
}

// Runs gnuplot on `script` inside `dir`: the scripts name their data and PNG files relative
// to it, so a plot folder can be moved, archived or re-plotted anywhere.
void run_gnuplot(const std::filesystem::path& dir, const std::string& script) {
  rt::SpawnOptions o{.argv = {"gnuplot", script}, .search_path = true, .working_dir = dir};
  rt::ExitStatus status;
  try {
    status = rt::ChildProcess(o).wait();
  } catch (const rt::ProcessError& e) {
    throw std::runtime_error("gnuplot failed on " + (dir / script).string() + ": " + e.what() +
                             (e.error_number() == ENOENT ? " (gnuplot not installed)" : ""));
  }
  if (!status.success()) {
    throw std::runtime_error("gnuplot failed on " + (dir / script).string() + " (" +
                             status.describe() + ")");
  }
}

// Decision codes for the motion panel's markers.
int decision_code(const std::string& d) {
  if (d == "learn") return 1;
  if (d == "recall") return 2;
  if (d == "explore") return 3;
  if (d == "error") return 4;
  return 0;
}

// A y range that holds the data and at least [-floor, floor]: sensor noise (±0.01 lb) must
// not fill the panel and look like contact.
std::string honest_range(double lo, double hi, double floor) {
  lo = std::min(lo, -floor);
  hi = std::max(hi, floor);
  const double pad = 0.08 * (hi - lo);
  char buf[96];
  std::snprintf(buf, sizeof buf, "[%.6g:%.6g]", lo - pad, hi + pad);
  return buf;
}

struct Extent {
  double lo = 0, hi = 0;
  void add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
};

std::string insertion_title(const InsertionReport& ins) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "insertion %d (%s, offset %.2f, %.2f, %.2f; learning %s)",
                ins.index, ins.parts.c_str(), ins.offset[0], ins.offset[1], ins.offset[2],
                ins.learning.c_str());
  return buf;
}

// gnuplot double-quoted text (a line break becomes \n; quotes and backslashes escaped).
std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '\n') {
      out += "\\n";
    } else {
      if (c == '"' || c == '\\') out += '\\';
      out += c;
    }
  }
  return out + "\"";
}

// The ranges of one insertion's steps as plotted (after the unit conversion).
struct StepExtents {
  Extent force, moment, magnitude;
};

// One row per step: step, fx..mz, |F|, tip z, motion row, decision code.
StepExtents write_insertion_data(const std::filesystem::path& file, const InsertionReport& ins,
                                 DisplayUnits units) {
  StepExtents e;
  std::ofstream d(file);
  d << "# step fx fy fz mx my mz |F| z_mm motion_row decision(1 learn 2 recall 3 explore 4 "
       "error) ["
    << force_unit(units) << ", " << moment_unit(units) << "]\n";
  for (const auto& s : ins.steps) {
    d << s.step;
    for (int k = 0; k < 3; ++k) {
      d << ' ' << force_in(units, s.after[k]);
      e.force.add(force_in(units, s.after[k]));
    }
    for (int k = 3; k < 6; ++k) {
      d << ' ' << moment_in(units, s.after[k]);
      e.moment.add(moment_in(units, s.after[k]));
    }
    const double f = force_in(units, std::hypot(s.after[0], s.after[1], s.after[2]));
    e.magnitude.add(f);
    d << ' ' << f << ' ' << s.pose[2] << ' ' << motion_row(s.motion) << ' '
      << decision_code(s.decision) << '\n';
  }
  return e;
}

// The page's terminal, its title (red, with the cause, for a failed insertion), the grid, and
// the failure's step marked in every panel.
void write_insertion_page(std::ostream& g, const InsertionReport& ins, const std::string& png) {
  const bool failed = ins.result != "ok";
  g << "set terminal pngcairo size 1000,1400 noenhanced\nset output '" << png << "'\n"
    << "set multiplot layout 5,1 title "
    << quoted(insertion_title(ins) +
              (failed ? "\nFAILED: " + ins.result + " - " + ins.comment : "\nok: " + ins.comment))
    << (failed ? " textcolor rgb 'red'" : "") << "\n"
    << "set grid\nset xlabel 'step'\nset key outside right\nset lmargin 12\nset rmargin 22\n";
  if (!ins.steps.empty()) {
    // A step of room on the right, so the last step (and a failure's mark) stays visible.
    g << "set xrange [0:" << ins.steps.back().step + 1 << "]\n";
  }
  if (failed && !ins.steps.empty()) {
    // The step the insertion ended on, in every panel.
    g << "set arrow 1 from " << ins.steps.back().step << ", graph 0 to " << ins.steps.back().step
      << ", graph 1 nohead lc rgb 'red' lw 2 dt 2\n";
  }
}

std::filesystem::path plot_insertion(const std::filesystem::path& dir, const InsertionReport& ins,
                                     const PlotOptions& o) {
  char stem[64];
  std::snprintf(stem, sizeof stem, "insertion-%03d", ins.index);
  const std::string dat = std::string(stem) + ".dat", png = std::string(stem) + ".png",
                    gp = std::string(stem) + ".gp";
  const StepExtents extents = write_insertion_data(dir / dat, ins, o.units);
  const Extent &force = extents.force, &moment = extents.moment, &magnitude = extents.magnitude;
  const double limit = force_in(o.units, o.force_limit_lb);
  const char* fu = force_unit(o.units);
  std::ofstream g(dir / gp);
  write_insertion_page(g, ins, png);
  const double force_floor = force_in(o.units, 1.0), moment_floor = moment_in(o.units, 1.0);
  Extent mag = magnitude;
  if (limit > 0) mag.add(limit);
  char magnitude_range[64];
  std::snprintf(magnitude_range, sizeof magnitude_range, "[0:%.6g]",
                1.08 * std::max(mag.hi, force_floor));
  g << "set ylabel '|F| [" << fu << "]'\nset yrange " << magnitude_range << "\nplot '" << dat
    << "' u 1:8 w lp lc rgb 'black' t '|F|'";
  if (limit > 0) {
    g << ", " << limit << " w l lc rgb 'red' lw 2 t 'force limit " << limit << " " << fu
      << " (any component)'";
  }
  g << "\nset ylabel 'force [" << fu << "]'\nset yrange "
    << honest_range(force.lo, force.hi, force_floor) << "\nplot '" << dat
    << "' u 1:2 w lp t 'fx', '' u 1:3 w lp t 'fy', '' u 1:4 w lp t 'fz'\n"
    << "set ylabel 'moment [" << moment_unit(o.units) << "]'\nset yrange "
    << honest_range(moment.lo, moment.hi, moment_floor) << "\nplot '" << dat
    << "' u 1:5 w lp t 'mx', '' u 1:6 w lp t 'my', '' u 1:7 w lp t 'mz'\n"
    << "set ylabel 'tip z [mm]'\nset autoscale y\nplot '" << dat
    << "' u 1:9 w lp lc rgb 'dark-green' t 'depth (tip z)'\n"
    << "set ylabel 'motion'\nset ytics (";
  for (int i = 0; i < 12; ++i) g << (i ? ", " : "") << "'" << kMotions[i] << "' " << i + 1;
  g << ")\nset yrange [0.5:12.5]\nplot '" << dat
    << "' u 1:($11==1?$10:1/0) w p pt 7 ps 1.5 lc rgb 'forest-green' t 'learn', "
    << "'' u 1:($11==2?$10:1/0) w p pt 6 ps 1.5 lc rgb 'blue' t 'recall', "
    << "'' u 1:($11==3?$10:1/0) w p pt 4 lc rgb 'gray40' t 'explore', "
    << "'' u 1:($11==4?$10:1/0) w p pt 2 ps 2 lc rgb 'red' t 'error recovery', "
    << "'' u 1:($11==0?$10:1/0) w p pt 1 lc rgb 'black' t 'other'\n"
    << "unset multiplot\n";
  g.close();
  run_gnuplot(dir, gp);
  return dir / png;
}

std::filesystem::path plot_campaign(const std::filesystem::path& dir, const CampaignReport& r) {
  const std::string dat = "campaign.dat", png = "campaign.png", gp = "campaign.gp";
  int ok = 0;
  {
    std::ofstream d(dir / dat);
    d << "# index alignment exploration total learning_on kb_size new_patterns ok\n";
    for (const auto& i : r.insertions) {
      ok += i.result == "ok" ? 1 : 0;
      d << i.index << ' ' << i.alignment_motions << ' ' << i.exploration_motions << ' '
        << i.total_motions << ' ' << (i.learning == "OFF" || i.learning == "STOP" ? 0 : 1) << ' '
        << i.kb_size << ' ' << i.new_patterns << ' ' << (i.result == "ok" ? 1 : 0) << '\n';
    }
  }
  const bool failures = ok < static_cast<int>(r.insertions.size());
  std::ofstream g(dir / gp);
  g << "set terminal pngcairo size 1000,800 noenhanced\nset output '" << png << "'\n"
    << "set multiplot layout 2,1 title "
    << quoted("campaign " + r.campaign + " (profile " + r.profile + "): " + std::to_string(ok) +
              " of " + std::to_string(r.insertions.size()) + " ok")
    << (failures ? " textcolor rgb 'red'" : "") << "\n"
    << "set grid\nset xlabel 'insertion'\nset ylabel 'motions'\nset style fill solid 0.3\n"
    << "set key outside right\nset rmargin 30\nset yrange [0:*]\n";
  set_insertion_axis(g, r);
  // Each failure is labelled with its cause above its bar.
  int label = 1;
  for (const auto& i : r.insertions) {
    if (i.result == "ok") continue;
    g << "set label " << label++ << " " << quoted(i.result) << " at " << i.index << ", "
      << i.alignment_motions << " rotate by 90 offset 0,1 tc rgb 'red' font ',8'\n";
  }
  g << "plot '" << dat << "' u 1:($5==1?$2:1/0) w boxes t 'alignment (learning on)', "
    << "'' u 1:($5==0?$2:1/0) w boxes t 'alignment (learning off)', '' u 1:3 w lp t 'exploration', "
    << "'' u 1:($8==0?$2:1/0) w p pt 2 ps 2 lw 2 lc rgb 'red' t 'failed (cause above)'\n"
    << "unset label\nset ylabel 'patterns'\nplot '" << dat
    << "' u 1:6 w lp t 'knowledge base size', "
    << "'' u 1:7 w impulses lw 3 t 'new patterns'\nunset multiplot\n";
  g.close();
  run_gnuplot(dir, gp);
  return dir / png;
}

// A name per report for the key: its profile, and its position when two share a profile.
std::vector<std::string> comparison_labels(const std::vector<CampaignReport>& reports) {
  std::vector<std::string> labels;
  for (std::size_t k = 0; k < reports.size(); ++k) {
    bool shared = false;
    for (std::size_t m = 0; m < reports.size(); ++m)
      shared = shared || (m != k && reports[m].profile == reports[k].profile);
    labels.push_back(reports[k].profile +
                     (shared ? " (" + std::string(1, static_cast<char>('A' + k)) + ")" : ""));
  }
  return labels;
}

void write_comparison_data(const std::filesystem::path& file, const CampaignReport& r) {
  std::ofstream d(file);
  d << "# index alignment ok kb_size\n";
  for (const auto& i : r.insertions) {
    d << i.index << ' ' << i.alignment_motions << ' ' << (i.result == "ok" ? 1 : 0) << ' '
      << i.kb_size << '\n';
  }
}

// The same x range in both panels (one slot per insertion), whole-insertion ticks when few.
void set_insertion_axis(std::ostream& g, const CampaignReport& r) {
  if (r.insertions.empty()) return;
  g << "set xrange [" << r.insertions.front().index - 0.5 << ":" << r.insertions.back().index + 0.5
    << "]\n";
  if (r.insertions.size() <= 40) g << "set xtics 1\n";
}

// Shades the insertions that did not learn (OFF, STOP) and those that restarted from the PKB
// (START), one rectangle per run of equal states, behind both panels' curves.
void mark_learning_states(std::ostream& g, const CampaignReport& r) {
  int object = 1;
  for (std::size_t k = 0; k < r.insertions.size();) {
    const std::string state = r.insertions[k].learning;
    std::size_t end = k;
    while (end + 1 < r.insertions.size() && r.insertions[end + 1].learning == state) ++end;
    const char* colour = state == "OFF" || state == "STOP" ? "#dddddd"
                         : state == "START"                ? "#cce0ff"
                                                           : nullptr;
    if (colour != nullptr) {
      g << "set object " << object++ << " rect from " << r.insertions[k].index - 0.5
        << ", graph 0 to " << r.insertions[end].index + 0.5 << ", graph 1 fc rgb '" << colour
        << "' fs solid 0.6 noborder behind\n";
    }
    k = end + 1;
  }
}

}  // namespace

namespace {

// The force limit the campaign ran with (its embedded configuration), 0 when unknown.
double force_limit_of(const CampaignReport& report) {
  if (report.identity.config_json.empty()) return 0;
  const auto config = nlohmann::json::parse(report.identity.config_json, nullptr, false);
  const auto* limit = config.is_object() && config.contains("sensor")
                          ? &config["sensor"]["force_limit_lb"]
                          : nullptr;
  return limit != nullptr && limit->is_number() ? limit->get<double>() : 0;
}

}  // namespace

std::vector<std::filesystem::path> write_plots(const std::filesystem::path& dir,
                                               const CampaignReport& report, DisplayUnits units) {
  std::filesystem::create_directories(dir);
  const PlotOptions options{units, force_limit_of(report)};
  std::vector<std::filesystem::path> out;
  out.push_back(plot_campaign(dir, report));
  for (const auto& ins : report.insertions) {
    if (!ins.steps.empty()) out.push_back(plot_insertion(dir, ins, options));
  }
  return out;
}

std::filesystem::path write_comparison_plot(const std::filesystem::path& dir,
                                            const std::vector<CampaignReport>& reports) {
  if (reports.empty()) throw std::invalid_argument("write_comparison_plot: no reports");
  std::filesystem::create_directories(dir);
  const auto labels = comparison_labels(reports);
  std::vector<std::filesystem::path> data;
  for (std::size_t k = 0; k < reports.size(); ++k) {
    data.push_back("comparison-" + std::to_string(k + 1) + ".dat");
    write_comparison_data(dir / data.back(), reports[k]);
  }
  const std::string png = "comparison.png", gp = "comparison.gp";
  std::ofstream g(dir / gp);
  g << "set terminal pngcairo size 1000,800 noenhanced\nset output '" << png << "'\n"
    << "set multiplot layout 2,1 title 'campaign " << reports[0].campaign
    << ": profiles side by side (shaded: learning OFF/STOP grey, START blue)'\n"
    << "set grid\nset xlabel 'insertion'\nset key top left opaque box\nset yrange [0:*]\n"
    << "set offsets 0, 0, graph 0.3, 0\n";
  set_insertion_axis(g, reports[0]);
  mark_learning_states(g, reports[0]);
  g << "set ylabel 'alignment motions'\nplot ";
  for (std::size_t k = 0; k < reports.size(); ++k) {
    // Successes joined by a line; failures as crosses at their motion count.
    g << (k ? ", " : "") << "'" << data[k].string() << "' u 1:2 w l lc " << k + 1
      << " notitle, '' u 1:($3==1?$2:1/0) w p pt 7 lc " << k + 1 << " t '" << labels[k]
      << " ok', '' u 1:($3==0?$2:1/0) w p pt 2 ps 2 lc " << k + 1 << " t '" << labels[k]
      << " failed'";
  }
  g << "\nset ylabel 'knowledge base size'\nplot ";
  for (std::size_t k = 0; k < reports.size(); ++k) {
    g << (k ? ", " : "") << "'" << data[k].string() << "' u 1:4 w lp lc " << k + 1 << " t '"
      << labels[k] << "'";
  }
  g << "\nunset multiplot\n";
  g.close();
  run_gnuplot(dir, gp);
  return dir / png;
}

}  // namespace rac::cell
