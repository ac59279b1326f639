# JR3: memory map, DSP emulation, filters, reader, mappings, jr3sim, and the sampler.
rac_add_gtest(rac_test_jr3_filters
  SOURCES test_filter_chain.cpp
  LIBS rac_jr3sim LABELS unit)
add_dependencies(rac_test_jr3_filters jr3sim)

rac_add_gtest(rac_test_jr3_reader
  SOURCES test_reader_torn.cpp test_dsp_emulator.cpp
  LIBS rac_jr3sim LABELS "unit;concurrency")

# The sampler's sources are compiled in directly, so these tests need no other layer.
set(rac_jr3_sampler_sources
  ${PROJECT_SOURCE_DIR}/rt/cell/sampler/sampler_config.cpp
  ${PROJECT_SOURCE_DIR}/rt/cell/sampler/sampler.cpp
  ${PROJECT_SOURCE_DIR}/rt/cell/sampler/steady_state_capture.cpp)

rac_add_gtest(rac_test_jr3_processes
  SOURCES test_jr3sim_processes.cpp ${rac_jr3_sampler_sources}
  LIBS rac_jr3sim LABELS "integration;fault")
add_dependencies(rac_test_jr3_processes jr3sim)

rac_add_gtest(rac_test_jr3_sampler
  SOURCES test_sampler.cpp ${rac_jr3_sampler_sources}
  LIBS rac_jr3sim LABELS unit)

rac_add_gtest(rac_test_jr3_capture
  SOURCES test_capture.cpp ${rac_jr3_sampler_sources}
  LIBS rac_jr3sim LABELS "unit;concurrency")

# A real card is identified (PCI ids, channels, units word) before anything is written to it.
rac_add_gtest(rac_test_jr3_pci_card
  SOURCES test_pci_card.cpp
  LIBS rac_jr3sim LABELS unit)
