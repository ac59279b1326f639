# rac-nnc: the NNC's command-line tool.
add_executable(rac-nnc main.cpp cmd_art1.cpp cmd_fam.cpp cmd_kb.cpp cmd_slopes.cpp)
target_link_libraries(rac-nnc PRIVATE rac_nnc CLI11::CLI11 rac_warnings)
