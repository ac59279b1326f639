# Precompiled headers (RAC_PCH, on by default). Two owners, each built once per build tree:
#   rac_test_pch     GoogleTest, Eigen, nlohmann/json and the standard headers the suites use,
#                    for every rac_add_gtest target (~3 s of each test unity TU's ~13 s at -O1);
#   rac_program_pch  CLI11, Eigen and the standard headers, for every program that parses a
#                    command line with CLI11 (1-3 s of each program's TU; most of CLI11's ~8 s
#                    is the code of its namespace-scope validators, which every TU still compiles).
# A target reuses its owner's header, so the owner is built with that target's flags: the tests'
# -O level, the tree's sanitizer options and GoogleTest's definitions for rac_test_pch, the build
# type's for rac_program_pch. GCC checks each use (-Winvalid-pch, an error under -Werror): a
# target whose flags differ fails to build instead of quietly parsing the headers again.
# ccache caches these builds only with the sloppiness scripts/lib.sh sets (see ccache(1),
# "PRECOMPILED HEADERS"). RAC_PCH=OFF, with RAC_UNITY=OFF, compiles each file with only what it
# includes itself: the way to find a missing #include.
option(RAC_PCH "Precompile the headers the tests and the programs share" ON)

set(RAC_PCH_STD_HEADERS
    <algorithm> <array> <atomic> <chrono> <cmath> <condition_variable> <cstdint> <cstdio>
    <cstdlib> <cstring> <filesystem> <fstream> <functional> <iostream> <limits> <map> <memory>
    <mutex> <optional> <set> <sstream> <stdexcept> <string> <string_view> <thread> <vector>)

# rac_pch_owner(NAME OPTIONS opt... LIBS lib... HEADERS h...): an object library whose only job
# is to build the precompiled header NAME's users reuse.
function(rac_pch_owner name)
  cmake_parse_arguments(P "" "" "OPTIONS;LIBS;HEADERS" ${ARGN})
  set(source ${CMAKE_CURRENT_BINARY_DIR}/${name}.cpp)
  file(WRITE ${source} "// owner of the ${name} precompiled header (cmake/RacPrecompiledHeaders.cmake)\n")
  add_library(${name} OBJECT ${source})
  target_compile_options(${name} PRIVATE ${P_OPTIONS})
  target_link_libraries(${name} PRIVATE ${P_LIBS} rac_warnings)
  set_target_properties(${name} PROPERTIES UNITY_BUILD OFF)
  target_precompile_headers(${name} PRIVATE ${P_HEADERS})
endfunction()

# The tests' owner; called by tests/CMakeLists.txt once RAC_TEST_OPTIMIZATION is known.
function(rac_add_test_pch)
  if(RAC_PCH)
    rac_pch_owner(rac_test_pch OPTIONS ${RAC_TEST_OPTIMIZATION}
                  LIBS GTest::gtest Eigen3::Eigen nlohmann_json::nlohmann_json
                  HEADERS <gtest/gtest.h> <Eigen/Core> <nlohmann/json.hpp> ${RAC_PCH_STD_HEADERS})
  endif()
endfunction()

# rac_reuse_pch(TARGET OWNER): TARGET's sources (and unity files) start with OWNER's header.
function(rac_reuse_pch target owner)
  if(RAC_PCH)
    target_precompile_headers(${target} REUSE_FROM ${owner})
  endif()
endfunction()

# rac_executables(OUT DIR): every executable target defined in DIR or below it.
function(rac_executables out dir)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  set(found "")
  foreach(t IN LISTS targets)
    get_target_property(type ${t} TYPE)
    if(type STREQUAL "EXECUTABLE")
      list(APPEND found ${t})
    endif()
  endforeach()
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(sub IN LISTS subdirs)
    rac_executables(below ${sub})
    list(APPEND found ${below})
  endforeach()
  set(${out} ${found} PARENT_SCOPE)
endfunction()

# rac_add_program_pch(): the programs' owner, reused by every executable of the project that
# links CLI11 (the tests have their own; a program without CLI11 gains nothing from it). Called
# at the end of the top-level CMakeLists.txt, when every target exists.
function(rac_add_program_pch)
  if(NOT RAC_PCH)
    return()
  endif()
  rac_pch_owner(rac_program_pch LIBS CLI11::CLI11 Eigen3::Eigen
                HEADERS <CLI/CLI.hpp> <Eigen/Core> ${RAC_PCH_STD_HEADERS})
  rac_executables(programs ${PROJECT_SOURCE_DIR})
  foreach(program IN LISTS programs)
    get_target_property(libs ${program} LINK_LIBRARIES)
    if("CLI11::CLI11" IN_LIST libs)
      rac_reuse_pch(${program} rac_program_pch)
    endif()
  endforeach()
endfunction()
