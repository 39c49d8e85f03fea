# silo::geometry: the only layer that includes CGAL (and Boost), privately, so
# -frounding-math and CGAL's other flags stay inside these translation units.
silo_add_layer(geometry)
target_link_libraries(silo_geometry PRIVATE CGAL::CGAL Boost::boost)
