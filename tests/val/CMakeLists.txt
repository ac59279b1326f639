# VAL II link tests: codec and messages, timing, fault plans, the ALTER scheduler one step at
# a time, the supervisor terminal, and (label `fault`) the fault-injection cases against
# valsim as its own process at the real 28 ms period.
rac_add_gtest(rac_test_val
  SOURCES test_frame_codec.cpp test_alter_messages.cpp test_link_timing.cpp test_fault_plan.cpp
          test_supervisor_terminal.cpp test_socket_cable.cpp
  LIBS rac_valsim LABELS unit)
rac_add_gtest(rac_test_alter_scheduler
  SOURCES test_alter_scheduler_step.cpp test_val_simulator_lockstep.cpp
  LIBS rac_cell rac_valsim LABELS unit)
rac_add_gtest(rac_test_val_faults
  SOURCES test_alter_faults.cpp alter_link_fixture.cpp
  LIBS rac_cell rac_valsim LABELS fault TIMEOUT 60)
add_dependencies(rac_test_val_faults valsim)
# The simulated VAL as a fair witness on the real clock (simulator lag, transport delay, host
# lateness told apart) and its patience on the simulated clock. `fault`: real deadlines, run
# one at a time.
rac_add_gtest(rac_test_val_witness
  SOURCES test_val_fair_witness.cpp
  LIBS rac_valsim LABELS fault TIMEOUT 60)
