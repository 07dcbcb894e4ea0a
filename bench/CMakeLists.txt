# All benchmarks of the project in one Google Benchmark binary: build/bin/cogrec_bench.
add_executable(cogrec_bench
  render_bench.cc
)
target_include_directories(cogrec_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(cogrec_bench PRIVATE COGREC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(cogrec_bench PRIVATE cogrec_sim benchmark::benchmark benchmark::benchmark_main)
