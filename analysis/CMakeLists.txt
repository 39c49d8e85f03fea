# silo::analysis: read-only computations on packings. Eigen: the eigen-decomposition
# of the fabric tensor (structure.cpp); Boost.Math: the incomplete gamma function
# of the statistics (statistics.cpp). Both header-only and private.
silo_add_layer(analysis)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
target_link_libraries(silo_analysis PUBLIC silo_core PRIVATE Boost::boost Eigen3::Eigen OpenMP::OpenMP_CXX)
