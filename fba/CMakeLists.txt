# fba_core: the face. Tables, FAPU, face model, muscles, jaw, rig, FAP -> rig.
# No file formats, no printing. One concept per .h/.cpp pair; add yours here.
add_library(fba_core
  status.cpp
  feature_points.cpp
  fap_table.cpp
  bap_table.cpp
  fapu.cpp
  face.cpp
  mesh_topology.cpp
  face_check.cpp
  fp_placement.cpp
  fap_state.cpp
  high_level_faps.cpp
  face_variants.cpp
  fap_fidelity.cpp
  frame_check.cpp
  muscle_table.cpp
  linear_muscle.cpp
  sphincter_muscle.cpp
  influence_zone.cpp
  jaw.cpp
  mouth_cut.cpp
  skin_binding.cpp
  rig.cpp
  fap_mapping.cpp
  fap_joint_solve.cpp
  animate.cpp
  fold_limiter.cpp
  interior_check.cpp
)
add_library(fba::core ALIAS fba_core)
set_target_properties(fba_core PROPERTIES EXPORT_NAME core)
target_include_directories(fba_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/fba>)
target_link_libraries(fba_core PUBLIC glm::glm PRIVATE fba_warnings)
