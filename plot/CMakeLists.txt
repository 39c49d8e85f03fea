# silo::plot: figures and packing snapshots drawn with cairo (docs/figures.md).
silo_add_layer(plot)
target_link_libraries(silo_plot PUBLIC silo_analysis PRIVATE PkgConfig::CAIRO PkgConfig::LIBPNG)
