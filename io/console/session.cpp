#include "io/console/session.hpp"

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/local/stream_protocol.hpp>
#include <boost/asio/read.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/write.hpp>
#include <chrono>

namespace rac::console {
namespace {

namespace asio = boost::asio;

// Same length and every byte compared, so the time taken does not tell how much matched.
bool token_matches(std::string_view given, std::string_view expected) noexcept {
  unsigned char diff = given.size() == expected.size() ? 0 : 1;
  for (std::size_t i = 0; i < given.size(); ++i) {
    diff |= static_cast<unsigned char>(given[i] ^ expected[i % expected.size()]);
  }
  return diff == 0;
}

std::string whole_millis(rt::Nanos ns) { return std::to_string(ns / rt::kNanosPerMilli); }

std::string cut_to_reply_limit(std::string line) {
  static constexpr std::string_view kMark = " ...(cut)";
  if (line.size() > kMaxReplyBytes) {
    line.resize(kMaxReplyBytes - kMark.size());
    line += kMark;
  }
  return line;
}

template <class Socket>
class SocketSession final : public Session {
 public:
  SocketSession(ServerCore& core, Socket socket, ClientId id, std::string peer, bool needs_auth)
      : Session(core, id, std::move(peer), needs_auth),
        socket_(std::move(socket)),
        auth_timer_(socket_.get_executor()) {}

 private:
  void async_read(char* data, std::size_t size) override {
    socket_.async_read_some(
        asio::buffer(data, size),
        [self = shared_from_this()](const boost::system::error_code& ec, std::size_t bytes) {
          static_cast<SocketSession&>(*self).on_read(ec, bytes);
        });
  }
  void async_write_front(const std::string& line) override {
    asio::async_write(
        socket_, asio::buffer(line),
        [self = shared_from_this()](const boost::system::error_code& ec, std::size_t /*bytes*/) {
          static_cast<SocketSession&>(*self).on_written(ec);
        });
  }
  // Asio's timer is the server thread's only timer; it measures the same CLOCK_MONOTONIC as
  // rt::RealClock.
  void arm_timer(rt::Nanos timeout) override {
    auth_timer_.expires_after(std::chrono::nanoseconds(timeout));
    auth_timer_.async_wait([self = shared_from_this()](const boost::system::error_code& ec) {
      static_cast<SocketSession&>(*self).on_timer(ec);
    });
  }
  void close_socket() noexcept override {
    auth_timer_.cancel();
    boost::system::error_code ignored;
    socket_.shutdown(Socket::shutdown_both, ignored);
    socket_.close(ignored);
  }

