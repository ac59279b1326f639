# JR3 benchmarks: sampler per-cycle cost and DSP emulation cost per sample.
rac_add_bench(rac-bench-jr3
  SOURCES bench_jr3.cpp
          ${PROJECT_SOURCE_DIR}/rt/cell/sampler/sampler_config.cpp
          ${PROJECT_SOURCE_DIR}/rt/cell/sampler/sampler.cpp
  LIBS rac_jr3sim)
