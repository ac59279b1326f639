# io/console: the operator console's line protocol, command registry, server (Boost.Asio on
# its own non-RT thread) and the rac-console client.
add_library(rac_io_console STATIC
  client_connection.cpp
  command_completion.cpp
  command_registry.cpp
  console_error.cpp
  console_server.cpp
  help_reply.cpp
  job_runner.cpp
  line_framer.cpp
  line_protocol.cpp
  server_core.cpp
  session.cpp
  socket_path.cpp
  unix_socket_file.cpp
)
target_include_directories(rac_io_console PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rac_io_console PUBLIC rac_rt_core Boost::boost PRIVATE spdlog::spdlog rac_warnings)

# rac-console, the operator's client (libedit line editing when stdin is a terminal).
add_executable(rac-console
  rac_console/main.cpp
  rac_console/interactive_mode.cpp
  rac_console/pipe_mode.cpp
)
target_link_libraries(rac-console PRIVATE rac_io_console CLI11::CLI11 PkgConfig::LIBEDIT rac_warnings)
