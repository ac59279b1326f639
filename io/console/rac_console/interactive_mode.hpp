#pragma once
// rac-console's interactive mode (stdin is a terminal): libedit line editing and history
// (kept in $HOME/.rac_console_history), replies and EVENT lines printed as they arrive, above
// the prompt. Ends on Ctrl-D, "quit", or when the server closes the connection.
#include "io/console/client_connection.hpp"

namespace rac::console::tool {

/// @return the process exit status: 0 after Ctrl-D or quit, 3 when the server went away.
int run_interactive_mode(ClientConnection& connection);

}  // namespace rac::console::tool
