# The sampler stream's recorder (rt/cell/recording): file format, drops, no allocation on the
# sampler, and a recorded simulated insertion replayed bit for bit through jr3sim.
rac_add_gtest(rac_test_recording_units
  SOURCES test_recording_file.cpp test_recorder_sampler.cpp
  LIBS rac_cell rac_jr3sim LABELS "unit;concurrency")
rac_add_gtest(rac_test_recording_replay
  SOURCES test_record_replay.cpp
  LIBS rac_cell rac_console_text LABELS integration TIMEOUT 600)
add_dependencies(rac_test_recording_replay cellsim jr3sim)
# `rac run --record`, the console's `record` group and `rac replay`, as an operator uses them.
rac_add_gtest(rac_test_recording_e2e
  SOURCES test_record_e2e.cpp
  LIBS rac_io_console LABELS integration TIMEOUT 600)
add_dependencies(rac_test_recording_e2e rac cellsim jr3sim)
