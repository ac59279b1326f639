#include "rt/cell/app/run_command.hpp"

#include <signal.h>
#include <unistd.h>

#include <fstream>
#include <iostream>
#include <memory>
#include <optional>

#include "io/console/console_server.hpp"
#include "io/console/socket_path.hpp"
#include "io/jr3/mapping.hpp"
#include "nnc/kb_file.hpp"
#include "rt/cell/app/console_commands.hpp"
#include "rt/cell/app/console_control.hpp"
#include "rt/cell/app/record_commands.hpp"
#include "rt/cell/app/service_notifier.hpp"
#include "rt/cell/campaign/cellsim_links.hpp"
#include "rt/cell/config/learning_profile_file.hpp"
#include "rt/cell/config/rac_config.hpp"
#include "rt/cell/console/console_status_text.hpp"
#include "rt/cell/desk/desk_server.hpp"
#include "rt/cell/desk/desk_status.hpp"

namespace rac::cell {
namespace {

// Blocks SIGINT/SIGTERM in every thread (set before any thread starts) and waits for one.
sigset_t block_stop_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  return set;
}

CellLinks hardware_links(const RacConfig& c, std::optional<jr3::MappedArea>& jr3) {
  jr3 = jr3::open_pci_sensor(c.sensor.pci_device, 0, "sensor.pci_device");
  return CellLinks{&rt::real_clock(),
                   jr3->area,
                   val::SerialLine::open({c.alter.device, c.alter.baud}),
                   val::SerialLine::open({c.supervisor.device, c.supervisor.baud}),
                   {}};
}

// The desk's endpoint from --desk or [desk] listen, checked before anything starts; nullopt
// when the desk is off. @throw desk::DeskError (a bad address, a non-loopback bind without a token)
std::optional<desk::DeskEndpoint> desk_endpoint(const std::string& option, const DeskConfig& c,
                                                const std::string& token) {
  const std::string& listen = option.empty() ? c.listen : option;
  if (listen.empty()) return std::nullopt;
  auto endpoint = desk::parse_desk_endpoint(listen);
  desk::check_bind_allowed(endpoint, token);
  return endpoint;
}

// The desk's console identity in the command registry (real console clients count from 1).
constexpr console::ClientId kDeskClient = ~console::ClientId{0};

// Written at start, removed only after a clean stop (a signal): found at start, it means the
// last daemon died (a crash, an error exit, a kill, a power cut) and this one was restarted.
class RunningMarker {
 public:
  explicit RunningMarker(std::filesystem::path file)
      : file_(std::move(file)), unclean_(std::filesystem::exists(file_)) {
    std::ofstream(file_) << ::getpid() << "\n";
  }
  void stopped_cleanly() const {
    std::error_code ec;
    std::filesystem::remove(file_, ec);
  }
  RunningMarker(const RunningMarker&) = delete;
  RunningMarker& operator=(const RunningMarker&) = delete;
  [[nodiscard]] bool last_stop_was_unclean() const noexcept { return unclean_; }

