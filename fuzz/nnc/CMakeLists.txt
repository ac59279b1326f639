# NNC fuzz targets (clang, -DRAC_BUILD_FUZZ=ON): rac-fuzz-kb-loader, rac-fuzz-csv.
# The library is rebuilt here with coverage instrumentation (fuzzer-no-link) so libFuzzer
# sees the parser's branches, not just the entry point. Seed corpora: fuzz/nnc/corpus/{kb,csv}.
get_target_property(rac_nnc_sources rac_nnc SOURCES)
list(TRANSFORM rac_nnc_sources PREPEND ${PROJECT_SOURCE_DIR}/nnc/)
add_library(rac_nnc_fuzzing STATIC ${rac_nnc_sources})
target_compile_options(rac_nnc_fuzzing PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
target_include_directories(rac_nnc_fuzzing PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rac_nnc_fuzzing PUBLIC Eigen3::Eigen rac_rt_core PRIVATE rac_warnings)

rac_add_fuzzer(kb-loader SOURCES fuzz_kb_loader.cpp LIBS rac_nnc_fuzzing)
rac_add_fuzzer(csv SOURCES fuzz_csv.cpp LIBS rac_nnc_fuzzing)
