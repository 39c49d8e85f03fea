# A standalone project using an installed silo:
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=<silo install prefix>
#   cmake --build build-examples && build-examples/custom_container
cmake_minimum_required(VERSION 3.25)
project(silo_examples LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(silo 0.1 REQUIRED)

add_executable(custom_container custom_container.cpp)
# silo::analysis brings silo::core and silo::geometry (and CGAL, Boost, OpenMP at link time).
target_link_libraries(custom_container PRIVATE silo::analysis)
