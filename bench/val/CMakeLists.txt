# VAL II link benchmarks: codec cost, and host turnaround against valsim as its own process.
rac_add_bench(rac-bench-alter-codec SOURCES bench_alter_codec.cpp LIBS rac_io_val)
rac_add_bench(rac-bench-alter-turnaround SOURCES bench_alter_turnaround.cpp LIBS rac_cell rac_valsim CLI11::CLI11)
add_dependencies(rac-bench-alter-turnaround valsim)
