#pragma once
// rac-console's pipe mode: send each line of `input` that expects a reply, wait for its reply,
// print replies and any EVENT lines to `output`. Exit status: kAllOk when every reply was OK,
// kSomeErr when at least one was ERR, kConnectionLost when the server closed the connection
// before answering (a "quit" is not a loss).
#include <istream>
#include <ostream>
#include <string>

#include "io/console/client_connection.hpp"

namespace rac::console::tool {

enum ExitStatus : int { kAllOk = 0, kSomeErr = 1, kUsageOrConnect = 2, kConnectionLost = 3 };

struct PipeOptions {
  /// Subscribe to this topic first (silently), and after the last command keep printing
  /// events until one with this topic arrives (for long-running commands: "campaign FILE",
  /// then wait for its "campaign" event). An event of that topic that already came between
  /// the replies counts. Empty: don't.
  std::string wait_topic;
};

int run_pipe_mode(ClientConnection& connection, std::istream& input, std::ostream& output,
                  const PipeOptions& options);

}  // namespace rac::console::tool
