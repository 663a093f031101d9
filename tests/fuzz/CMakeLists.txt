# libFuzzer harnesses (configure with CXX=clang++ -DFBA_FUZZ=ON). .ci/run runs
# each for a bounded time seeded from the sample files.
function(fba_add_fuzzer name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE fba_player fba_codec fba_core)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

fba_add_fuzzer(fuzz_fap_text fuzz_fap_text.cpp)
fba_add_fuzzer(fuzz_fba_decoder fuzz_fba_decoder.cpp)
fba_add_fuzzer(fuzz_fdp fuzz_fdp.cpp)
