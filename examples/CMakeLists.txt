# A standalone project using an installed silo:
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=<silo install prefix>
#   cmake --build build-examples && build-examples/custom_container && build-examples/small_study out
cmake_minimum_required(VERSION 3.25)
project(silo_examples LANGUAGES CXX)

find_package(silo 0.1 REQUIRED)

# The engine alone: silo::analysis brings silo::core and silo::geometry (and
# CGAL, Boost, OpenMP at link time). C++20 comes with the targets.
add_executable(custom_container custom_container.cpp)
target_link_libraries(custom_container PRIVATE silo::analysis)

# A whole study through the library: silo::study.
add_executable(small_study small_study.cpp)
target_link_libraries(small_study PRIVATE silo::study)
