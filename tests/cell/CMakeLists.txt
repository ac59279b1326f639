# The units of rt/cell, one test file per unit, in the folder of the unit it tests.
rac_add_gtest(rac_test_cell_units
  SOURCES campaign/test_campaign_plan.cpp campaign/test_campaign_report.cpp
          campaign/test_trace_csv.cpp
          config/test_kb_paths.cpp config/test_rac_config.cpp config/test_strict_config.cpp
          faults/test_fault_scheduler.cpp faults/test_inject_spec.cpp
          faults/test_inject_spec_count.cpp
          insertion/test_insertion_step.cpp insertion/test_learning_guards.cpp
          insertion/test_oscillation_detector.cpp
          safety/test_motion_envelope.cpp safety/test_safety.cpp safety/test_safety_table.cpp
  LIBS rac_cell LABELS "unit;concurrency")
# The controller with ports the test hands it (a data area in memory, ptys nobody answers, a
# fake or the hardware's scenario port): lifecycle, refusals, guards. No processes.
rac_add_gtest(rac_test_cell_controller
  SOURCES controller/test_cell_controller.cpp controller/test_sampler_thread.cpp
  LIBS rac_cell rac_console_text rac_jr3sim LABELS "unit;concurrency" TIMEOUT 120)
# The whole pipeline (rac + cellsim as processes) on the lock-step clock.
rac_add_gtest(rac_test_cell_pipeline
  SOURCES campaign/test_campaign_e2e.cpp
  LIBS rac_rt_core nlohmann_json::nlohmann_json LABELS "integration;pipeline" TIMEOUT 600)
add_dependencies(rac_test_cell_pipeline rac cellsim)
# One test per fault kind, injected end to end into a short campaign (`fault`: scripts/test
# runs them one at a time; alter-stall runs on the real clock).
rac_add_gtest(rac_test_cell_faults
  SOURCES faults/test_campaign_faults.cpp
  LIBS rac_nnc rac_rt_core nlohmann_json::nlohmann_json LABELS "integration;fault" TIMEOUT 300)
add_dependencies(rac_test_cell_faults rac cellsim)
# Issue 14's end-to-end fault tests (VAL e-stop, motion envelope, faults that fire once,
# count streaks): `fault` label like the suite above; alter-stall ones run on the real clock.
rac_add_gtest(rac_test_cell_faults_once
  SOURCES faults/test_faults_safety_causes.cpp faults/test_faults_once.cpp
          controller/test_kb_temporaries_e2e.cpp
  LIBS rac_rt_core nlohmann_json::nlohmann_json LABELS "integration;fault" TIMEOUT 300)
add_dependencies(rac_test_cell_faults_once rac cellsim)
# The report's fault records from a controller on the simulated cell, in-process: an injected
# and a spurious sensor freeze told apart.
rac_add_gtest(rac_test_cell_fault_records
  SOURCES report/test_fault_records.cpp
  LIBS rac_cell LABELS "integration;fault;report" TIMEOUT 300)
add_dependencies(rac_test_cell_fault_records cellsim)
# The simulated clock's waits on the simulator: slow (SIGSTOP) is waited for, dead (SIGKILL)
# is named at once (issue #14); the controller and a real cellsim in the test's process.
rac_add_gtest(rac_test_cell_liveness
  SOURCES campaign/test_simulator_liveness.cpp
  LIBS rac_cell rac_console_text LABELS "integration;fault" TIMEOUT 300)
add_dependencies(rac_test_cell_liveness cellsim)
# The simulated clock under strace-held fsyncs (issue #14 item 8): ~60 s, label `slow`; skips
# with the reason when strace is missing (scripts/setup installs it) or ptrace is refused.
rac_add_gtest(rac_test_cell_sim_clock_stalls
  SOURCES campaign/test_sim_clock_stalls.cpp
  LIBS rac_rt_core nlohmann_json::nlohmann_json LABELS "integration;slow" TIMEOUT 600)
add_dependencies(rac_test_cell_sim_clock_stalls rac cellsim)
# The NNC worker thread (rt/cell/nnc_worker): its own thread and scheduling, order, errors,
# stop with work in flight, no allocation on the queue path, the lock-step slot hand-over.
rac_add_gtest(rac_test_cell_nnc_worker
  SOURCES nnc_worker/test_nnc_worker.cpp
  LIBS rac_cell LABELS "unit;concurrency")
# The NNC worker inside the controller on the simulated cell, in-process: the insertion runs
# on rac-nnc for a campaign's thread and for a console job's; the e-stop ends it meanwhile.
rac_add_gtest(rac_test_cell_nnc_worker_cell
  SOURCES nnc_worker/test_nnc_worker_cell.cpp
  LIBS rac_cell LABELS "integration" TIMEOUT 300)
add_dependencies(rac_test_cell_nnc_worker_cell cellsim)

# The tests of rt/cell/app (the rac and rac-console programs end to end), rt/cell/desk and
# rt/cell/recording, in their own folders.
add_subdirectory(app)
add_subdirectory(desk)
add_subdirectory(recording)
