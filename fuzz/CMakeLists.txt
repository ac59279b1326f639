# libFuzzer targets (configure with CC/CXX=clang, -DRAC_BUILD_FUZZ=ON; scripts/fuzz does).
# rac_add_fuzzer(NAME SOURCES ... LIBS ...): an executable rac-fuzz-<NAME>.
function(rac_add_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(rac-fuzz-${name} ${F_SOURCES})
  target_compile_options(rac-fuzz-${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(rac-fuzz-${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(rac-fuzz-${name} PRIVATE ${F_LIBS} rac_warnings)
endfunction()

foreach(area nnc val console)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
