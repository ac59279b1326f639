# rac-fuzz-console-line: the console's line path (framer, byte check, tokeniser, registry).
# The protocol sources are compiled into the fuzzer itself so they get coverage instrumentation.
set(console_dir ${PROJECT_SOURCE_DIR}/io/console)
rac_add_fuzzer(console-line
  SOURCES fuzz_console_line.cpp
          ${console_dir}/command_registry.cpp
          ${console_dir}/console_error.cpp
          ${console_dir}/line_framer.cpp
          ${console_dir}/line_protocol.cpp)
target_include_directories(rac-fuzz-console-line PRIVATE ${PROJECT_SOURCE_DIR})
