find_package(GTest REQUIRED)
include(GoogleTest)
# One test executable per layer; every *.cpp in the layer's folder is part of it.
# Each links its own layer (the layers below come along); the apps tests drive
# the executable and read its outputs with the study and plot libraries.
set(test_links_geometry silo_geometry CGAL::CGAL Boost::boost)
set(test_links_core silo_core)
set(test_links_analysis silo_analysis)
set(test_links_plot silo_plot PkgConfig::CAIRO PkgConfig::LIBPNG)
set(test_links_viewer silo_viewer)
set(test_links_study silo_study)
set(test_links_apps silo_study silo_viewer PkgConfig::CAIRO)
foreach(layer geometry core analysis plot viewer study apps)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*.cpp)
  if(sources)
    add_executable(test_${layer} ${sources})
    silo_configure_target(test_${layer})
    target_include_directories(test_${layer} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(test_${layer} PRIVATE ${test_links_${layer}}
      GTest::gtest GTest::gtest_main OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json)
    target_compile_definitions(test_${layer} PRIVATE
      SILO_BINARY="$<TARGET_FILE:silo>" SILO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    add_dependencies(test_${layer} silo)
    # Tests whose name contains "Slow_" also get the label `slow`, so the fast
    # suite is `ctest -LE slow`. Discovery flattens list-valued properties, so the
    # second label is added by a ctest include file that runs after discovery's.
    gtest_discover_tests(test_${layer} DISCOVERY_TIMEOUT 60 TEST_FILTER "-*Slow_*" PROPERTIES LABELS ${layer})
    gtest_discover_tests(test_${layer} DISCOVERY_TIMEOUT 60 TEST_FILTER "*Slow_*" TEST_LIST test_${layer}_slow_tests)
    set(slow_labels ${CMAKE_CURRENT_BINARY_DIR}/test_${layer}_slow_labels.cmake)
    file(WRITE ${slow_labels} "foreach(t IN LISTS test_${layer}_slow_tests)\n"
      "  set_tests_properties(\${t} PROPERTIES LABELS \"${layer};slow\")\nendforeach()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${slow_labels})
  endif()
endforeach()
# The crash hook of the kill-and-resume test of the study layer is a program of its own
# (tests/study/helpers/kill_after_taps.cpp): no library ends the process.
add_executable(kill_after_taps ${CMAKE_CURRENT_SOURCE_DIR}/study/helpers/kill_after_taps.cpp)
silo_configure_target(kill_after_taps)
target_link_libraries(kill_after_taps PRIVATE silo_study)
add_dependencies(test_study kill_after_taps)
target_compile_definitions(test_study PRIVATE SILO_KILL_AFTER_TAPS="$<TARGET_FILE:kill_after_taps>")
# The SIGINT handler and the progress printer are part of the tool, not of a library: their unit tests compile them in.
target_sources(test_apps PRIVATE ${PROJECT_SOURCE_DIR}/apps/stop_signal.cpp ${PROJECT_SOURCE_DIR}/apps/progress.cpp)

# The installed package works from another CMake project (examples/): install
# into a temporary prefix, build the example against it, run it.
add_test(NAME install_example
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/test-install-example.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install_example PROPERTIES LABELS "apps;install" TIMEOUT 300)

# The Python module (python/): one ctest test per pytest file, against the module
# in build/python and the tool in build/bin, with Debian's interpreter.
if(TARGET silo_python)
  file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(test_file ${python_tests})
    get_filename_component(name ${test_file} NAME_WE)
    add_test(NAME python_${name}
      COMMAND ${SILO_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file}
      WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(python_${name} PROPERTIES LABELS python TIMEOUT 300
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;SILO_BINARY=$<TARGET_FILE:silo>;SILO_SOURCE_DIR=${PROJECT_SOURCE_DIR};SILO_BUILD_DIR=${PROJECT_BINARY_DIR};MPLBACKEND=Agg;MPLCONFIGDIR=${CMAKE_CURRENT_BINARY_DIR}/matplotlib")
  endforeach()
endif()

# Browser tests (label `browser`): the viewer pages in Debian's headless Chromium, driven by
# python3-selenium through chromium-driver (scripts/install-deps.sh installs all three). Pages,
# screenshots and the measured timings stay in build/browser-artefacts/.
set(SILO_TEST_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with python3-selenium and python3-pil (Debian's)")
add_test(NAME browser_view_page
  COMMAND ${SILO_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/browser/test_view_page.py
          --silo $<TARGET_FILE:silo> --work ${PROJECT_BINARY_DIR}/browser-artefacts/view)
set_tests_properties(browser_view_page PROPERTIES LABELS browser TIMEOUT 300 RESOURCE_LOCK browser)
add_test(NAME browser_report_page
  COMMAND ${SILO_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/browser/test_report_page.py
          --silo $<TARGET_FILE:silo> --work ${PROJECT_BINARY_DIR}/browser-artefacts/report)
set_tests_properties(browser_report_page PROPERTIES LABELS browser TIMEOUT 600 RESOURCE_LOCK browser)

# MPI (label `mpi`, docs/cluster.md): `mpirun -n 3 silo run` against a one-process run, a rank
# killed mid-run, a failing unit, sequences of avalanches. Only in builds with MPI.
if(SILO_HAVE_MPI AND MPIEXEC_EXECUTABLE)
  foreach(case identity kill failure sequence sweep)
    add_test(NAME mpi_${case}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/test_mpi_run.sh ${case} $<TARGET_FILE:silo>
              ${MPIEXEC_EXECUTABLE} ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/mpi-test/${case})
    set_tests_properties(mpi_${case} PROPERTIES LABELS "apps;mpi" TIMEOUT 300)
  endforeach()
endif()

# The docs stand on their own (label `docs`): nothing refers outside the repository, links
# between docs and the paths they name resolve, docs/ARCHITECTURE.md keeps short paragraphs.
add_test(NAME docs_standalone COMMAND ${SILO_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_docs.py ${PROJECT_SOURCE_DIR})
set_tests_properties(docs_standalone PROPERTIES LABELS docs TIMEOUT 60)
