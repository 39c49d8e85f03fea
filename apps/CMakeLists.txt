# The `silo` tool: one cmd_*.cpp per subcommand, each registering itself (see commands.h).
file(GLOB SILO_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(silo ${SILO_APP_SOURCES})
silo_configure_target(silo)
target_link_libraries(silo PRIVATE silo_study silo_study_mpi silo_plot silo_viewer CLI11::CLI11 nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
target_compile_definitions(silo PRIVATE SILO_VERSION="${PROJECT_VERSION}")
