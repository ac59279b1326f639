# rac_cell: the controller itself and the composition root (depends on everything else).
add_library(rac_cell STATIC
  doctor.cpp
  campaign/campaign_loop.cpp
  campaign/campaign_plan.cpp
  campaign/campaign_plots.cpp
  campaign/campaign_report.cpp
  campaign/campaign_runner.cpp
  campaign/campaign_summary.cpp
  report/fault_record.cpp
  campaign/cellsim_process.cpp
  campaign/report_comparison.cpp
  campaign/report_reader.cpp
  campaign/run_identity.cpp
  campaign/cellsim_links.cpp
  config/kb_paths.cpp
  campaign/trace_csv.cpp
  config/learning_profile_file.cpp
  config/rac_config.cpp
  controller/alter_motion_port.cpp
  campaign/simulated_scenario.cpp
  controller/cell_configs.cpp
  controller/cell_controller.cpp
  controller/cell_figures.cpp
  controller/cell_operator.cpp
  controller/cell_session.cpp
  controller/scenario_port.cpp
  events/drain_thread.cpp
  events/event_log.cpp
  faults/fault_scheduler.cpp
  controller/fault_records.cpp
  controller/sampler_sensor_port.cpp
  controller/sampler_thread.cpp
  controller/supervisor_contact_probe.cpp
  insertion/contact_cues.cpp
  insertion/exploration.cpp
  insertion/insertion_procedure.cpp
  insertion/insertion_report.cpp
  insertion/insertion_result.cpp
  insertion/insertion_step.cpp
  insertion/learning_guards.cpp
  insertion/motion_choice.cpp
  insertion/oscillation_detector.cpp
  faults/inject_spec.cpp
  safety/motion_envelope.cpp
  safety/safety.cpp
  safety/safety_table.cpp
)
target_include_directories(rac_cell PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rac_cell PUBLIC rac_rt_core rac_io rac_config
                                      nlohmann_json::nlohmann_json spdlog::spdlog PRIVATE rac_warnings)
if(TARGET rac_nnc)
  target_link_libraries(rac_cell PUBLIC rac_nnc)
endif()
target_compile_definitions(rac_cell PRIVATE RAC_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
# Every report names the software that wrote it (cmake/RacVersion.cmake).
set_property(SOURCE campaign/campaign_report.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             RAC_VERSION="${PROJECT_VERSION}" RAC_GIT_REVISION="${RAC_GIT_REVISION}")
# Only the build tree's executables may fall back to the source tree's config (cli/install_paths.hpp).
set_property(SOURCE config/rac_config.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             RAC_BUILD_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
# The console's text of the controller's state and parameters (`status`, `latency`, get/set):
# out of the controller, and below both its users, the console commands (app/) and the desk's
# status fields (desk/), so that neither folder includes the other's (app already includes desk).
add_library(rac_console_text STATIC console/console_params_text.cpp console/console_status_text.cpp)
target_link_libraries(rac_console_text PUBLIC rac_cell PRIVATE rac_warnings)
add_subdirectory(sampler)  # the 8 kHz JR3 sampler loop
add_subdirectory(alter)    # the 28 ms ALTER scheduler
add_subdirectory(nnc_worker)  # the NNC worker thread that runs the insertions
add_subdirectory(recording)  # the sampler stream's recorder and replay check
add_subdirectory(desk)     # rac_desk: the browser view (rac run --desk)

add_executable(rac app/rac_main.cpp app/campaign_command.cpp app/compare_command.cpp app/console_commands.cpp app/console_control.cpp app/console_kb.cpp app/console_motion.cpp app/console_queries.cpp app/plot_command.cpp app/record_commands.cpp app/replay_command.cpp app/run_command.cpp app/service_notifier.cpp)
target_link_libraries(rac PRIVATE rac_cell rac_console_text rac_desk CLI11::CLI11 PkgConfig::LIBSYSTEMD rac_warnings)

add_executable(rac-latency tools/rac_latency.cpp)
target_link_libraries(rac-latency PRIVATE rac_cell rac_jr3sim CLI11::CLI11 rac_warnings)

add_executable(rac-stale-probe tools/rac_stale_probe.cpp)
target_link_libraries(rac-stale-probe PRIVATE rac_cell CLI11::CLI11 rac_warnings)
