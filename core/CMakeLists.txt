file(GLOB SILO_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp)
add_library(silo_core STATIC ${SILO_CORE_SOURCES})
target_include_directories(silo_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(silo_core PUBLIC silo_geometry PRIVATE CGAL::CGAL OpenMP::OpenMP_CXX tomlplusplus::tomlplusplus)
