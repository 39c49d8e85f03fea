# Fuzz targets (docs/reliability.md, "Fuzzing"): the packing reader and the scene
# loader. With clang (and so libFuzzer), -DSILO_FUZZ=ON builds real libFuzzer
# binaries, with AddressSanitizer and UBSan, over libraries instrumented for
# coverage (the top-level CMakeLists.txt adds -fsanitize=fuzzer-no-link to every
# target). With another compiler, or always when the tests are built, each target
# is also linked with fuzz/replay_main.cpp into fuzz_<name>_replay, a standalone
# driver that replays the committed corpus (ctest fuzz_corpus_<name>).
set(SILO_FUZZ_TARGETS packing_reader scene_loader cli_options)
set(SILO_FUZZ_LINKS_packing_reader silo_core)
set(SILO_FUZZ_LINKS_scene_loader silo_study)
# The option parsing of the commands that move disks: their cmd_*.cpp, registered as in `silo`.
set(SILO_FUZZ_SOURCES_cli_options
  ${PROJECT_SOURCE_DIR}/apps/cmd_deposit.cpp ${PROJECT_SOURCE_DIR}/apps/cmd_tap.cpp
  ${PROJECT_SOURCE_DIR}/apps/cmd_discharge.cpp ${PROJECT_SOURCE_DIR}/apps/cmd_ensemble.cpp
  ${PROJECT_SOURCE_DIR}/apps/cmd_discharge_ensemble.cpp ${PROJECT_SOURCE_DIR}/apps/cli_util.cpp
  ${PROJECT_SOURCE_DIR}/apps/progress.cpp ${PROJECT_SOURCE_DIR}/apps/stop_signal.cpp)
set(SILO_FUZZ_LINKS_cli_options silo_study silo_study_mpi CLI11::CLI11 nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)

foreach(name ${SILO_FUZZ_TARGETS})
  if(SILO_FUZZ AND SILO_FUZZ_LIBFUZZER)
    add_executable(fuzz_${name} fuzz_${name}.cpp ${SILO_FUZZ_SOURCES_${name}})
    target_link_libraries(fuzz_${name} PRIVATE ${SILO_FUZZ_LINKS_${name}})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    silo_configure_target(fuzz_${name})
  endif()
  if(SILO_FUZZ OR SILO_BUILD_TESTS)
    add_executable(fuzz_${name}_replay fuzz_${name}.cpp replay_main.cpp ${SILO_FUZZ_SOURCES_${name}})
    target_link_libraries(fuzz_${name}_replay PRIVATE ${SILO_FUZZ_LINKS_${name}})
    silo_configure_target(fuzz_${name}_replay)
    if(SILO_FUZZ AND NOT SILO_FUZZ_LIBFUZZER)
      # Without libFuzzer, fuzz_<name> is the replay driver, so scripts can call one name.
      add_executable(fuzz_${name} fuzz_${name}.cpp replay_main.cpp ${SILO_FUZZ_SOURCES_${name}})
      target_link_libraries(fuzz_${name} PRIVATE ${SILO_FUZZ_LINKS_${name}})
      silo_configure_target(fuzz_${name})
    endif()
  endif()
  if(SILO_BUILD_TESTS)
    add_test(NAME fuzz_corpus_${name}
      COMMAND fuzz_${name}_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    set_tests_properties(fuzz_corpus_${name} PROPERTIES LABELS fuzz TIMEOUT 60)
  endif()
endforeach()
