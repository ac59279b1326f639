# rt/cell/sampler: the 8 kHz JR3 sampler and the NNC's steady-state capture (part of rac_cell).
target_sources(rac_cell PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/sampler_config.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/sampler.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/sample_flags.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/steady_state_capture.cpp
)
