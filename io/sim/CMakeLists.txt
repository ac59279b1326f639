# rac_sim: the simulated cell's physics (quasi-static peg-in-hole contact, the PUMA's motion
# errors, the JR3's sensor physics) and the `cellsim` process that composes them with the
# simulated VAL II controller (io/val) and the JR3 DSP emulation (io/jr3).
add_library(rac_sim STATIC
  section.cpp
  parts.cpp
  contact_model.cpp
  puma_motion.cpp
  sensor_physics.cpp
  cell_config.cpp
  simulated_cell.cpp
  dsp_fault_injector.cpp
)
target_include_directories(rac_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(rac_sim PRIVATE RAC_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
# Only the build tree's executables may fall back to the source tree's config (cli/install_paths.hpp).
set_property(SOURCE parts.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             RAC_BUILD_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
target_link_libraries(rac_sim PUBLIC rac_rt_core rac_config rac_valsim rac_jr3sim Eigen3::Eigen
                      tomlplusplus::tomlplusplus
                      PRIVATE rac_warnings)

# The PKB teaching procedure (needs the NNC's knowledge-base format).
add_library(rac_sim_teach STATIC teach_command.cpp)
target_link_libraries(rac_sim_teach PUBLIC rac_sim rac_nnc PRIVATE rac_warnings)

add_executable(cellsim cellsim_main.cpp probe_command.cpp cell_process.cpp)
target_link_libraries(cellsim PRIVATE rac_sim rac_sim_teach CLI11::CLI11 rac_warnings)
