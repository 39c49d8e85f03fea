file(GLOB SILO_GEOMETRY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(silo_geometry STATIC ${SILO_GEOMETRY_SOURCES})
target_include_directories(silo_geometry PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include>)
# Installed and exported as silo::geometry (see the top CMakeLists.txt).
set_target_properties(silo_geometry PROPERTIES EXPORT_NAME geometry)
add_library(silo::geometry ALIAS silo_geometry)
target_link_libraries(silo_geometry PRIVATE CGAL::CGAL Boost::boost)
