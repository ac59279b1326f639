# rac_io_val: ALTER framing and messages, link timing, serial transport, supervisor terminal.
# The message layout lives in alter_messages.hpp/.cpp only (see ALTER.md).
add_library(rac_io_val STATIC
  alter_messages.cpp
  frame_codec.cpp
  link_timing.cpp
  serial_line.cpp
  supervisor_terminal.cpp
)
target_include_directories(rac_io_val PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rac_io_val PUBLIC rac_rt_core Boost::boost PRIVATE rac_warnings)
