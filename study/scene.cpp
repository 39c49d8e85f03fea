// Derived quantities and enumeration names of a scene.
#include "study/scene.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace silo::study {

double Scene_particles::max_radius() const {
  switch (distribution) {
    case Distribution::mono: return radius;
    case Distribution::bidisperse:
      if (fraction2 <= 0) return radius;
      if (fraction2 >= 1) return radius2;
      return std::max(radius, radius2);
    case Distribution::uniform:
    case Distribution::gaussian: return radius_max;
  }
  return radius;
}

double Scene_particles::mean_area() const {
  const double pi = std::numbers::pi;
  switch (distribution) {
    case Distribution::mono: return pi * radius * radius;
    case Distribution::bidisperse: return pi * ((1 - fraction2) * radius * radius + fraction2 * radius2 * radius2);
    case Distribution::uniform: {
      // E[r^2] of the uniform law on [a, b].
      const double a = radius_min, b = radius_max;
      return pi * (a * a + a * b + b * b) / 3.0;
    }
    case Distribution::gaussian:
      // Bounded by the truncation; the filling height only needs an upper estimate.
      return pi * radius_max * radius_max;
  }
  return pi * radius * radius;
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
