# silo::study: scenes, ensembles, resumable folders, the stages of `silo run`,
# the report and figures, the accuracy study, and the commands every front end
# shares (commands.h, command_json.h; docs/ARCHITECTURE.md). nlohmann_json is public:
# command_json.h returns the commands' JSON objects.
silo_add_layer(study)
target_link_libraries(silo_study PUBLIC silo_analysis nlohmann_json::nlohmann_json
  PRIVATE silo_plot silo_viewer tomlplusplus::tomlplusplus OpenMP::OpenMP_CXX)
add_subdirectory(mpi)
