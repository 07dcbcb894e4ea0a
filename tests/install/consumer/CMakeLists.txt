# A robot's own program that links cogrec's recognition and search from an installed tree:
#   cmake -S tests/install/consumer -B B -DCMAKE_PREFIX_PATH=PREFIX && cmake --build B
cmake_minimum_required(VERSION 3.25)
# C too: PCL pulls in VTK, whose MPI target needs the C language.
project(cogrec_consumer LANGUAGES C CXX)
find_package(cogrec 0.1 REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE cogrec::recognition cogrec::search)
