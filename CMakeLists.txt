cmake_minimum_required(VERSION 3.25)
project(silo VERSION 0.1.0 LANGUAGES CXX)

# silo: pseudo-dynamic packings of hard disks in a 2D silo.
# Layers, dependencies pointing one way: geometry <- core <- analysis <- viewer <- {apps, python}.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(SILO_BUILD_TESTS "Build the unit and end-to-end tests" ON)
option(SILO_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(SILO_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# The Python module (python/, docs/python.md). Not in the sanitizer build: an
# instrumented module would need the sanitizer runtime preloaded into Python.
include(CMakeDependentOption)
cmake_dependent_option(SILO_BUILD_PYTHON "Build the Python module (pybind11)" ON "NOT SILO_SANITIZE" OFF)
# The static libraries are linked into the Python module too, so every object is
# position-independent.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

if(SILO_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
add_compile_options(-Wall -Wextra)
# GCC 12 reports a false -Wrestrict inside libstdc++ string concatenation (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-restrict)
  # With -fPIC (above) GCC would otherwise not inline functions other objects could interpose.
  add_compile_options(-fno-semantic-interposition)
endif()

find_package(CGAL REQUIRED)
find_package(Boost REQUIRED)
find_package(OpenMP REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

# CGAL's configuration forces -frounding-math on its users; keep CGAL private to
# the few translation units that need it.
add_subdirectory(geometry)
add_subdirectory(core)
add_subdirectory(analysis)
add_subdirectory(viewer)
add_subdirectory(apps)
if(SILO_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# Installation: headers of the three library layers, the static libraries as
# exported targets silo::geometry, silo::core, silo::analysis, silo::viewer, the `silo` tool,
# and a package configuration so that find_package(silo) works (docs/library.md).
# The libraries link CGAL, Boost and OpenMP privately; being static, the export
# still names them ($<LINK_ONLY:...>), and siloConfig.cmake finds them again.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(SILO_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/silo CACHE STRING "Where siloConfig.cmake is installed")
install(TARGETS silo_geometry silo_core silo_analysis silo_viewer EXPORT siloTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS silo RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(layer geometry core analysis viewer)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${layer}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/${layer}
    FILES_MATCHING PATTERN "*.h")
endforeach()
install(EXPORT siloTargets NAMESPACE silo:: DESTINATION ${SILO_INSTALL_CMAKEDIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/siloConfig.cmake.in
  ${PROJECT_BINARY_DIR}/siloConfig.cmake INSTALL_DESTINATION ${SILO_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/siloConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/siloConfig.cmake ${PROJECT_BINARY_DIR}/siloConfigVersion.cmake
  DESTINATION ${SILO_INSTALL_CMAKEDIR})

if(SILO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SILO_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
