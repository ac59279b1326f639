# Project-wide compile flags: warnings are errors, sanitizers on request, asserts on request.
add_library(rac_warnings INTERFACE)
target_compile_options(rac_warnings INTERFACE -Wall -Wextra -Wpedantic -Werror)

if(RAC_KEEP_ASSERTS)
  # Release with asserts: drop the NDEBUG that CMake adds to the Release flags.
  foreach(flags CMAKE_CXX_FLAGS_RELEASE CMAKE_CXX_FLAGS_RELWITHDEBINFO)
    string(REPLACE "-DNDEBUG" "" ${flags} "${${flags}}")
  endforeach()
endif()

# GCC 12's flow warnings misfire on sanitizer-instrumented code (in fmt, libstdc++ strings);
# in those builds they stay warnings, not errors. The plain build keeps them as errors. (Clang
# has neither the misfires nor some of these options.)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set(RAC_SANITIZER_NOISE -Wno-error=array-bounds -Wno-error=stringop-overflow
                          -Wno-error=restrict -Wno-error=maybe-uninitialized
                          -Wno-error=null-dereference)
  set(RAC_TSAN_NOISE -Wno-error=tsan)
else()
  set(RAC_SANITIZER_NOISE "")
  set(RAC_TSAN_NOISE "")
endif()
if(RAC_SANITIZE STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
                      ${RAC_SANITIZER_NOISE})
  add_link_options(-fsanitize=address,undefined)
  add_compile_definitions(RAC_SANITIZED=1 RAC_UBSAN=1)
elseif(RAC_SANITIZE STREQUAL "thread")
  # GCC cannot instrument atomic_thread_fence; moodycamel's queues use fences and, under GCC,
  # mark those functions no_sanitize("thread") themselves. Keep the warning, not the error.
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer ${RAC_TSAN_NOISE} ${RAC_SANITIZER_NOISE})
  add_link_options(-fsanitize=thread)
  add_compile_definitions(RAC_SANITIZED=1 RAC_TSAN=1)
elseif(NOT RAC_SANITIZE STREQUAL "")
  message(FATAL_ERROR "RAC_SANITIZE must be '', 'address' or 'thread', not '${RAC_SANITIZE}'")
endif()
