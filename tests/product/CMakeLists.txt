# The shape rules of rt/cell (issue #15, scripts/check-structure): no folder cycle, no file over
# 400 lines, no function over 60. Its own tests build a small tree for each rule and show it fail.
add_test(NAME rac_check_structure_self_test
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_check_structure.py
                 ${PROJECT_SOURCE_DIR}/scripts/check-structure)
set_tests_properties(rac_check_structure_self_test PROPERTIES LABELS "unit" TIMEOUT 120)
# The rules over the tree itself, with nothing allowed.
add_test(NAME rac_rt_cell_structure
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check-structure
                 --root ${PROJECT_SOURCE_DIR})
set_tests_properties(rac_rt_cell_structure PROPERTIES LABELS "unit" TIMEOUT 120)

# No product target compiles simulator code (issue #15): a build of the product's libraries and
# executables is asked of Ninja (`ninja -t commands`: every command that build runs, through
# every library linked), and none of its compile commands may name a source of a simulator
# target. The simulator sources come from the simulator targets themselves, so a new file added
# to one of them is covered without editing this list.
set(rac_product_targets rac_rt_core rac_config rac_io_jr3 rac_io_val rac_io_console rac_nnc
                        rac_cell rac_desk rac rac-console rac-nnc rac-stale-probe)
set(rac_simulator_targets rac_jr3sim rac_valsim rac_sim rac_sim_teach jr3sim valsim cellsim)
if(NOT CMAKE_GENERATOR MATCHES "Ninja")
  return()  # the check reads Ninja's build graph; scripts/test builds with Ninja
endif()
set(sources "")
foreach(target IN LISTS rac_simulator_targets)
  get_target_property(dir ${target} SOURCE_DIR)
  get_target_property(files ${target} SOURCES)
  foreach(file IN LISTS files)
    cmake_path(ABSOLUTE_PATH file BASE_DIRECTORY ${dir} NORMALIZE OUTPUT_VARIABLE absolute)
    string(APPEND sources "${absolute}\n")
  endforeach()
endforeach()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/simulator_sources.txt "${sources}")
add_test(NAME rac_product_compiles_no_simulator_code
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_no_simulator_code.sh ${CMAKE_MAKE_PROGRAM}
                 ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/simulator_sources.txt
                 ${rac_product_targets})
set_tests_properties(rac_product_compiles_no_simulator_code PROPERTIES LABELS "unit" TIMEOUT 120)
