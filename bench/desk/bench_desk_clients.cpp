// rac-bench-desk: does the desk cost the real-time loops anything?
//
// Runs the controller on the simulated cell with the REAL clock (the sampler at 8 kHz, the
// ALTER scheduler answering VAL's 28 ms requests in an idle ALTER session), with the desk
// serving 0 or N WebSocket clients that read everything, alternating the two conditions run
// by run. Prints per run and as medians: the sampler's wake-up latency p99.9 and the ALTER
// host turnaround p99.9, and the ratio N clients / 0 clients (the goal: <= 1.05).
//
//   rac-bench-desk [--runs 3] [--seconds 8] [--clients 8]
// clang-format off
#include <utility>  // before Boost 1.74's asio: its awaitable.hpp uses std::exchange
// clang-format on
#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <cstdio>
#include <thread>
#include <vector>

#include "io/console/command_registry.hpp"
#include "nnc/kb_file.hpp"
#include "rt/cell/campaign/cell_figures.hpp"
#include "rt/cell/campaign/cellsim_links.hpp"
#include "rt/cell/desk/desk_server.hpp"
#include "rt/cell/desk/desk_status.hpp"

namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using namespace rac::cell;

// N browsers that read every message, on one thread of their own.
class Readers {
 public:
  Readers(std::uint16_t port, int n) {
    for (int i = 0; i < n; ++i) {
      auto& c = clients_.emplace_back(std::make_unique<Client>(io_));
      c->ws.next_layer().connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port));
      c->ws.handshake("127.0.0.1:" + std::to_string(port), "/ws");
      read(*c);
    }
    thread_ = std::thread([this] { io_.run(); });
  }
  Readers(const Readers&) = delete;
  Readers& operator=(const Readers&) = delete;
  ~Readers() {
    io_.stop();
    thread_.join();
  }
  [[nodiscard]] std::uint64_t messages() const { return messages_.load(); }

 private:
  struct Client {
    explicit Client(asio::io_context& io) : ws(io) {}
    websocket::stream<tcp::socket> ws;
    beast::flat_buffer buffer;
  };
  void read(Client& c) {
    c.ws.async_read(c.buffer, [this, &c](boost::system::error_code ec, std::size_t) {
      if (ec) return;
      c.buffer.consume(c.buffer.size());
      messages_.fetch_add(1);
      read(c);
    });
  }
  asio::io_context io_;
  std::vector<std::unique_ptr<Client>> clients_;
  std::atomic<std::uint64_t> messages_{0};
  std::thread thread_;
};

struct RunFigures {
  int clients = 0;
  double wakeup_p999_us = 0, turnaround_p999_us = 0;
  std::uint64_t wakeups = 0, turnarounds = 0, messages = 0;
  bool sched_fifo = false;
};

RunFigures run_once(int clients, double seconds, const std::filesystem::path& out) {
  const auto config_dir = find_config_dir("");
  const RacConfig config = load_rac_config(config_dir / "rac.toml");
  const CellProfile profile = load_profile(profile_path(config_dir, config.nnc.profile));
  const auto kb =
      rac::nnc::load_knowledge_base(config_dir / config.nnc.kb, profile.learning.kb_capacity);
  std::filesystem::create_directories(out);
  CellsimLinks sim({config_dir, "circular-chamfered", 1, "real", out / "cellsim.log"}, config);
  desk::DeskFeed feed;
  CellController cell(config, profile, kb, sim.take_links(), out);
  cell.set_observer(&feed);
  cell.start();
  (void)cell.supervisor("CALIBRATE");
  rac::console::CommandRegistry registry;  // the bench sends no commands
  desk::DeskServerConfig dc;
  desk::DeskServer server(dc, feed, desk::DeskAssets::load(desk::DeskAssets::find_www()),
                          desk::DeskHooks{[&cell] { return desk::status_message(cell); },
                                          [&registry](std::span<const std::string> w) {
                                            return registry.dispatch(w, 1);
                                          }});
  server.start();
  RunFigures f;
  f.clients = clients;
  {
    Readers readers(server.port(), clients);
    const auto r = cell.supervisor("EXECUTE ALTER");
    if (!r.ok) throw std::runtime_error("EXECUTE ALTER: " + r.error);
    std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
    (void)cell.supervisor("NOALTER");
    f.messages = readers.messages();
  }
  CampaignReport report;
  fill_figures(report, cell.figures());
  f.wakeup_p999_us = report.sampler.wakeup.p999_us;
  f.wakeups = report.sampler.wakeup.count;
  f.turnaround_p999_us = report.alter.turnaround.p999_us;
  f.turnarounds = report.alter.turnaround.count;
  f.sched_fifo = report.rt.sched_fifo;
  cell.set_observer(nullptr);
  server.stop();
  cell.stop();
  return f;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0 : (n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(
      "rac-bench-desk: the 8 kHz loop's wake-up and the ALTER turnaround with and without desk "
      "clients");
  int runs = 3, clients = 8;
  double seconds = 8;
  std::string out = "rac-out/bench-desk";
  app.add_option("--runs", runs, "runs per condition (alternating)")->check(CLI::Range(1, 50));
  app.add_option("--seconds", seconds, "ALTER session length per run [s]")
      ->check(CLI::Range(1.0, 600.0));
  app.add_option("--clients", clients, "desk clients in the loaded condition")
      ->check(CLI::Range(1, 64));
  app.add_option("--out", out, "scratch directory (cellsim log, EKB)");
  CLI11_PARSE(app, argc, argv);
  try {
    std::vector<double> wake[2], turn[2];
    std::printf("%-4s %-8s %14s %10s %18s %8s %10s %s\n", "run", "clients", "wakeup p99.9",
                "wakeups", "turnaround p99.9", "replies", "messages", "sched_fifo");
    for (int i = 0; i < 2 * runs; ++i) {
      const int k = i % 2;
      const RunFigures f = run_once(k == 0 ? 0 : clients, seconds,
                                    std::filesystem::path(out) / ("run-" + std::to_string(i)));
      wake[k].push_back(f.wakeup_p999_us);
      turn[k].push_back(f.turnaround_p999_us);
      std::printf("%-4d %-8d %11.1f us %10llu %15.1f us %8llu %10llu %s\n", i + 1, f.clients,
                  f.wakeup_p999_us, static_cast<unsigned long long>(f.wakeups),
                  f.turnaround_p999_us, static_cast<unsigned long long>(f.turnarounds),
                  static_cast<unsigned long long>(f.messages), f.sched_fifo ? "yes" : "no");
      std::fflush(stdout);
    }
    const double w0 = median(wake[0]), w1 = median(wake[1]), t0 = median(turn[0]),
                 t1 = median(turn[1]);
    std::printf("\nmedians over %d runs each:\n", runs);
    std::printf(
        "  sampler wake-up p99.9:   0 clients %8.1f us   %d clients %8.1f us   ratio %.3f\n", w0,
        clients, w1, w0 > 0 ? w1 / w0 : 0.0);
    std::printf(
        "  ALTER turnaround p99.9:  0 clients %8.1f us   %d clients %8.1f us   ratio %.3f\n", t0,
        clients, t1, t0 > 0 ? t1 / t0 : 0.0);
    std::printf("  goal: ratios <= 1.05\n");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rac-bench-desk: %s\n", e.what());
    return 1;
  }
}
