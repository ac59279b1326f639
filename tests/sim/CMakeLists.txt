# Tests of the simulated cell (io/sim).
rac_add_gtest(rac_test_sim
  SOURCES test_contact_model.cpp test_contact_analytic.cpp test_puma_motion.cpp test_sensor_physics.cpp
          test_simulated_cell.cpp test_dsp_fault_injector.cpp test_sim_config.cpp
  LIBS rac_sim LABELS unit)
rac_add_gtest(rac_test_sim_teach
  SOURCES test_teach.cpp
  LIBS rac_sim_teach LABELS unit)
rac_add_gtest(rac_test_cellsim
  SOURCES test_cellsim_cli.cpp
  LIBS rac_sim rac_io_val rac_io_jr3 LABELS integration)
add_dependencies(rac_test_cellsim cellsim)