  Socket socket_;
  asio::steady_timer auth_timer_;
};

}  // namespace

Session::Session(ServerCore& core, ClientId id, std::string peer, bool needs_auth)
    : core_(core),
      id_(id),
      peer_(std::move(peer)),
      remote_(needs_auth),
      authenticated_(!needs_auth) {}

void Session::start() {
  if (!authenticated_) {
    const std::size_t limit = core_.config.tcp->max_unauthenticated;
    if (core_.count(true, Admission::kPending) > limit) {  // this one counts too
      refuse("too many connections waiting to authenticate (" + std::to_string(limit) + ")");
      return;
    }
    deliver(format_banner(core_.config.name, true));
    arm_timer(core_.config.tcp->auth_timeout);
    read_more();
    return;
  }
  const auto busy_note = admit();
  if (!busy_note) return;
  deliver(format_banner(core_.config.name, false) + *busy_note);
  read_more();
}

std::optional<std::string> Session::admit() {
  const std::size_t limit = remote_ ? core_.config.tcp->max_clients : core_.config.max_clients;
  last_line_ = rt::real_clock().now();
  if (core_.count(remote_, Admission::kServed) < limit) {
    admission_ = Admission::kServed;
    arm_timer(core_.config.idle_timeout);
    return std::string();
  }
  const std::string too_many = "too many " + std::string(remote_ ? "tcp" : "local") + " clients (" +
                               std::to_string(limit) + ")";
  if (!core_.make_emergency_room()) {
    refuse(too_many + " and every reserved connection is in use");
    return std::nullopt;
  }
  admission_ = Admission::kEmergency;
  core_.log("console: client " + std::to_string(id_) + " (" + peer_ + ") " + too_many +
            ": reserved path");
  arm_timer(core_.config.emergency_timeout);
  return "; busy: " + too_many + ", only " + core_.registry.emergency_names() + " and quit";
}

bool Session::counts_as(bool remote, Admission admission) const noexcept {
  return !closing_ && !closed_ && remote_ == remote && admission_ == admission;
}

bool Session::is_silent_emergency() const noexcept {
  return !closing_ && !closed_ && admission_ == Admission::kEmergency && !sent_line_;
}

void Session::refuse(std::string_view why) {
  core_.log("console: client " + std::to_string(id_) + " (" + peer_ +
            ") refused: " + std::string(why));
  deliver(format_reply(Reply::error(ErrorCode::kBusy, std::string(why))));
  close_after_flush();
}

void Session::on_timer(const boost::system::error_code& ec) {
  if (ec || closing_ || closed_) return;
  if (!authenticated_) {
    core_.log("console: client " + std::to_string(id_) + " (" + peer_ +
              ") refused: no auth line in time");
    deliver(format_reply(Reply::error(ErrorCode::kUnauthorised, "no 'auth <token>' line in time")));
    close_after_flush();
  } else if (admission_ == Admission::kEmergency) {
    refuse("reserved connection closed after " + whole_millis(core_.config.emergency_timeout) +
           " ms");
  } else {
    on_idle_check();
  }
}

void Session::on_idle_check() {
  const rt::Nanos idle_limit = core_.config.idle_timeout;
  if (all_topics_ || !topics_.empty()) {  // a subscriber waits for events: not idle
    arm_timer(idle_limit);
    return;
  }
  const rt::Nanos idle = rt::real_clock().now() - last_line_;
  if (idle < idle_limit) {
    arm_timer(idle_limit - idle);
    return;
  }
  const std::string why =
      "idle for " + whole_millis(idle) + " ms (limit " + whole_millis(idle_limit) + " ms); closed";
  core_.log("console: client " + std::to_string(id_) + " (" + peer_ + ") " + why);
  deliver(format_reply(Reply::error(ErrorCode::kNotAllowed, why)));
  close_after_flush();
}

void Session::read_more() {
  if (closing_ || closed_) return;
  async_read(read_buffer_.data(), read_buffer_.size());
}

void Session::on_read(const boost::system::error_code& ec, std::size_t bytes) {
  if (closed_) return;
  if (ec) {
    close(ec == asio::error::eof ? "disconnected" : "read failed: " + ec.message());
    return;
  }
  framer_.feed(std::string_view(read_buffer_.data(), bytes),
               [this](const FramedLine& line) { return on_line(line); });
  read_more();
}

bool Session::on_line(const FramedLine& line) {
  if (closing_ || closed_) return false;
  sent_line_ = true;
  last_line_ = rt::real_clock().now();
  const auto reply = answer(line);
  if (reply) {
    for (const auto& out : format_reply_lines(*reply)) deliver(out);
  }
  // Before authentication the only acceptable line is "auth <token>": a bad one ends it.
  if (!authenticated_ && reply && !reply->ok) close_after_flush();
  return !closing_ && !closed_;
}

std::optional<Reply> Session::answer(const FramedLine& line) {
  if (line.too_long) {
    return Reply::error(ErrorCode::kLineTooLong, "line of " + std::to_string(line.length) +
                                                     " bytes; the limit is " +
                                                     std::to_string(kMaxLineBytes));
  }
  if (auto bad = check_line_bytes(line.text)) return bad;
  if (is_ignorable(line.text)) return std::nullopt;
  Tokens tokens = tokenise(line.text);
  if (!tokens.ok()) return Reply::error(ErrorCode::kBadArguments, tokens.error);
  if (!authenticated_) return answer_unauthenticated(tokens.words);
  if (admission_ == Admission::kEmergency) return answer_emergency(tokens.words);
  if (CommandRegistry::is_reserved(tokens.words.front())) return answer_builtin(tokens.words);
  return timed_dispatch(tokens.words);
}

Reply Session::timed_dispatch(const std::vector<std::string>& words) {
  const rt::Nanos start = rt::real_clock().now();
  Reply reply = core_.registry.dispatch(words, id_);
  const rt::Nanos took = rt::real_clock().now() - start;
  if (took > core_.config.handler_budget) {
    core_.log("console: command '" + sanitise(words.front()) + "' from client " +
              std::to_string(id_) + " ran " + std::to_string(rt::to_millis(took)) +
              " ms, over the handler budget of " +
              std::to_string(rt::to_millis(core_.config.handler_budget)) +
              " ms; long work belongs in a JobRunner");
  }
  return reply;
}

std::optional<Reply> Session::answer_unauthenticated(const std::vector<std::string>& words) {
  const auto& expected = core_.config.tcp->token;
  if (words.size() == 2 && words[0] == "auth" && token_matches(words[1], expected)) {
    authenticated_ = true;
    core_.log("console: client " + std::to_string(id_) + " (" + peer_ + ") authenticated");
    const auto busy_note = admit();
    if (!busy_note) return std::nullopt;
    return Reply::success("authenticated" + *busy_note);
  }
  const bool tried = !words.empty() && words[0] == "auth";
  core_.log("console: client " + std::to_string(id_) + " (" + peer_ +
            ") refused: " + (tried ? "wrong token" : "no auth line"));
  deliver(format_reply(
      Reply::error(ErrorCode::kUnauthorised, tried ? "wrong token" : "send 'auth <token>' first")));
  close_after_flush();
  return std::nullopt;
}

std::optional<Reply> Session::answer_emergency(const std::vector<std::string>& words) {
  if (words.front() == "quit") return answer_builtin(words);
  if (core_.registry.is_emergency(words)) return timed_dispatch(words);
  return Reply::error(ErrorCode::kBusy, "too many clients: this reserved connection takes only " +
                                            core_.registry.emergency_names() + " and quit");
}

std::optional<Reply> Session::answer_builtin(const std::vector<std::string>& words) {
  const std::string& name = words.front();
  const auto args = std::span<const std::string>(words).subspan(1);
  if (name == "help") return help_reply(core_.registry, args);
  if (name == "subscribe") return subscribe(args, true);
  if (name == "unsubscribe") return subscribe(args, false);
  if (name == "auth") return Reply::error(ErrorCode::kNotAllowed, "already authenticated");
  // quit
  if (!args.empty()) return Reply::error(ErrorCode::kBadArguments, "quit takes no arguments");
  deliver(format_reply(Reply::success("bye")));
  close_after_flush();
  return std::nullopt;
}

Reply Session::subscribe(std::span<const std::string> topics, bool on) {
  for (const auto& topic : topics) {
    if (topic.empty()) return Reply::error(ErrorCode::kBadArguments, "empty topic");
  }
  if (topics.empty()) {
    all_topics_ = on;
    topics_.clear();
  } else if (on) {
    topics_.insert(topics.begin(), topics.end());
  } else {
    for (const auto& topic : topics) topics_.erase(topic);
  }
  if (all_topics_) return Reply::success("subscribed to all events");
  std::string list;
  for (const auto& topic : topics_) list += " " + topic;
  return Reply::success(topics_.empty() ? "subscribed to no events" : "subscribed to" + list);
}

bool Session::wants(const std::string& topic) const {
  return authenticated_ && (all_topics_ || topics_.contains(topic));
}

void Session::deliver(std::string_view line) {
  if (closing_ || closed_) return;  // after quit or a refusal nothing more is sent
  std::string framed = cut_to_reply_limit(std::string(line));
  framed.push_back('\n');
  if (output_bytes_ + framed.size() > core_.config.max_output_bytes) {
    close("not reading its replies (" + std::to_string(output_bytes_) + " bytes queued, limit " +
          std::to_string(core_.config.max_output_bytes) + ")");
    return;
  }
  output_bytes_ += framed.size();
  output_.push_back(std::move(framed));
  if (!writing_) {
    writing_ = true;
    async_write_front(output_.front());
  }
}

void Session::on_written(const boost::system::error_code& ec) {
  if (closed_) return;
  if (ec) {
    close("write failed: " + ec.message());
    return;
  }
  output_bytes_ -= output_.front().size();
  output_.pop_front();
  if (!output_.empty()) {
    async_write_front(output_.front());
    return;
  }
  writing_ = false;
  if (closing_) close("closed");
}

void Session::close_after_flush() {
  closing_ = true;
  if (!writing_) close("closed");
}

void Session::close(std::string_view why) {
  if (closed_) return;
  closed_ = true;
  closing_ = true;
  close_socket();
  core_.log("console: client " + std::to_string(id_) + " (" + peer_ + ") " + std::string(why));
  if (core_.config.on_disconnect) core_.config.on_disconnect(id_);
  core_.remove(id_);  // may drop the last owner but one: a handler's copy keeps us alive
}

template <class Socket>
std::shared_ptr<Session> make_session(ServerCore& core, Socket socket, std::string peer,
                                      bool needs_auth) {
  const ClientId id = core.next_id++;
  return std::make_shared<SocketSession<Socket>>(core, std::move(socket), id, std::move(peer),
                                                 needs_auth);
}

template std::shared_ptr<Session> make_session(ServerCore&, asio::local::stream_protocol::socket,
                                               std::string, bool);
template std::shared_ptr<Session> make_session(ServerCore&, asio::ip::tcp::socket, std::string,
                                               bool);

}  // namespace rac::console
