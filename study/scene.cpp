// Derived quantities and enumeration names of a scene.
#include "study/scene.h"

namespace silo::study {

Filling_spec filling_spec(const Scene& sc) {
  Filling_spec f;
  f.n = static_cast<std::size_t>(sc.particles.count);
  f.width = sc.container.width;
  f.periodic = sc.container.periodic;
  f.radius = sc.particles.radius;
  switch (sc.particles.distribution) {
    case Scene_particles::Distribution::mono: f.distribution = Size_distribution::mono; break;
    case Scene_particles::Distribution::bidisperse:
      f.distribution = Size_distribution::bidisperse;
      f.radius2 = sc.particles.radius2;
      f.fraction2 = sc.particles.fraction2;
      break;
    case Scene_particles::Distribution::uniform:
      f.distribution = Size_distribution::uniform;
      f.radius_min = sc.particles.radius_min;
      f.radius_max = sc.particles.radius_max;
      break;
    case Scene_particles::Distribution::gaussian:
      f.distribution = Size_distribution::gaussian;
      f.radius = sc.particles.mean;
      f.sigma = sc.particles.sigma;
      f.radius_min = sc.particles.radius_min;
      f.radius_max = sc.particles.radius_max;
      break;
  }
  f.fill_fraction = sc.deposition.fill_fraction;
  f.delta = sc.deposition.delta;
  f.seed = sc.run.seed;
  return f;
}

Deposition_options deposition_options(const Scene& sc) {
  Deposition_options o;
  o.delta = sc.deposition.delta;
  o.index =
      sc.deposition.index == Scene_deposition::Index::delaunay ? geo::Index_kind::delaunay : geo::Index_kind::grid;
  switch (sc.deposition.numeric) {
    case Scene_deposition::Numeric::filtered: o.numeric = geo::Numeric_mode::filtered; break;
    case Scene_deposition::Numeric::plain_double: o.numeric = geo::Numeric_mode::plain_double; break;
    case Scene_deposition::Numeric::extended: o.numeric = geo::Numeric_mode::extended; break;
  }
  o.seed = sc.run.seed;
  return o;
}

const char* to_string(Scene_particles::Distribution d) {
  switch (d) {
    case Scene_particles::Distribution::mono: return "mono";
    case Scene_particles::Distribution::bidisperse: return "bidisperse";
    case Scene_particles::Distribution::uniform: return "uniform";
    case Scene_particles::Distribution::gaussian: return "gaussian";
  }
  return "?";
}

const char* to_string(Scene_deposition::Index i) { return i == Scene_deposition::Index::grid ? "grid" : "delaunay"; }

const char* to_string(Scene_deposition::Numeric n) {
  switch (n) {
    case Scene_deposition::Numeric::filtered: return "filtered";
    case Scene_deposition::Numeric::plain_double: return "double";
    case Scene_deposition::Numeric::extended: return "extended";
  }
  return "?";
}

const char* to_string(Scene_analysis::Unit u) { return u == Scene_analysis::Unit::d ? "d" : "au"; }

const char* to_string(Scene_structure::Psi6 p) {
  switch (p) {
    case Scene_structure::Psi6::cell_edges: return "cell-edges";
    case Scene_structure::Psi6::cell_neighbors: return "cell-neighbors";
    case Scene_structure::Psi6::contacts: return "contacts";
  }
  return "cell-edges";
}

}  // namespace silo::study
