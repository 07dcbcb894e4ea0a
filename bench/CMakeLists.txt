# All benchmarks of the project in one Google Benchmark binary: build/bin/cogrec_bench.
add_executable(cogrec_bench
  recognition_bench.cc
  render_bench.cc
  search_bench.cc
)
target_include_directories(cogrec_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(cogrec_bench PRIVATE COGREC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(cogrec_bench PRIVATE cogrec_sim cogrec_search cogrec_recognition benchmark::benchmark benchmark::benchmark_main)