 private:
  std::filesystem::path file_;
  bool unclean_;
};

// --record DIR: on from the sampler's first cycle, so the recording holds the DSP's whole
// history (what an exact replay needs). @throw RecordingError (DIR cannot be written)
void start_recording(CellController& cell, const std::string& dir) {
  const auto file = cell.recorder().start(dir);
  std::cout << "rac: recording to " << file.string() << " (" << cell.recorder().status() << ")"
            << std::endl;
  if (cell.recorder().rate_hz() != 8000) {
    std::cout << "rac: note: the sampler runs below 8 kHz here, so the recording misses DSP "
                 "samples and a replay only approximates it ([sensor] sim_rate_hz = 8000 on the "
                 "simulated clock records every one)"
              << std::endl;
  }
}

// A restarted daemon never moves by itself: it holds until the operator's reset.
void hold_after_unclean_stop(CellController& cell, const std::string& out_dir) {
  cell.safety().trip(SafetyCause::kOperatorStop, cell.clock().now());
  std::cerr << "rac: the last daemon did not stop cleanly (" << out_dir
            << "/rac.running was left): holding in the safe state until the operator's reset"
            << std::endl;
}

// The console's listeners: --socket, else rac.toml's console.socket; TCP on loopback when
// console.tcp_port is set.
console::ServerConfig console_server_config(const std::string& socket_option,
                                            const ConsoleConfig& c) {
  console::ServerConfig server_config;
  if (!socket_option.empty()) {
    server_config.socket_path = socket_option;
  } else if (!c.socket.empty()) {
    server_config.socket_path = c.socket;
  }
  if (c.tcp_port != 0) {
    server_config.tcp =
        console::TcpListenerConfig{"127.0.0.1", static_cast<std::uint16_t>(c.tcp_port), c.token};
  }
  return server_config;
}

// The desk's server settings: where it listens, its token, the limits its page draws.
desk::DeskServerConfig desk_config(const desk::DeskEndpoint& at, const std::string& token,
                                   const SensorConfig& sensor) {
  desk::DeskServerConfig dc;
  dc.endpoint = at;
  dc.token = token;
  dc.limits.force_lb = sensor.force_limit_lb;
  dc.limits.moment_lbin = sensor.moment_limit_lbin;
  dc.limits.token_set = !token.empty();
  return dc;
}

// Starts the desk: its page, its stream fed by the drain (the cell's observer), its commands
// through `registry`.
std::unique_ptr<desk::DeskServer> start_desk(const desk::DeskServerConfig& dc, desk::DeskFeed& feed,
                                             console::CommandRegistry& registry,
                                             CellController& cell) {
  auto desk_server = std::make_unique<desk::DeskServer>(
      dc, feed, desk::DeskAssets::load(desk::DeskAssets::find_www()),
      desk::DeskHooks{[&cell] { return desk::status_message(cell); },
                      [&registry](std::span<const std::string> words) {
                        return registry.dispatch(words, kDeskClient);
                      }});
  cell.set_observer(&feed);
  desk_server->start();
  std::cout << "rac: desk on http://" << dc.endpoint.address << ":" << desk_server->port() << "/"
            << std::endl;
  return desk_server;
}

// The console's run-time state at start-up: where its files go, the knowledge base it shows.
void start_session(ConsoleSession& session, CellController& cell,
                   const std::filesystem::path& config_dir, const std::string& out_dir,
                   const std::string& units, const std::filesystem::path& kb_file) {
  session.config_dir = config_dir;
  session.out_dir = out_dir;
  session.kb_dir = out_dir;  // where the EKB is saved: the console's KB directory
  session.units = parse_units(units);
  session.kb_file = kb_file;
  refresh_kb_view(cell, session, "start-up");
}

// What the console and the desk serve, made by RunCommand::run.
struct Served {
  CellController& cell;
  const RacConfig& config;
  std::filesystem::path config_dir;
  std::string out_dir, units, socket;
  std::optional<desk::DeskEndpoint> desk_at;  // nullopt: no desk
  desk::DeskFeed* desk_feed;                  // the cell's observer when the desk is on
  std::string desk_token;
  bool restarted;  // the last daemon did not stop cleanly
};

// Serves the console (and the desk) until SIGINT or SIGTERM, then stops them and the cell, in
// that order.
void serve_until_signal(const Served& d, const sigset_t& stop_signals, ServiceNotifier& systemd) {
  console::ServerConfig server_config = console_server_config(d.socket, d.config.console);
  // The session outlives the job runner (jobs read it) and the server outlives both (jobs
  // publish their end through it).
  std::unique_ptr<console::ConsoleServer> server;
  ConsoleSession session;
  start_session(session, d.cell, d.config_dir, d.out_dir, d.units, d.config_dir / d.config.nnc.kb);
  console::JobRunner jobs(
      [&server, &session, &cell = d.cell](std::string_view topic, std::string_view text) {
        if (session.record_job(topic, text))
          refresh_kb_view(cell, session, "the end of job " + std::string(topic));
        if (server) server->publish_event(topic, text);
      });
  console::CommandRegistry registry;
  register_console_commands(registry, d.cell, jobs, session);
  // A client that disconnects gives control up; the cell stays as it is (console_control.hpp).
  server_config.on_disconnect = [&session, &jobs](console::ClientId id) {
    console_client_left(session, jobs, id);
  };
  server = std::make_unique<console::ConsoleServer>(server_config, std::move(registry));
  d.cell.set_event_sink(
      [&server](const std::string& line) { server->publish_event("fault", line); });
  server->start();
  // The desk's commands go through a registry of the same commands (one set of rules); the
  // desk only decides which of them the page may send (desk_protocol.hpp).
  console::CommandRegistry desk_registry;
  std::unique_ptr<desk::DeskServer> desk_server;
  if (d.desk_at) {
    register_console_commands(desk_registry, d.cell, jobs, session);
    desk_server = start_desk(desk_config(*d.desk_at, d.desk_token, d.config.sensor), *d.desk_feed,
                             desk_registry, d.cell);
  }
  std::cout << "rac: console on " << server->socket_path().string() << "; " << status_line(d.cell)
            << std::endl;
  systemd.ready("console on " + server->socket_path().string() +
                (d.restarted ? "; restarted: safe state until reset" : ""));
  int sig = 0;
  sigwait(&stop_signals, &sig);
  std::cout << "rac: signal " << sig << ", stopping" << std::endl;
  systemd.stopping();
  d.cell.set_event_sink({});
  if (desk_server) desk_server->stop();
  jobs.request_stop();
  server->stop();
  d.cell.stop();
}

}  // namespace

