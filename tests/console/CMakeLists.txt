# Console suites: the protocol pieces on their own (unit), and the server with real sockets and
# the real rac-console process (integration).
add_library(rac_test_console_fixture STATIC console_fixture.cpp)
target_link_libraries(rac_test_console_fixture PUBLIC rac_io_console rac_test_support PRIVATE rac_warnings)

rac_add_gtest(rac_test_console_protocol
  SOURCES test_line_protocol.cpp test_line_framer.cpp test_command_registry.cpp test_job_runner.cpp
          test_command_completion.cpp
  LIBS rac_test_console_fixture LABELS "unit;concurrency")

rac_add_gtest(rac_test_console_server
  SOURCES test_console_server.cpp test_console_slow_clients.cpp test_console_socket_file.cpp
          test_console_tcp.cpp test_console_reserved_path.cpp
  LIBS rac_test_console_fixture LABELS integration)

rac_add_gtest(rac_test_rac_console
  SOURCES test_rac_console.cpp test_rac_console_interactive.cpp
  LIBS rac_test_console_fixture LABELS integration)
add_dependencies(rac_test_rac_console rac-console)
