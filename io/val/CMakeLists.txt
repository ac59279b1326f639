# rac_io_val: ALTER framing and messages, link timing, serial transport, supervisor terminal.
# The message layout lives in alter_messages.hpp/.cpp only (see ALTER.md).
add_library(rac_io_val STATIC
  alter_messages.cpp
  frame_codec.cpp
  link_timing.cpp
  serial_line.cpp
  supervisor_terminal.cpp
)
target_include_directories(rac_io_val PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/rac>)
target_link_libraries(rac_io_val PUBLIC rac_rt_core Boost::boost PRIVATE rac_warnings)

# rac_valsim: the simulated VAL II controller as a library (valsim's loop, and the simulated
# cell which embeds it lock-step and plugs in its own ArmModel).
add_library(rac_valsim STATIC
  sim/arm_model.cpp
  sim/fault_plan.cpp
  sim/supervisor_commands.cpp
  sim/val_simulator.cpp
  sim/valsim_process.cpp
)
target_link_libraries(rac_valsim PUBLIC rac_io_val PRIVATE rac_warnings)

add_executable(valsim sim/valsim_main.cpp)
target_link_libraries(valsim PRIVATE rac_valsim CLI11::CLI11 rac_warnings)
