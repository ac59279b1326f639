rac_add_gtest(rac_test_cell_units
  SOURCES test_safety.cpp test_inject_spec.cpp test_campaign_plan.cpp test_campaign_report.cpp
          test_rac_config.cpp
  LIBS rac_cell LABELS unit)
