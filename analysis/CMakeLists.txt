# silo::analysis: read-only computations on packings.
silo_add_layer(analysis)
target_link_libraries(silo_analysis PUBLIC silo_core PRIVATE OpenMP::OpenMP_CXX)
