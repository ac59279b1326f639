# Tests of the simulated cell (io/sim).
rac_add_gtest(rac_test_sim
  SOURCES test_contact_model.cpp test_puma_motion.cpp test_sensor_physics.cpp
  LIBS rac_sim LABELS unit)
