# GoogleTest suites, one folder per layer. Labels: `unit`, `concurrency` (also built and run
# under ThreadSanitizer), `integration` (real processes over ptys and shared memory), `fault`.
add_library(rac_test_support STATIC support/alloc_counter.cpp support/temp_dir.cpp)
target_include_directories(rac_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rac_test_support PUBLIC GTest::gtest PRIVATE rac_warnings)

# rac_add_gtest(NAME SOURCES a.cpp... LIBS lib... LABELS unit|concurrency|integration|fault)
function(rac_add_gtest name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} rac_test_support GTest::gtest_main rac_warnings)
  gtest_discover_tests(${name}
    DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS "${T_LABELS}" TIMEOUT ${T_TIMEOUT}
               ENVIRONMENT "RAC_BIN_DIR=${CMAKE_BINARY_DIR}/bin;RAC_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

add_subdirectory(rt_core)
foreach(layer nnc jr3 val sim cell console)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()
