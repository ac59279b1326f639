# NNC tests: hand-checkable equations, properties on random data, files, the controller and
# the rac-nnc tool (run as a real process).
rac_add_gtest(rac_test_nnc
  SOURCES test_fuzzy_art.cpp test_fuzzy_artmap.cpp test_art1.cpp test_properties.cpp
          test_selection.cpp test_motion_scaling.cpp test_kb_file.cpp
          test_controller.cpp test_csv_slopes.cpp test_config_kb.cpp test_kb_hostile_files.cpp
  LIBS rac_nnc LABELS unit)
rac_add_gtest(rac_test_nnc_tool
  SOURCES test_tool.cpp
  LIBS rac_nnc LABELS integration)
add_dependencies(rac_test_nnc_tool rac-nnc)
