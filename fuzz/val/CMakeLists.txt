# rac-fuzz-alter-frames: the ALTER frame decoder and message parser (scripts/fuzz runs it).
# The codec sources are compiled into the fuzzer itself so they get coverage instrumentation.
set(val_dir ${PROJECT_SOURCE_DIR}/io/val)
rac_add_fuzzer(alter-frames
  SOURCES fuzz_alter_frames.cpp ${val_dir}/alter_messages.cpp ${val_dir}/frame_codec.cpp)
target_include_directories(rac-fuzz-alter-frames PRIVATE ${PROJECT_SOURCE_DIR})
