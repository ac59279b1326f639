# rt/cell/alter: the 28 ms ALTER scheduler (the original cell's slave PC), part of rac_cell.
target_sources(rac_cell PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/alter_scheduler.cpp ${CMAKE_CURRENT_SOURCE_DIR}/alter_events.cpp)
target_link_libraries(rac_cell PUBLIC rac_io_val)
