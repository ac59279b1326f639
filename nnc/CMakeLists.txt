# rac_nnc: the learning domain (Fuzzy ART/ARTMAP, ART-1, F/T scaling, primitive motions,
# knowledge base and its files, pattern-motion selection, the per-insertion controller).
# No threads, no device I/O. Links rac_rt_core only for the Clock interface.
add_library(rac_nnc STATIC
  art1.cpp
  controller.cpp
  csv_reader.cpp
  derived_pkb.cpp
  ft_scaling.cpp
  fuzzy_art.cpp
  fuzzy_artmap.cpp
  input_check.cpp
  kb_file.cpp
  knowledge_base.cpp
  learning_profile.cpp
  learning_state.cpp
  motion.cpp
  motion_network.cpp
  selection.cpp
  slope_encoder.cpp
  text_fields.cpp
)
target_include_directories(rac_nnc PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/rac>)
target_link_libraries(rac_nnc PUBLIC Eigen3::Eigen rac_rt_core PRIVATE rac_warnings)


add_subdirectory(tools)
