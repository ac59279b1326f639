# Benchmarks of the simulated cell's physics.
rac_add_bench(rac-bench-sim SOURCES bench_contact.cpp LIBS rac_sim)
target_compile_definitions(rac-bench-sim PRIVATE RAC_BENCH_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
