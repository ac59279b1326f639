# The project's own scripts as a user runs them. scripts/ablate: its refusals (an unknown rule,
# an edit that turns nothing off) and one short run whose table must name the whole profile and
# the rule turned off, each with its campaign's figures.
add_test(NAME rac_script_ablate
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_ablate.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/ablate-check)
set_tests_properties(rac_script_ablate PROPERTIES LABELS "integration" TIMEOUT 300)

# scripts/calibrate: the thesis's own Table 9.2 passes every tolerance; each kind of miss is
# named (one insertion, a group mean, the ON/OFF ratio); several reports give the per-tolerance
# table across them; bad reports and options are refused; one real campaign prints its table.
add_test(NAME rac_script_calibrate
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_calibrate.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/calibrate-check)
set_tests_properties(rac_script_calibrate PROPERTIES LABELS "integration" TIMEOUT 300)
