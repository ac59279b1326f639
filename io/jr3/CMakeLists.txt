# rac_io_jr3: the JR3 data area as the host sees it (memory map, reader, the two mappings, the
# transform links the reader writes) and the wrench CSV format recordings use. Product code.
add_library(rac_io_jr3 STATIC
  data_area.cpp
  transform.cpp
  reader.cpp
  mapping.cpp
  csv_replay.cpp
)
target_include_directories(rac_io_jr3 PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rac_io_jr3 PUBLIC rac_rt_core Eigen3::Eigen PRIVATE rac_warnings)

# rac_jr3sim: the DSP emulator (filters, sensor faults, commands, scripts), simulator only:
# jr3sim, cellsim (through rac_sim), rac-latency's emulated card, tests and benchmarks. No
# product target links it (tests/product checks what a build of the product compiles).
add_library(rac_jr3sim STATIC
  filter_chain.cpp
  sensor_faults.cpp
  dsp_emulator.cpp
  dsp_commands.cpp
  dsp_script.cpp
)
target_link_libraries(rac_jr3sim PUBLIC rac_io_jr3 PRIVATE rac_warnings)

add_executable(jr3sim jr3sim_main.cpp)
target_link_libraries(jr3sim PRIVATE rac_jr3sim CLI11::CLI11 rac_warnings)
