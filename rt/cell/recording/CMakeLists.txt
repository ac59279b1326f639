# rt/cell/recording: the sampler stream's recorder, its file, and the replay check (part of rac_cell).
target_sources(rac_cell PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/recording_file.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/recorder.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/replay_check.cpp
)
