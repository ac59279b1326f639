# The product from the operator's side: the `rac run` daemon (simulated cell, lock-step clock)
# driven through real rac-console invocations and raw socket sessions, and `rac compare` on
# hand-written reports.
rac_add_gtest(rac_test_app_console
  SOURCES test_console_e2e.cpp
  LIBS rac_io_console rac_nnc nlohmann_json::nlohmann_json
  LABELS "integration;pipeline" TIMEOUT 300)
add_dependencies(rac_test_app_console rac rac-console cellsim)

rac_add_gtest(rac_test_app_compare
  SOURCES test_compare_e2e.cpp
  LIBS rac_rt_core nlohmann_json::nlohmann_json
  LABELS "integration" TIMEOUT 120)
add_dependencies(rac_test_app_compare rac)

# Every tool's --version, --help, exit codes and unknown subcommands (cli/cli.hpp).
rac_add_gtest(rac_test_app_cli
  SOURCES test_cli_e2e.cpp
  LIBS rac_rt_core LABELS "integration" TIMEOUT 120)
add_dependencies(rac_test_app_cli rac rac-console rac-latency rac-nnc cellsim jr3sim valsim)

# The daemon under systemd's notify protocol (READY, WATCHDOG, STOPPING) and a safe restart.
rac_add_gtest(rac_test_app_service
  SOURCES test_service_e2e.cpp
  LIBS rac_rt_core LABELS "integration" TIMEOUT 400)
add_dependencies(rac_test_app_service rac cellsim)

# The console's one-word queries and wrench reply as pure functions (rt/cell/app/console_queries).
rac_add_gtest(rac_test_console_queries
  SOURCES test_console_queries.cpp ${PROJECT_SOURCE_DIR}/rt/cell/app/console_queries.cpp
  LIBS rac_cell rac_io_console
  LABELS unit)
