# Benchmarks (Google Benchmark). Built by default, never run by ctest: run them
# by hand, e.g. build/tests/bench/bench_fap_text. Figures go into the issue notes.
find_package(benchmark REQUIRED)
function(fba_add_benchmark name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE fba_test_support fba_player fba_codec fba_core fba_warnings benchmark::benchmark)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
endfunction()

fba_add_benchmark(bench_fap_text bench_fap_text.cpp)
fba_add_benchmark(bench_fba bench_fba.cpp)
add_executable(make_long_stream make_long_stream.cpp)
target_link_libraries(make_long_stream PRIVATE fba_codec fba_core fba_warnings)
fba_add_benchmark(bench_render bench_render.cpp)
fba_add_benchmark(bench_rig bench_rig.cpp)
fba_add_benchmark(bench_gltf_export bench_gltf_export.cpp)
fba_add_benchmark(bench_animate bench_animate.cpp)
fba_add_benchmark(recognition_full recognition_full.cpp)
fba_add_benchmark(bench_body bench_body.cpp)
