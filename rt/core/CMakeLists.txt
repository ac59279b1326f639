# rac_rt_core: real-time mechanism only (threads, clocks, loops, channels, histograms,
# deadline monitor). Knows no device and no learning.
add_library(rac_rt_core STATIC
  clock.cpp
  deadline_monitor.cpp
  futex.cpp
  latency_histogram.cpp
  periodic_loop.cpp
  realtime_thread.cpp
  rt_capability.cpp
  run_delay.cpp
  thread_placement.cpp
  shared_memory.cpp
  sim_clock.cpp
  process_liveness.cpp
  process/child_process.cpp
  process/line_reader.cpp
  process/run_to_end.cpp
)
target_include_directories(rac_rt_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/rac>)
target_link_libraries(rac_rt_core PUBLIC rac_moodycamel Threads::Threads rt PRIVATE rac_warnings)

# rac_config: the one strict reader every config file goes through (rac.toml, learning
# profiles, campaigns, and the simulated cell's parts and cell.toml files). Below both rt/cell
# and io/sim so that both can use it; its own target so the real-time core does not link toml++.
add_library(rac_config STATIC config/toml_reader.cpp)
target_include_directories(rac_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rac_config PUBLIC tomlplusplus::tomlplusplus PRIVATE rac_warnings)
