# All benchmarks of the project in one Google Benchmark binary: build/bin/cogrec_bench.
add_executable(cogrec_bench
  errand_bench.cc
  recognition_bench.cc
  render_bench.cc
  search_bench.cc
  study_bench.cc
)
target_include_directories(cogrec_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(cogrec_bench PRIVATE COGREC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(cogrec_bench PRIVATE cogrec_errand cogrec_sim cogrec_search cogrec_recognition cogrec_study benchmark::benchmark benchmark::benchmark_main)
add_dependencies(cogrec_bench object_models)

# The frame-rate peer (issue 16 item 3): MuJoCo's offscreen renderer drawing the bench's room, in
# its own process so that llvmpipe keeps its default threads (bench/mujoco_peer.cc).
find_package(mujoco REQUIRED)
add_executable(cogrec_mujoco_peer mujoco_peer.cc)
target_include_directories(cogrec_mujoco_peer PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(cogrec_mujoco_peer PRIVATE COGREC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(cogrec_mujoco_peer PRIVATE cogrec_sim mujoco::mujoco PkgConfig::OSMESA ${OpenCV_LIBS} benchmark::benchmark)
