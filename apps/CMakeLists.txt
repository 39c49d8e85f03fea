# Each subcommand lives in its own cmd_*.cpp and registers itself (see commands.h).
file(GLOB SILO_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(silo ${SILO_APP_SOURCES})
target_link_libraries(silo PRIVATE silo_viewer silo_analysis silo_core CLI11::CLI11 nlohmann_json::nlohmann_json
  tomlplusplus::tomlplusplus PkgConfig::CAIRO OpenMP::OpenMP_CXX)
target_compile_definitions(silo PRIVATE SILO_VERSION="${PROJECT_VERSION}")
