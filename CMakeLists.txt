cmake_minimum_required(VERSION 3.25)
project(silo VERSION 0.1.0 LANGUAGES CXX)

# silo: pseudo-dynamic packings of hard disks in a 2D silo.
# Layers, dependencies pointing one way (docs/ARCHITECTURE.md):
#   geometry <- core <- analysis <- {plot, viewer} <- study <- {apps, python}.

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
set(SILO_MPI AUTO CACHE STRING "MPI for `mpirun -n K silo run` (docs/cluster.md): AUTO (if found), ON (required), OFF")
set_property(CACHE SILO_MPI PROPERTY STRINGS AUTO ON OFF)
option(SILO_WERROR "Treat the project's warnings as errors (scripts/test.sh turns it on)" OFF)
# The Python module (python/, docs/python.md). Not in the sanitizer build: an
# instrumented module would need the sanitizer runtime preloaded into Python.
include(CMakeDependentOption)
cmake_dependent_option(SILO_BUILD_PYTHON "Build the Python module (pybind11)" ON "NOT SILO_SANITIZE" OFF)
# The static libraries are linked into the Python module too, so every object is
# position-independent (cmake/SiloTarget.cmake adds -fno-semantic-interposition).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(SILO_FUZZ "Build the fuzz targets of fuzz/ (libFuzzer under clang, else corpus replay drivers)" OFF)

# Instrumentation applies to every translation unit, the libraries included.
# SILO_FUZZ under clang: libFuzzer's coverage instrumentation and ASan/UBSan
# everywhere, so that the fuzzers see the branches of the libraries they drive
# (build it in its own folder: docs/reliability.md, "Fuzzing").
set(SILO_FUZZ_LIBFUZZER OFF)
if(SILO_FUZZ AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_LINK_OPTIONS -fsanitize=fuzzer)
  check_cxx_source_compiles("#include <cstddef>
    #include <cstdint>
    extern \"C\" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }" SILO_HAVE_LIBFUZZER)
  unset(CMAKE_REQUIRED_LINK_OPTIONS)
  if(SILO_HAVE_LIBFUZZER)
    set(SILO_FUZZ_LIBFUZZER ON)
    add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
      -fno-sanitize-recover=undefined)
    add_link_options(-fsanitize=address,undefined)
  endif()
endif()
if(SILO_FUZZ AND NOT SILO_FUZZ_LIBFUZZER)
  message(STATUS "SILO_FUZZ: libFuzzer not available with ${CMAKE_CXX_COMPILER_ID}; fuzz_* replay the corpus")
endif()

if(SILO_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
include(${PROJECT_SOURCE_DIR}/cmake/SiloTarget.cmake)

find_package(CGAL REQUIRED)
find_package(Boost REQUIRED)
find_package(OpenMP REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
pkg_check_modules(LIBPNG REQUIRED IMPORTED_TARGET libpng)
set(SILO_HAVE_MPI OFF)
if(NOT SILO_MPI STREQUAL "OFF")
  if(SILO_MPI STREQUAL "ON")
    find_package(MPI REQUIRED COMPONENTS CXX)
  else()
    find_package(MPI COMPONENTS CXX)
  endif()
  set(SILO_HAVE_MPI ${MPI_CXX_FOUND})
endif()
message(STATUS "silo: MPI ${SILO_HAVE_MPI}")

# CGAL's configuration forces -frounding-math on its users; only geometry/
# includes CGAL, and links it privately (the others see only its libraries).
set(SILO_LAYERS geometry core analysis plot viewer study)
foreach(layer ${SILO_LAYERS})
  add_subdirectory(${layer})
endforeach()
add_subdirectory(apps)
if(SILO_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# Installation: the public headers of the library layers under include/silo/<layer>/, the
# static libraries as exported targets silo::geometry, silo::core,
# silo::analysis, silo::plot, silo::viewer, silo::study, the `silo` tool, and a package
# configuration so that find_package(silo) works (docs/library.md). The
# libraries link CGAL, Boost, OpenMP, cairo, toml++ and nlohmann_json
# privately; being static, the export still names them ($<LINK_ONLY:...>), and
# siloConfig.cmake finds them again.
include(CMakePackageConfigHelpers)
set(SILO_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/silo CACHE STRING "Where siloConfig.cmake is installed")
list(TRANSFORM SILO_LAYERS PREPEND silo_ OUTPUT_VARIABLE SILO_LAYER_TARGETS)
install(TARGETS ${SILO_LAYER_TARGETS} EXPORT siloTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS silo RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# Internal headers are not installed: the engine's (core/engine/: the rule kernel and
# its accelerators, included only by core/deposition.cpp and the tests) and those that
# no public header includes, used only inside their layer, the tests and benchmarks
# (scripts/test-install-example.sh checks that every installed header's includes are
# installed too).
set(SILO_INTERNAL_HEADERS core/mc_index.h geometry/cell_grid.h plot/png.h study/analysis_cache.h
  study/job_runner.h study/labels.h study/report_values.h)
set(silo_internal_excludes REGEX "/core/engine$" EXCLUDE)
foreach(header ${SILO_INTERNAL_HEADERS})
  list(APPEND silo_internal_excludes REGEX "/${header}$" EXCLUDE)
endforeach()
foreach(layer ${SILO_LAYERS})
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${layer}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/silo/${layer}
    FILES_MATCHING PATTERN "*.h" ${silo_internal_excludes})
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
if(SILO_BUILD_TESTS OR SILO_FUZZ)
  add_subdirectory(fuzz)
endif()
if(SILO_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
