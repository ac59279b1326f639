# rac_io_jr3: the JR3 data area (memory map, reader, the two mappings) and the DSP emulation.
add_library(rac_io_jr3 STATIC
  data_area.cpp
  filter_chain.cpp
  transform.cpp
  sensor_faults.cpp
  dsp_emulator.cpp
  dsp_commands.cpp
  reader.cpp
  mapping.cpp
  csv_replay.cpp
  dsp_script.cpp
)
target_include_directories(rac_io_jr3 PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rac_io_jr3 PUBLIC rac_rt_core Eigen3::Eigen PRIVATE rac_warnings)

add_executable(jr3sim jr3sim_main.cpp)
target_link_libraries(jr3sim PRIVATE rac_io_jr3 CLI11::CLI11 rac_warnings)
