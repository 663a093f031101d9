# fba_player: files and pixels. Subfolders are subsystems:
#   io/ face files (glTF, OBJ, OFF, VRML, FDP sidecars)   render/ camera, rasterizer, PNG, video
#   gltf/ the glTF writer core and exporter   playback/ streams -> frames, conformance runs
#   cli/ the fbaplayer command line (the executable only, not the installed library)
add_library(fba_player
  io/text_file.cpp
  io/image_file.cpp
  io/mesh_builder.cpp
  io/fdp_json.cpp
  io/xface_fdp.cpp
  io/obj_face.cpp
  io/off_face.cpp
  io/vrml_face.cpp
  io/gltf_model.cpp
  io/gltf_face.cpp
  io/face_io.cpp
  render/png.cpp
  render/camera.cpp
  render/rasterizer.cpp
  render/renderer.cpp
  render/text_overlay.cpp
  render/contact_sheet.cpp
  render/video.cpp
  gltf/gltf_writer.cpp
  gltf/body_face_export.cpp
  gltf/gltf_export.cpp
  gltf/html_viewer.cpp
  playback/playback.cpp
  playback/conform.cpp
  io/body_makehuman.cpp
  io/body_gltf.cpp
  io/bvh.cpp
  render/body_view.cpp
  playback/body_check.cpp
  playback/bap_stream.cpp
  playback/scene.cpp
)
add_library(fba::player ALIAS fba_player)
# Where fbaplayer export --html finds three.js (player/gltf/html_viewer.h).
include(GNUInstallDirs)
set_property(SOURCE gltf/html_viewer.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  "FBA_THREEJS_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}/tests/threejs/node_modules/three\""
  "FBA_THREEJS_INSTALL_DIR=\"${CMAKE_INSTALL_FULL_DATADIR}/fba/three\"")
# Installed with the files the page embeds, when the npm package is there at configure time.
set(fba_three "${PROJECT_SOURCE_DIR}/tests/threejs/node_modules/three")
if(EXISTS "${fba_three}/build/three.module.min.js")
  install(FILES "${fba_three}/LICENSE" DESTINATION ${CMAKE_INSTALL_DATADIR}/fba/three)
  install(FILES "${fba_three}/build/three.module.min.js" DESTINATION ${CMAKE_INSTALL_DATADIR}/fba/three/build)
  foreach(f utils/BufferGeometryUtils.js loaders/GLTFLoader.js controls/OrbitControls.js)
    get_filename_component(d "${f}" DIRECTORY)
    install(FILES "${fba_three}/examples/jsm/${f}" DESTINATION ${CMAKE_INSTALL_DATADIR}/fba/three/examples/jsm/${d})
  endforeach()
endif()
set_target_properties(fba_player PROPERTIES EXPORT_NAME player)
target_link_libraries(fba_player PUBLIC fba_core fba_codec PRIVATE fba_warnings ZLIB::ZLIB TinyGLTF::TinyGLTF Threads::Threads)

# fba_live: `fbaplayer play` (window, audio clock, live input, render queue).
# Not installed: it needs SDL2 (Debian libsdl2-dev, installed by scripts/setup.sh).
find_package(SDL2 REQUIRED)
add_library(fba_live STATIC
  live/live_input.cpp
  live/frame_feed.cpp
  live/render_queue.cpp
  live/play_clock.cpp
  live/audio_clock.cpp
  live/window.cpp
)
target_include_directories(fba_live PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fba_live PUBLIC fba_player fba_codec fba_core Threads::Threads PRIVATE fba_warnings SDL2::SDL2)

add_executable(fbaplayer
  cli/main.cpp
  cli/cli_args.cpp
  cli/cli_common.cpp
  cli/cli_render.cpp
  cli/cli_scene.cpp
  cli/cli_play.cpp
  cli/cli_face.cpp
  cli/cli_info.cpp
  cli/cli_info_fba.cpp
  cli/cli_convert.cpp
  cli/cli_conform.cpp
  cli/cli_eval.cpp
  cli/cli_sheet.cpp
  cli/cli_decode.cpp
  cli/cli_encode.cpp
  cli/cli_export.cpp
  cli/cli_muscles.cpp
  cli/cli_body.cpp
  cli/cli_export_body.cpp
  cli/cli_bap_info.cpp
  cli/cli_eval_body.cpp
  cli/cli_body_options.cpp
  cli/cli_outputs.cpp
)
target_link_libraries(fbaplayer PRIVATE fba_live fba_player fba_codec fba_core fba_warnings)
