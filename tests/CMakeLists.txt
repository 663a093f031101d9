# Tests: GoogleTest through CTest. Tests that need ../shared skip cleanly when
# it is absent (see tests/support/shared_data.h). Each concept has its own test file;
# add yours with fba_add_test(NAME file.cpp ...).
find_package(GTest REQUIRED)
include(GoogleTest)

set(FBA_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "The shared reference data folder")

# Test and benchmark support (face variants, interior check, evaluation faces, sample body,
# recognition harness, shared-data and CLI helpers): not installed.
add_library(fba_test_support STATIC
  support/face_variants.cpp
  support/interior_check.cpp
  support/eval_faces.cpp
  support/sample_body.cpp
  support/muscle_recognition.cpp
  support/muscle_share.cpp
)
target_link_libraries(fba_test_support PUBLIC fba_player fba_codec fba_core PRIVATE fba_warnings)
target_include_directories(fba_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(fba_test_support PUBLIC
  FBA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  FBA_SHARED_DIR="${FBA_SHARED_DIR}")

function(fba_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE fba_test_support fba_player fba_codec fba_core fba_warnings GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    FBA_BINARY_DIR="${PROJECT_BINARY_DIR}"
    FBAPLAYER_PATH="$<TARGET_FILE:fbaplayer>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

fba_add_test(test_tables test_tables.cpp)
fba_add_test(test_fap_text test_fap_text.cpp)
fba_add_test(test_cli_text test_cli_text.cpp)
fba_add_test(test_playback test_playback.cpp)
fba_add_test(test_conform test_conform.cpp)
fba_add_test(test_fap_state test_fap_state.cpp)
fba_add_test(test_high_level_faps test_high_level_faps.cpp)
fba_add_test(test_face_variants test_face_variants.cpp)
fba_add_test(test_muscle_recognition test_muscle_recognition.cpp)
fba_add_test(test_fap_fidelity test_fap_fidelity.cpp)
fba_add_test(test_muscle_drive test_muscle_drive.cpp)
fba_add_test(test_variant_drive test_variant_drive.cpp)
fba_add_test(test_deformer_ladder test_deformer_ladder.cpp)
fba_add_test(test_real_streams test_real_streams.cpp)
fba_add_test(test_interior test_interior.cpp)
fba_add_test(test_png test_png.cpp)
fba_add_test(test_rasterizer test_rasterizer.cpp)
fba_add_test(test_contact_sheet test_contact_sheet.cpp)
fba_add_test(test_render_golden test_render_golden.cpp)
add_dependencies(test_render_golden fbaplayer)
fba_add_test(test_mesh_topology test_mesh_topology.cpp)
fba_add_test(test_face_io test_face_io.cpp)
fba_add_test(test_fp_placement test_fp_placement.cpp)
fba_add_test(test_sample_faces test_sample_faces.cpp)
fba_add_test(test_rig test_rig.cpp)
fba_add_test(test_muscles test_muscles.cpp)
fba_add_test(test_brow_zone test_brow_zone.cpp)
fba_add_test(test_jaw test_jaw.cpp)
fba_add_test(test_mouth_cut test_mouth_cut.cpp)
fba_add_test(test_fap_mapping test_fap_mapping.cpp)
fba_add_test(test_fap_joint test_fap_joint.cpp)
fba_add_test(test_fold_limiter test_fold_limiter.cpp)
fba_add_test(test_fba_conformance test_fba_conformance.cpp)
fba_add_test(test_fba_encoder test_fba_encoder.cpp)
fba_add_test(test_bit_io test_bit_io.cpp)
fba_add_test(test_arith test_arith.cpp)
fba_add_test(test_gltf_export test_gltf_export.cpp)
target_link_libraries(test_gltf_export PRIVATE TinyGLTF::TinyGLTF)
add_dependencies(test_gltf_export fbaplayer)
fba_add_test(test_gltf_threejs test_gltf_threejs.cpp)
fba_add_test(test_fba_decoder test_fba_decoder.cpp)
fba_add_test(test_fba_coverage test_fba_coverage.cpp fba_coverage_streams.cpp)
fba_add_test(test_cli_fba test_cli_fba.cpp)
fba_add_test(test_symmetry test_symmetry.cpp)
fba_add_test(test_fba_independent test_fba_independent.cpp independent_fba_decoder.cpp)
# `fbaplayer play` needs an X server: one ctest entry runs the whole binary
# under xvfb-run (Debian xvfb; depth 24 so that xwd captures true colour).
add_executable(test_play test_play.cpp)
target_link_libraries(test_play PRIVATE fba_test_support fba_player fba_codec fba_core fba_warnings GTest::gtest GTest::gtest_main)
target_include_directories(test_play PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(test_play PRIVATE FBA_BINARY_DIR="${PROJECT_BINARY_DIR}" FBAPLAYER_PATH="$<TARGET_FILE:fbaplayer>")
add_dependencies(test_play fbaplayer)
add_test(NAME test_play COMMAND xvfb-run -a -s "-screen 0 1280x1024x24" $<TARGET_FILE:test_play>)
set_tests_properties(test_play PROPERTIES TIMEOUT 600)
fba_add_test(test_cli_batch test_cli_batch.cpp)
add_dependencies(test_cli_batch fbaplayer)
# The folders depend on each other one way (README "Layout"), no include cycles.
add_test(NAME check_layers COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/check_layers.py ${PROJECT_SOURCE_DIR})
# The batch front ends (scripts/batch/) over the real corpus: GNU parallel killed and
# resumed, and a Slurm array on a single-node cluster the test starts and stops.
# Each keeps two cores busy for a minute or so; 77 = no ../shared (skip).
foreach(engine parallel slurm)
  add_test(NAME batch_${engine}
           COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/batch/test_batch_${engine}.py $<TARGET_FILE:fbaplayer>
                   ${FBA_SHARED_DIR} ${CMAKE_CURRENT_BINARY_DIR}/batch_${engine})
  set_tests_properties(batch_${engine} PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77 PROCESSORS 2)
endforeach()
add_executable(make_fba_coverage make_fba_coverage.cpp fba_coverage_streams.cpp)
target_link_libraries(make_fba_coverage PRIVATE fba_codec fba_core fba_warnings)
target_include_directories(make_fba_coverage PRIVATE ${PROJECT_SOURCE_DIR})

if(FBA_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(FBA_FUZZ)
  add_subdirectory(fuzz)
endif()

# find_package(fba) from an installed tree, by a separate tiny project.
set(FBA_CONSUMER_ARGS "")
if(FBA_SANITIZE)  # the installed static libraries need the sanitizer runtimes at link time
  set(FBA_CONSUMER_ARGS "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined")
endif()
add_test(NAME install_consumer COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer/run.sh ${PROJECT_BINARY_DIR} ${FBA_CONSUMER_ARGS})
set_tests_properties(install_consumer PROPERTIES TIMEOUT 300 PASS_REGULAR_EXPRESSION "open_jaw=512")
fba_add_test(test_gltf_blender test_gltf_blender.cpp)
add_dependencies(test_gltf_blender fbaplayer)
fba_add_test(test_gltf_html test_gltf_html.cpp)
add_dependencies(test_gltf_html fbaplayer)
fba_add_test(test_body test_body.cpp)
fba_add_test(test_body_streams test_body_streams.cpp)
fba_add_test(test_body_bvh test_body_bvh.cpp)
fba_add_test(test_body_blender test_body_blender.cpp)
fba_add_test(test_body_cli test_body_cli.cpp)
fba_add_test(test_body_gltf test_body_gltf.cpp)
fba_add_test(test_body_face test_body_face.cpp)
add_dependencies(test_body_cli fbaplayer)
add_dependencies(test_body_blender fbaplayer)
fba_add_test(test_bap_dialect test_bap_dialect.cpp)
fba_add_test(test_bap_dialect_cli test_bap_dialect_cli.cpp)
add_dependencies(test_bap_dialect_cli fbaplayer)