void RunCommand::add_to(CLI::App& app) {
  sub_ = app.add_subcommand("run", "the controller daemon with its operator console");
  sub_->add_option("--config-dir", config_dir_,
                   "configuration directory (default ./config, then the installed etc/rac)");
  sub_->add_option("--clock", clock_, "simulated cell only: real (default) or sim")
      ->check(CLI::IsMember({"sim", "real"}));
  sub_->add_option("--socket", socket_, "console socket path (default from rac.toml)");
  sub_->add_option("--profile", profile_, "learning profile (default: nnc.profile in rac.toml)");
  sub_->add_option("--out", out_dir_,
                   "output directory (EKB, logs, console campaigns' reports; default: "
                   "telemetry.dir of rac.toml, then /daemon)");
  sub_->add_option("--units", units_, "console display units: lb (lb, lb in) or si (N, N m)")
      ->check(CLI::IsMember({"lb", "si"}))
      ->capture_default_str();
  sub_->add_option("--desk", desk_,
                   "serve the cell desk (browser view) on [ADDR:]PORT (127.0.0.1 when only a "
                   "port; 0: any free port)");
  sub_->add_option("--record", record_dir_,
                   "record the 8 kHz wrench stream from the first sampler cycle into DIR "
                   "(format: io/jr3/csv_replay.hpp; replay: rac replay FILE)");
  sub_->add_option("--desk-token", desk_token_,
                   "token the desk page needs for insert/campaign/reset (and any non-loopback "
                   "bind)");
}

int RunCommand::run() {
  const sigset_t stop_signals = block_stop_signals();
  try {
    const auto config_dir = find_config_dir(config_dir_);
    const RacConfig config = load_rac_config(config_dir / "rac.toml");
    const std::string desk_token = desk_token_.empty() ? config.desk.token : desk_token_;
    const auto desk_at = desk_endpoint(desk_, config.desk, desk_token);
    // Outlives the controller: the drain and control threads call it until cell.stop().
    std::unique_ptr<desk::DeskFeed> desk_feed;
    if (desk_at) desk_feed = std::make_unique<desk::DeskFeed>();
    const CellProfile profile =
        load_profile(profile_path(config_dir, profile_.empty() ? config.nnc.profile : profile_));
    const nnc::KnowledgeBase kb =
        nnc::load_knowledge_base(config_dir / config.nnc.kb, profile.learning.kb_capacity);
    std::unique_ptr<CellsimLinks> sim;
    std::optional<jr3::MappedArea> jr3;
    if (out_dir_.empty())
      out_dir_ = (std::filesystem::path(config.telemetry.dir) / "daemon").string();
    std::filesystem::create_directories(out_dir_);
    if (config.sensor.source == "sim") {
      sim = std::make_unique<CellsimLinks>(
          CellsimOptions{config_dir, "circular-chamfered", 1, clock_,
                         std::filesystem::path(out_dir_) / "cellsim.log"},
          config);
    }
    CellController cell(config, profile, kb, sim ? sim->take_links() : hardware_links(config, jr3),
                        out_dir_);
    ServiceNotifier systemd;
    cell.set_heartbeat([&systemd] { systemd.keep_alive(); });
    if (!record_dir_.empty()) start_recording(cell, record_dir_);  // before the first cycle
    const RunningMarker running(std::filesystem::path(out_dir_) / "rac.running");
    cell.start();
    if (running.last_stop_was_unclean()) hold_after_unclean_stop(cell, out_dir_);
    if (sim) (void)cell.supervisor("CALIBRATE");

    serve_until_signal({cell, config, config_dir, out_dir_, units_, socket_, desk_at,
                        desk_feed.get(), desk_token, running.last_stop_was_unclean()},
                       stop_signals, systemd);
    if (cell.recorder().active())
      std::cout << "rac: recorded " << recording_summary_text(cell.recorder().stop()) << std::endl;
    running.stopped_cleanly();
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "rac: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace rac::cell
