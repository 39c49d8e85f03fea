# silo::study: scenes, ensembles, resumable folders, the stages of `silo run`,
# the report and figures, the accuracy study (docs/ARCHITECTURE.md).
silo_add_layer(study)
target_link_libraries(silo_study PUBLIC silo_analysis
  PRIVATE silo_plot silo_viewer tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
add_subdirectory(mpi)
