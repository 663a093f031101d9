# fba_core: the face (and, later, the body). No file formats, no printing.
# Subfolders are layers; each includes only the ones before it:
#   standard -> face -> muscles -> rig -> mapping -> eval  (body uses standard and face)
# One concept per .h/.cpp pair; add yours to its layer's list.
add_library(fba_core
  # standard/: the tables and units of ISO/IEC 14496-2 (FAPs, BAPs, FPs, FAPU), FAP state
  standard/status.cpp
  standard/feature_points.cpp
  standard/fap_table.cpp
  standard/bap_table.cpp
  standard/fapu.cpp
  standard/fap_state.cpp
  standard/high_level_faps.cpp
  # face/: a face mesh and its feature points: topology, checks, regions, FP placement, mouth cut, fold geometry
  face/face.cpp
  face/mesh_topology.cpp
  face/face_check.cpp
  face/face_regions.cpp
  face/fp_placement.cpp
  face/mouth_cut.cpp
  face/triangle_fold.cpp
  # muscles/: Waters' muscles from the feature points: table, linear and sphincter fields, zones
  muscles/muscle_table.cpp
  muscles/linear_muscle.cpp
  muscles/sphincter_muscle.cpp
  muscles/brow_zone.cpp
  muscles/eyelid_closure.cpp
  muscles/skin_plane.cpp
  muscles/influence_zone.cpp
  # rig/: the animatable representation: fields + joints, jaw, skin bindings, fold test, fold limiter
  rig/rig.cpp
  rig/jaw.cpp
  rig/skin_binding.cpp
  rig/fold_test.cpp
  rig/fold_limiter.cpp
  # mapping/: FAPs -> rig: building and calibrating the rig, joint solve, per-frame animate
  mapping/build_rig.cpp
  mapping/fap_mapping.cpp
  mapping/fap_joint_solve.cpp
  mapping/animate.cpp
  # eval/: checks a user runs on a face: FAP fidelity, per-frame sanity
  eval/fap_fidelity.cpp
  eval/frame_check.cpp
  # body/: BAPs on an H-Anim skeleton: joint table, BAP semantics, body, body rig
  body/hanim.cpp
  body/bap_semantics.cpp
  body/body.cpp
  body/body_rig.cpp
  body/body_head.cpp
  body/body_face_rig.cpp
  body/body_eval.cpp
)
add_library(fba::core ALIAS fba_core)
set_target_properties(fba_core PROPERTIES EXPORT_NAME core)
target_include_directories(fba_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/fba>)
target_link_libraries(fba_core PUBLIC glm::glm PRIVATE fba_warnings)
