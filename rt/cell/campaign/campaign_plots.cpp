#include "rt/cell/campaign/campaign_plots.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace rac::cell {
namespace {

const char* const kMotions[] = {"X+",  "X-",  "Y+",  "Y-",  "Z+",  "Z-",
                                "Rx+", "Rx-", "Ry+", "Ry-", "Rz+", "Rz-"};

int motion_row(const std::string& m) {
  for (int i = 0; i < 12; ++i) {
    if (m == kMotions[i]) return i + 1;
  }
  return 0;  // none
}

void run_gnuplot(const std::filesystem::path& script) {
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed for gnuplot");
  if (pid == 0) {
    ::execlp("gnuplot", "gnuplot", script.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw std::runtime_error(
        "gnuplot failed on " + script.string() +
        (WIFEXITED(status) && WEXITSTATUS(status) == 127 ? " (gnuplot not installed)" : ""));
  }
}

std::filesystem::path plot_insertion(const std::filesystem::path& dir, const InsertionReport& ins) {
  char stem[64];
  std::snprintf(stem, sizeof stem, "insertion-%03d", ins.index);
  const auto dat = dir / (std::string(stem) + ".dat");
  {
    std::ofstream d(dat);
    d << "# step fx fy fz mx my mz motion_row\n";
    for (const auto& s : ins.steps) {
      d << s.step;
      for (double v : s.after) d << ' ' << v;
      d << ' ' << motion_row(s.motion) << '\n';
    }
  }
  const auto png = dir / (std::string(stem) + ".png");
  const auto gp = dir / (std::string(stem) + ".gp");
  std::ofstream g(gp);
  g << "set terminal pngcairo size 900,900 noenhanced\nset output '" << png.string() << "'\n"
    << "set multiplot layout 3,1 title 'insertion " << ins.index << " (" << ins.parts << ", offset "
    << ins.offset[0] << ", " << ins.offset[1] << ", " << ins.offset[2] << "; learning "
    << ins.learning << "; " << ins.result << ")'\n"
    << "set grid\nset xlabel 'step'\nset ylabel 'force [lb]'\n"
    << "plot '" << dat.string()
    << "' u 1:2 w lp t 'fx', '' u 1:3 w lp t 'fy', '' u 1:4 w lp t 'fz'\n"
    << "set ylabel 'moment [lb in]'\n"
    << "plot '" << dat.string()
    << "' u 1:5 w lp t 'mx', '' u 1:6 w lp t 'my', '' u 1:7 w lp t 'mz'\n"
    << "set ylabel 'motion'\nset ytics (";
  for (int i = 0; i < 12; ++i) g << (i ? ", " : "") << "'" << kMotions[i] << "' " << i + 1;
  g << ")\nset yrange [0.5:12.5]\nplot '" << dat.string() << "' u 1:8 w p pt 7 t 'motion'\n"
    << "unset multiplot\n";
  g.close();
  run_gnuplot(gp);
  return png;
}

std::filesystem::path plot_campaign(const std::filesystem::path& dir, const CampaignReport& r) {
  const auto dat = dir / "campaign.dat";
  {
    std::ofstream d(dat);
    d << "# index alignment exploration total learning_on kb_size new_patterns\n";
    for (const auto& i : r.insertions) {
      d << i.index << ' ' << i.alignment_motions << ' ' << i.exploration_motions << ' '
        << i.total_motions << ' ' << (i.learning == "OFF" || i.learning == "STOP" ? 0 : 1) << ' '
        << i.kb_size << ' ' << i.new_patterns << '\n';
    }
  }
  const auto png = dir / "campaign.png";
  const auto gp = dir / "campaign.gp";
  std::ofstream g(gp);
  g << "set terminal pngcairo size 900,700 noenhanced\nset output '" << png.string() << "'\n"
    << "set multiplot layout 2,1 title 'campaign " << r.campaign << " (profile " << r.profile
    << ")'\n"
    << "set grid\nset xlabel 'insertion'\nset ylabel 'motions'\nset style fill solid 0.3\n"
    << "plot '" << dat.string() << "' u 1:($5==1?$2:1/0) w boxes t 'alignment (learning on)', "
    << "'' u 1:($5==0?$2:1/0) w boxes t 'alignment (learning off)', '' u 1:3 w lp t 'exploration'\n"
    << "set ylabel 'patterns'\nplot '" << dat.string() << "' u 1:6 w lp t 'knowledge base size', "
    << "'' u 1:7 w impulses lw 3 t 'new patterns'\nunset multiplot\n";
  g.close();
  run_gnuplot(gp);
  return png;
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

std::vector<std::filesystem::path> write_plots(const std::filesystem::path& dir,
                                               const CampaignReport& report) {
  std::filesystem::create_directories(dir);
  std::vector<std::filesystem::path> out;
  out.push_back(plot_campaign(dir, report));
  for (const auto& ins : report.insertions) {
    if (!ins.steps.empty()) out.push_back(plot_insertion(dir, ins));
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
    data.push_back(dir / ("comparison-" + std::to_string(k + 1) + ".dat"));
    write_comparison_data(data.back(), reports[k]);
  }
  const auto png = dir / "comparison.png";
  const auto gp = dir / "comparison.gp";
  std::ofstream g(gp);
  g << "set terminal pngcairo size 1000,800 noenhanced\nset output '" << png.string() << "'\n"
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
  run_gnuplot(gp);
  return png;
}

}  // namespace rac::cell
