# Google Benchmark programs (they print figures; no pass/fail timing in unit tests).
# rac_add_bench(NAME SOURCES ... LIBS ...)
function(rac_add_bench name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE ${B_LIBS} benchmark::benchmark rac_warnings)
endfunction()

rac_add_bench(rac-bench-channels SOURCES rt_core/bench_channels.cpp LIBS rac_rt_core)
foreach(area nnc jr3 val sim cell desk)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
