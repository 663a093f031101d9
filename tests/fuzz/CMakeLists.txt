# libFuzzer harnesses (configure with CXX=clang++ -DFBA_FUZZ=ON). scripts/fuzz.sh
# runs each for a bounded time seeded from tests/fuzz/<name>.seeds, with the
# input length bounded by tests/fuzz/<name>.max_len when it exists.
function(fba_add_fuzzer name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE fba_player fba_codec fba_core)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

fba_add_fuzzer(fuzz_fap_text fuzz_fap_text.cpp)
fba_add_fuzzer(fuzz_fba_decoder fuzz_fba_decoder.cpp)
fba_add_fuzzer(fuzz_fdp fuzz_fdp.cpp)
# The face loaders, one harness per format (the same source).
fba_add_fuzzer(fuzz_face_gltf fuzz_face_file.cpp)
target_compile_definitions(fuzz_face_gltf PRIVATE FBA_FUZZ_FACE_EXT=".gltf")
fba_add_fuzzer(fuzz_face_obj fuzz_face_file.cpp)
target_compile_definitions(fuzz_face_obj PRIVATE FBA_FUZZ_FACE_EXT=".obj")
fba_add_fuzzer(fuzz_face_off fuzz_face_file.cpp)
target_compile_definitions(fuzz_face_off PRIVATE FBA_FUZZ_FACE_EXT=".off")
fba_add_fuzzer(fuzz_face_vrml fuzz_face_file.cpp)
target_compile_definitions(fuzz_face_vrml PRIVATE FBA_FUZZ_FACE_EXT=".wrl")
fba_add_fuzzer(fuzz_face_sidecar fuzz_face_sidecar.cpp)
