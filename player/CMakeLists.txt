# fba_player: pixels and glTF. Rasterizer, PNG, glTF import/export, the command line.
add_library(fba_player
  cli_args.cpp
  stream_kind.cpp
  png.cpp
)
add_library(fba::player ALIAS fba_player)
set_target_properties(fba_player PROPERTIES EXPORT_NAME player)
target_link_libraries(fba_player PUBLIC fba_core fba_codec PRIVATE fba_warnings ZLIB::ZLIB TinyGLTF::TinyGLTF Threads::Threads)

add_executable(fbaplayer
  main.cpp
  cli_info.cpp
  cli_convert.cpp
)
target_link_libraries(fbaplayer PRIVATE fba_player fba_codec fba_core fba_warnings)
