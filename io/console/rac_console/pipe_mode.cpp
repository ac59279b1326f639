#include "io/console/rac_console/pipe_mode.hpp"

#include <iostream>

#include "io/console/line_protocol.hpp"

namespace rac::console::tool {
namespace {

// The n-th word (0-based) of a line; "" when it has fewer.
std::string word(const std::string& line, std::size_t n) {
  std::size_t start = 0;
  for (std::size_t i = 0; i < n; ++i) {
    start = line.find(' ', start);
    if (start == std::string::npos) return "";
    ++start;
  }
  return line.substr(start, line.find(' ', start) - start);
}

bool is_quit(const std::string& line) {
  const Tokens tokens = tokenise(line);
  return tokens.ok() && tokens.words.size() == 1 && tokens.words[0] == "quit";
}

// What pipe mode waits for with --wait-event TOPIC: the end event of every job of that topic
// the commands started or queued (at least one), and whether each ended well.
class JobWatch {
 public:
  explicit JobWatch(std::string topic) : topic_(std::move(topic)) {}
  [[nodiscard]] bool active() const { return !topic_.empty(); }
  // "OK started insert" / "OK queued insert (...)": one more end event to wait for.
  void on_reply(const std::string& line) {
    const std::string verb = word(line, 1);
    if ((verb == "started" || verb == "queued") && word(line, 2) == topic_) ++expected_;
  }
  // "EVENT insert done|failed|cancelled ...": true when it is one of ours.
  bool on_event(const std::string& line) {
    if (!active() || word(line, 1) != topic_) return false;
    const std::string outcome = word(line, 2);
    failed_ = failed_ || outcome == "failed" || outcome == "cancelled";
    ++seen_;
    return true;
  }
  [[nodiscard]] bool satisfied() const { return seen_ >= (expected_ == 0 ? 1 : expected_); }
  [[nodiscard]] bool started_any() const { return expected_ > 0; }
  [[nodiscard]] bool failed() const { return failed_; }
  [[nodiscard]] const std::string& topic() const { return topic_; }

 private:
  std::string topic_;
  int expected_ = 0;
  int seen_ = 0;
  bool failed_ = false;
};

}  // namespace

int run_pipe_mode(ClientConnection& connection, std::istream& input, std::ostream& output,
                  const PipeOptions& options) {
  JobWatch watch(options.wait_topic);
  if (watch.active()) {
    const auto reply = connection.send_line("subscribe " + quote_word(options.wait_topic))
                           ? connection.read_reply()
                           : std::nullopt;
    if (!reply || classify_server_line(*reply) != ServerLineKind::kOk) {
      std::cerr << "rac-console: cannot subscribe to '" << options.wait_topic
                << "': " << reply.value_or("(closed)") << '\n';
      return kConnectionLost;
    }
  }
  bool all_ok = true;
  std::string command;
  while (std::getline(input, command)) {
    if (!expects_reply(command)) continue;
    if (!connection.send_line(command)) {
      std::cerr << "rac-console: the server closed the connection\n";
      return kConnectionLost;
    }
    for (;;) {
      const auto line = connection.read_line();
      if (!line) {
        std::cerr << "rac-console: the server closed the connection before replying to '"
                  << sanitise(command) << "'\n";
        return kConnectionLost;
      }
      output << *line << '\n' << std::flush;
      const auto kind = classify_server_line(*line);
      if (kind == ServerLineKind::kEvent) {
        (void)watch.on_event(*line);
        continue;
      }
      if (kind == ServerLineKind::kContinuation) continue;  // a multi-line reply goes on
      if (kind == ServerLineKind::kOk) {
        watch.on_reply(*line);
      } else {
        all_ok = false;
      }
      break;
    }
    if (is_quit(command)) return all_ok ? kAllOk : kSomeErr;
  }
  // A refused command started nothing to wait for: waiting would hang the script.
  const bool wait = watch.active() && (all_ok || watch.started_any());
  while (wait && !watch.satisfied()) {
    const auto line = connection.read_line();
    if (!line) {
      std::cerr << "rac-console: the server closed the connection before event '" << watch.topic()
                << "'\n";
      return kConnectionLost;
    }
    output << *line << '\n' << std::flush;
    if (classify_server_line(*line) == ServerLineKind::kEvent) (void)watch.on_event(*line);
  }
  return all_ok && !watch.failed() ? kAllOk : kSomeErr;
}

}  // namespace rac::console::tool
