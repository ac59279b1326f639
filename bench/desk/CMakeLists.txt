# rac-bench-desk: the real-time loops' latency with 0 and N desk clients (issue 18).
add_executable(rac-bench-desk bench_desk_clients.cpp)
target_link_libraries(rac-bench-desk PRIVATE rac_desk rac_cell CLI11::CLI11 Boost::boost rac_warnings)
add_dependencies(rac-bench-desk cellsim)
