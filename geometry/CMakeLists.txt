file(GLOB SILO_GEOMETRY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(silo_geometry STATIC ${SILO_GEOMETRY_SOURCES})
target_include_directories(silo_geometry PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(silo_geometry PRIVATE CGAL::CGAL Boost::boost)
