file(GLOB SILO_ANALYSIS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(silo_analysis STATIC ${SILO_ANALYSIS_SOURCES})
target_include_directories(silo_analysis PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(silo_analysis PUBLIC silo_core PRIVATE CGAL::CGAL Boost::boost OpenMP::OpenMP_CXX)
