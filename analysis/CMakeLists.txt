file(GLOB SILO_ANALYSIS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(silo_analysis STATIC ${SILO_ANALYSIS_SOURCES})
target_include_directories(silo_analysis PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include>)
# Installed and exported as silo::analysis (see the top CMakeLists.txt).
set_target_properties(silo_analysis PROPERTIES EXPORT_NAME analysis)
add_library(silo::analysis ALIAS silo_analysis)
# Eigen: the eigen-decomposition of the fabric tensor (structure.cpp).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# nlohmann_json: the JSON reports of analysis/reports.h (header-only).
target_link_libraries(silo_analysis PUBLIC silo_core nlohmann_json::nlohmann_json PRIVATE CGAL::CGAL Boost::boost Eigen3::Eigen OpenMP::OpenMP_CXX)
