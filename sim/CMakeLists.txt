# The headless test bench: Bullet physics, offscreen GL rendering (OSMesa and EGL), the Kinect v1
# model and the simulated robot backend.

# GL entry points are loaded through each context's own GetProcAddress (glad 2, multi-context), so
# OSMesa and EGL can live in one binary and EGL can reach an NVIDIA driver.
set(GLAD_DIR ${CMAKE_BINARY_DIR}/glad)
add_custom_command(
  OUTPUT ${GLAD_DIR}/src/gl.c ${GLAD_DIR}/include/glad/gl.h
  COMMAND ${GLAD_EXECUTABLE} --quiet --reproducible --api gl:core=3.3 --extensions ""
          --out-path ${GLAD_DIR} c --mx
  COMMENT "Generating the GL 3.3 core loader with glad"
  VERBATIM)
add_library(cogrec_glad STATIC ${GLAD_DIR}/src/gl.c)
target_include_directories(cogrec_glad PUBLIC ${GLAD_DIR}/include)
set_target_properties(cogrec_glad PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(cogrec_sim
  catalogue.cc
  furniture.cc
  gl/egl_context.cc
  gl/gl_context.cc
  gl/osmesa_context.cc
  kinect_model.cc
  kinect_params.cc
  mesh.cc
  physics_world.cc
  renderer.cc
  robot_model.cc
  sim_backend.cc
  test_bench.cc
  world_config.cc
  world_writer.cc
)
target_include_directories(cogrec_sim PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${BULLET_INCLUDE_DIRS})
target_link_libraries(cogrec_sim
  PUBLIC cogrec_core cogrec_glad
  PRIVATE cogrec_yaml Threads::Threads PkgConfig::OSMESA PkgConfig::EGL ${BULLET_LIBRARIES} assimp::assimp
          urdfdom::urdfdom_model ${OpenCV_LIBS})
