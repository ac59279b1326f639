# The report and traces as a user's tools read them: a two-insertion simulated campaign whose
# second insertion fails (a saturated fz channel), its report.json validated against
# docs/report.schema.json (python3-jsonschema), every trace loaded by Python's csv module in
# strict mode with equal field counts and the contact column filled, then `rac plot` re-plots
# the saved report in SI units. The output stays in this build folder (report-check/) so the
# plot of the failed insertion can be looked at. The failure's fault records are checked field
# by field, and the schema must reject faults as the old event-log lines.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME rac_report_schema_and_traces
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_reports.sh ${CMAKE_BINARY_DIR}/bin
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/report-check ${Python3_EXECUTABLE})
set_tests_properties(rac_report_schema_and_traces PROPERTIES LABELS "integration;report" TIMEOUT 600)
# The check TempDir runs on every report.json a test leaves (tests/support/report_check.hpp):
# it passes what to_json() writes and fails each way a report can break the schema.
rac_add_gtest(rac_test_report_check
  SOURCES test_report_check.cpp
  LIBS rac_cell nlohmann_json::nlohmann_json LABELS "unit;report")
