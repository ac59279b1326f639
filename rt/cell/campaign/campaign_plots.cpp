#include "rt/cell/campaign/campaign_plots.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace rac::cell {
namespace {

const char* const kMotions[] = {"X+", "X-", "Y+", "Y-", "Z+", "Z-", "Rx+", "Rx-", "Ry+", "Ry-", "Rz+", "Rz-"};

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
    throw std::runtime_error("gnuplot failed on " + script.string() +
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
    << "plot '" << dat.string() << "' u 1:2 w lp t 'fx', '' u 1:3 w lp t 'fy', '' u 1:4 w lp t 'fz'\n"
    << "set ylabel 'moment [lb in]'\n"
    << "plot '" << dat.string() << "' u 1:5 w lp t 'mx', '' u 1:6 w lp t 'my', '' u 1:7 w lp t 'mz'\n"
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
    << "set multiplot layout 2,1 title 'campaign " << r.campaign << " (profile " << r.profile << ")'\n"
    << "set grid\nset xlabel 'insertion'\nset ylabel 'motions'\nset style fill solid 0.3\n"
    << "plot '" << dat.string() << "' u 1:($5==1?$2:1/0) w boxes t 'alignment (learning on)', "
    << "'' u 1:($5==0?$2:1/0) w boxes t 'alignment (learning off)', '' u 1:3 w lp t 'exploration'\n"
    << "set ylabel 'patterns'\nplot '" << dat.string() << "' u 1:6 w lp t 'knowledge base size', "
    << "'' u 1:7 w impulses lw 3 t 'new patterns'\nunset multiplot\n";
  g.close();
  run_gnuplot(gp);
  return png;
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
  std::filesystem::create_directories(dir);
  const auto png = dir / "comparison.png";
  const auto gp = dir / "comparison.gp";
  std::ofstream g(gp);
  g << "set terminal pngcairo size 900,500 noenhanced\nset output '" << png.string() << "'\n"
    << "set grid\nset xlabel 'insertion'\nset ylabel 'alignment motions (failed: plotted at 0 with x)'\n"
    << "set title 'campaign " << (reports.empty() ? "" : reports[0].campaign) << ": profiles side by side'\nplot ";
  for (std::size_t k = 0; k < reports.size(); ++k) {
    const auto dat = dir / ("comparison-" + reports[k].profile + ".dat");
    std::ofstream d(dat);
    for (const auto& i : reports[k].insertions) {
      d << i.index << ' ' << i.alignment_motions << ' ' << (i.result == "ok" ? 1 : 0) << '\n';
    }
    g << (k ? ", " : "") << "'" << dat.string() << "' u 1:($3==1?$2:1/0) w lp t '" << reports[k].profile
      << "', '' u 1:($3==0?0:1/0) w p pt 2 ps 2 t '" << reports[k].profile << " failed'";
  }
  g << "\n";
  g.close();
  run_gnuplot(gp);
  return png;
}

}  // namespace rac::cell
