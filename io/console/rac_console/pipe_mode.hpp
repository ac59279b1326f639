#pragma once
// rac-console's pipe mode: send each line of `input` that expects a reply, wait for its reply,
// print replies and any EVENT lines to `output`. Exit status: kAllOk when every reply was OK
// and every job waited for (wait_topic) ended "done"; kSomeErr when a reply was ERR or a job
// waited for ended "failed" or "cancelled"; kConnectionLost when the server closed the
// connection before answering (a "quit" is not a loss).
#include <istream>
#include <ostream>
#include <string>

#include "io/console/client_connection.hpp"

namespace rac::console::tool {

enum ExitStatus : int { kAllOk = 0, kSomeErr = 1, kUsageOrConnect = 2, kConnectionLost = 3 };

struct PipeOptions {
  /// Subscribe to this topic first (silently), and after the last command keep printing
  /// events until every job of this topic the commands started or queued ("OK started
  /// campaign", "OK queued insert ...") has ended (its "EVENT <topic> done|failed|cancelled"
  /// line), or one such event when none was started (waiting for another client's job).
  /// Events that already came between the replies count. When a command was refused and no
  /// job of the topic started, it does not wait. Empty: don't.
  std::string wait_topic;
};

int run_pipe_mode(ClientConnection& connection, std::istream& input, std::ostream& output,
                  const PipeOptions& options);

}  // namespace rac::console::tool
