# NNC micro-benchmarks: predict/train_one at 12, 100, 1000 categories; 100-pair retrain.
rac_add_bench(rac-bench-nnc SOURCES bench_fuzzy_artmap.cpp LIBS rac_nnc)
