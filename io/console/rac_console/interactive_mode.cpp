#include "io/console/rac_console/interactive_mode.hpp"

#include <editline/readline.h>
#include <poll.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "io/console/command_completion.hpp"
#include "io/console/line_protocol.hpp"
#include "io/console/rac_console/pipe_mode.hpp"

namespace rac::console::tool {
namespace {

constexpr const char* kPrompt = "rac> ";
constexpr int kHistoryLines = 1000;

// libedit's callback interface takes a plain function, so the session it serves is a global;
// there is only ever one interactive session per process.
struct Interactive {
  ClientConnection* connection = nullptr;
  bool done = false;
  bool lost = false;
  bool quitting = false;
  bool typing = false;
  bool line_done = false;  // a line was just handed over: libedit left the terminal cooked
  bool ending = false;     // Ctrl-D seen: the line libedit hands over next is not sent  // keys
                           // arrived since the last Enter, so libedit's line is current
};
Interactive g_session;
CommandCompletion g_completion;           // from the server's `help`, at start
std::vector<std::string> g_words_before;  // the completed words left of the one typed
std::vector<std::string> g_matches;

// libedit asks for matches one at a time (state 0 first); each is malloc'ed for it to free.
char* next_match(const char* text, int state) {
  static std::size_t next = 0;
  if (state == 0) {
    g_matches = g_completion.complete(g_words_before, text);
    next = 0;
  }
  if (next >= g_matches.size()) return nullptr;
  return ::strdup(g_matches[next++].c_str());  // NOLINT(cppcoreguidelines-no-malloc): libedit frees
}

// Tab: commands, subcommands and argument choices of this server; never file names.
char** complete_word(const char* text, int start, int /*end*/) {
  rl_attempted_completion_over = 1;
  const Tokens before = tokenise(std::string(rl_line_buffer, static_cast<std::size_t>(start)));
  g_words_before = before.ok() ? before.words : std::vector<std::string>{};
  return rl_completion_matches(text, next_match);
}

// The completion table: the server's own help (a multi-line reply), before the prompt shows.
void load_completion(ClientConnection& connection) {
  if (!connection.send_line("help")) return;
  if (const auto reply = connection.read_reply()) g_completion.load_help(*reply);
}

std::string history_path() {
  const char* home = std::getenv("HOME");
  return home != nullptr ? std::string(home) + "/.rac_console_history" : std::string();
}

// Print a line from the server above the prompt and redraw the prompt with the text typed.
// Right after Enter libedit still holds the old line until the next key and draws the prompt
// itself on that key, so then nothing is redrawn (a second prompt would show twice).
void print_above_prompt(const std::string& line) {
  std::fputs("\r\033[K", stdout);
  std::fputs(line.c_str(), stdout);
  std::fputs("\n", stdout);
  std::fflush(stdout);
  if (g_session.typing) rl_forced_update_display();
}

// libedit's key reader. Ctrl-D ends the session: libedit's callback mode reports it only on
// the very first line, so it is caught here and turned into Enter, whose line is dropped.
int read_key(FILE* /*stream*/) {
  constexpr unsigned char kCtrlD = 0x04;
  unsigned char key = 0;
  for (;;) {
    const ssize_t n = ::read(STDIN_FILENO, &key, 1);
    if (n == 1) break;
    if (n < 0 && errno == EINTR) continue;
    g_session.done = true;  // the terminal went away
    return EOF;
  }
  if (key == kCtrlD) {
    g_session.ending = true;
    return '\r';
  }
  return key;
}

void on_input_line(char* raw) {
  if (raw == nullptr) {  // end of input
    g_session.done = true;
    return;
  }
  g_session.typing = false;
  g_session.line_done = true;
  const std::string line(raw);
  std::free(raw);
  if (g_session.ending) {
    g_session.done = true;
    return;
  }  // NOLINT(cppcoreguidelines-no-malloc): libedit allocates with malloc
  if (!expects_reply(line)) return;
  add_history(line.c_str());
  const Tokens tokens = tokenise(line);
  g_session.quitting = tokens.ok() && tokens.words.size() == 1 && tokens.words[0] == "quit";
  if (!g_session.connection->send_line(line)) {
    g_session.lost = true;
    g_session.done = true;
  }
}

void drain_server() {
  if (!g_session.connection->read_available()) {
    g_session.lost = !g_session.quitting;
    g_session.done = true;
  }
  while (auto line = g_session.connection->pop_line()) print_above_prompt(*line);
}

}  // namespace

int run_interactive_mode(ClientConnection& connection) {
  g_session = Interactive{&connection};
  rl_getc_function = read_key;  // before any libedit call: the first one initialises libedit
  rl_attempted_completion_function = complete_word;
  load_completion(connection);
  const std::string history = history_path();
  using_history();
  stifle_history(kHistoryLines);
  if (!history.empty()) read_history(history.c_str());
  rl_callback_handler_install(kPrompt, on_input_line);
  while (!g_session.done) {
    std::array<pollfd, 2> fds{{{STDIN_FILENO, POLLIN, 0}, {connection.fd(), POLLIN, 0}}};
    if (::poll(fds.data(), fds.size(), -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    if ((fds[1].revents & (POLLIN | POLLHUP | POLLERR)) != 0) drain_server();
    if (!g_session.done && (fds[0].revents & (POLLIN | POLLHUP)) != 0) {
      g_session.typing = true;
      rl_callback_read_char();
      // libedit restores the cooked terminal after each line and re-raws it only on the next
      // key; until then the kernel would echo and line-buffer (and eat Ctrl-D). Re-raw now.
      if (std::exchange(g_session.line_done, false)) rl_prep_terminal(1);
    }
  }
  rl_callback_handler_remove();
  rl_deprep_terminal();
  std::fputs("\n", stdout);
  if (!history.empty()) write_history(history.c_str());
  if (g_session.lost) {
    std::fputs("\rrac-console: the server closed the connection\n", stderr);
    return kConnectionLost;
  }
  return kAllOk;
}

}  // namespace rac::console::tool
