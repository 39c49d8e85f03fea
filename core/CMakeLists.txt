# silo::core: the engine (docs/ARCHITECTURE.md). No CGAL header is included here.
silo_add_layer(core io engine)
target_link_libraries(silo_core PUBLIC silo_geometry PRIVATE OpenMP::OpenMP_CXX)
