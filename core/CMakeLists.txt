file(GLOB SILO_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp)
add_library(silo_core STATIC ${SILO_CORE_SOURCES})
target_include_directories(silo_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include>)
# Installed and exported as silo::core (see the top CMakeLists.txt).
set_target_properties(silo_core PROPERTIES EXPORT_NAME core)
add_library(silo::core ALIAS silo_core)
target_link_libraries(silo_core PUBLIC silo_geometry PRIVATE CGAL::CGAL OpenMP::OpenMP_CXX tomlplusplus::tomlplusplus)
