# fba_player: pixels and glTF. Rasterizer, PNG, glTF import/export, the command line.
add_library(fba_player
  cli_args.cpp
  playback.cpp
  cli_common.cpp
  conform.cpp
  png.cpp
  camera.cpp
  rasterizer.cpp
  renderer.cpp
  text_overlay.cpp
  contact_sheet.cpp
  video.cpp
  image_file.cpp
  mesh_builder.cpp
  obj_face.cpp
  off_face.cpp
  vrml_face.cpp
  gltf_face.cpp
  face_io.cpp
  gltf_export.cpp
)
add_library(fba::player ALIAS fba_player)
set_target_properties(fba_player PROPERTIES EXPORT_NAME player)
target_link_libraries(fba_player PUBLIC fba_core fba_codec PRIVATE fba_warnings ZLIB::ZLIB TinyGLTF::TinyGLTF Threads::Threads)

add_executable(fbaplayer
  main.cpp
  cli_render.cpp
  cli_face.cpp
  cli_info.cpp
  cli_convert.cpp
  cli_conform.cpp
  cli_eval.cpp
  cli_sheet.cpp
  cli_decode.cpp
  cli_encode.cpp
  cli_info_fba.cpp
  cli_export.cpp
  cli_muscles.cpp
)
target_link_libraries(fbaplayer PRIVATE fba_player fba_codec fba_core fba_warnings)
