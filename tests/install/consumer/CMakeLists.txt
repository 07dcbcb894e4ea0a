# A robot's own program that links cogrec's recognition and search from an installed tree:
#   cmake -S tests/install/consumer -B B -DCMAKE_PREFIX_PATH=PREFIX && cmake --build B
cmake_minimum_required(VERSION 3.25)
# C too: PCL pulls in VTK, whose MPI target needs the C language.
project(cogrec_consumer LANGUAGES C CXX)
find_package(cogrec 0.1 REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE cogrec::recognition cogrec::search)

# core and search are Eigen-only in their interface: yaml-cpp at most as a link-only dependency
# of the static libraries, never in what a consumer compiles against.
foreach(library cogrec::core cogrec::search cogrec::recognition)
  get_target_property(interface ${library} INTERFACE_LINK_LIBRARIES)
  string(REGEX REPLACE "\\$<LINK_ONLY:[^>]*>" "" compiled "${interface}")
  if(compiled MATCHES "yaml")
    message(FATAL_ERROR "${library} has yaml-cpp in its public link interface: ${interface}")
  endif()
endforeach()
