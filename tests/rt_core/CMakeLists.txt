rac_add_gtest(rac_test_rt_core
  SOURCES test_latency_histogram.cpp test_deadline_monitor.cpp test_periodic_loop.cpp
          test_shared_memory.cpp test_realtime_thread.cpp test_thread_placement.cpp
  LIBS rac_rt_core LABELS unit)
rac_add_gtest(rac_test_rt_core_concurrency
  SOURCES test_spsc_channel.cpp test_mailbox.cpp test_sim_clock.cpp test_rt_no_alloc.cpp
  LIBS rac_rt_core LABELS "unit;concurrency")
rac_add_gtest(rac_test_child_process
  SOURCES test_child_process.cpp
  LIBS rac_rt_core LABELS unit)
