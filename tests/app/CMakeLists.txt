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
  LIBS nlohmann_json::nlohmann_json
  LABELS "integration" TIMEOUT 120)
add_dependencies(rac_test_app_compare rac)
