# GoogleTest suites, one folder per layer. Labels: `unit`, `concurrency` (also built and run
# under ThreadSanitizer), `integration` (real processes over ptys and shared memory), `fault`.
# TempDir checks every report.json a test leaves in it (support/report_check.hpp) with
# tests/report/check_reports.py: python3 with python3-jsonschema (scripts/setup installs it).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_library(rac_test_support STATIC support/alloc_counter.cpp support/temp_dir.cpp
            support/report_check.cpp)
target_include_directories(rac_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rac_test_support PUBLIC GTest::gtest PRIVATE rac_warnings)
# Where tests find our executables and the source tree (RAC_BIN_DIR / RAC_SOURCE_DIR in the
# environment override these).
target_compile_definitions(rac_test_support PRIVATE
  RAC_DEFAULT_BIN_DIR="${CMAKE_BINARY_DIR}/bin" RAC_DEFAULT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  RAC_PYTHON3="${Python3_EXECUTABLE}")

# The tests' own code is compiled at RAC_TEST_OPTIMIZATION (-O1), whatever the build type: the
# product's libraries and programs they link and run keep the build's flags (-O3 in Release),
# and the suite's code is half of what a build compiles (a unity TU of tests takes ~2x as long
# at -O3 as at -O1, more under ASan).
set(RAC_TEST_OPTIMIZATION "-O1" CACHE STRING "Optimisation flag for the test programs' own code")
target_compile_options(rac_test_support PRIVATE ${RAC_TEST_OPTIMIZATION})

# The tests' precompiled header (cmake/RacPrecompiledHeaders.cmake): every rac_add_gtest
# target reuses rac_test_pch's, built with the same flags.
rac_add_test_pch()

# rac_add_gtest(NAME SOURCES a.cpp... LIBS lib... LABELS unit|concurrency|integration|fault)
function(rac_add_gtest name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_compile_options(${name} PRIVATE ${RAC_TEST_OPTIMIZATION})
  target_link_libraries(${name} PRIVATE ${T_LIBS} rac_test_support GTest::gtest_main rac_warnings)
  rac_reuse_pch(${name} rac_test_pch)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_LIST ${name}_TESTS
                       PROPERTIES TIMEOUT ${T_TIMEOUT})
  # gtest_discover_tests splits a label list into separate arguments, so labels are set by a
  # file ctest includes after the discovered tests (it sees their list in ${name}_TESTS).
  set(labels_file "${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake")
  file(WRITE ${labels_file}
       "foreach(t IN LISTS ${name}_TESTS)\n"
       "  set_tests_properties(\"\${t}\" PROPERTIES LABELS \"${T_LABELS}\")\n"
       "endforeach()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${labels_file})
  if("concurrency" IN_LIST T_LABELS)
    set_property(GLOBAL APPEND PROPERTY RAC_CONCURRENCY_TARGETS ${name})
  endif()
endfunction()

add_subdirectory(rt_core)
foreach(layer nnc jr3 val sim cell console)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()
add_subdirectory(report)   # report.json against docs/report.schema.json, strict CSV traces, rac plot
add_subdirectory(install)  # the Debian package, DESTDIR install, find_package(rac)
add_subdirectory(product)  # no product target compiles simulator code
add_subdirectory(scripts)  # the project's scripts as a user runs them (scripts/ablate)

# The test programs labelled `concurrency`, one per line: what scripts/test builds in the
# ThreadSanitizer tree (so a new concurrency suite is run under TSan without a second list).
get_property(concurrency_targets GLOBAL PROPERTY RAC_CONCURRENCY_TARGETS)
list(JOIN concurrency_targets "\n" concurrency_lines)
file(WRITE ${CMAKE_BINARY_DIR}/concurrency-targets.txt "${concurrency_lines}\n")
