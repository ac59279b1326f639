# rt/cell/nnc_worker: the NNC worker, the pinned thread that runs the insertions (rac_cell).
target_sources(rac_cell PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/nnc_worker.cpp)
