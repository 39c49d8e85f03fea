// The size distributions of the disks (monodisperse, bidisperse, uniform,
// truncated Gaussian; docs/library.md), their one check, and the standard random
// initial filling of a container with radii drawn from one (Filling_spec,
// make_filling), built in one place and shared by the commands, the scene, the
// tests and the benchmarks.
//
// Guarantees: the radii and the filling depend only on the spec (seed
// included), on every platform: they are drawn with silo::Rng, never with the
// std:: distributions. Every radius lies in the range of its distribution.
#pragma once
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/filling.h"
#include "core/packing.h"

namespace silo {

enum class Size_distribution {
  mono,        // every disk has `radius`
  bidisperse,  // a number fraction `fraction2` (rounded to a count) has `radius2`, the rest `radius`
  uniform,     // radii uniform in [radius_min, radius_max)
  gaussian,    // normal of mean `radius` and deviation `sigma`, truncated to [radius_min, radius_max]
};

// "mono" | "bidisperse" | "uniform" | "gaussian"; throws silo::Error naming `what` otherwise.
Size_distribution parse_size_distribution(const std::string& name, const std::string& what = "distribution");
const char* to_string(Size_distribution kind);  // the name parse_size_distribution accepts

struct Filling_spec {
  std::size_t n = 1500;
  double width = 24.78;
  Size_distribution distribution = Size_distribution::mono;
  double radius = 0.5;      // mono radius; first species (bidisperse); mean (gaussian)
  double radius2 = 0.0;     // radius of the second species (bidisperse)
  double fraction2 = 0.0;   // number fraction of the second species (bidisperse)
  double radius_min = 0.0;  // range of uniform and gaussian radii
  double radius_max = 0.0;
  double sigma = 0.0;  // standard deviation of the gaussian before truncation
  bool periodic = false;
  double fill_fraction = 0.3;
  double delta = 0.0062;  // the filling keeps a clearance of 2 delta between disks
  std::uint64_t seed = 1;
  // The container beyond the box (docs/containers.md), copied into the filling's
  // container: a hopper (wall_angle > 0, the flat bottom's width hopper_outlet),
  // the outlet's centre (NaN: width / 2) and the fixed obstacles. Validated by the
  // caller (container_problem, core/container_checks.h).
  double wall_angle = 0.0, hopper_outlet = 0.0;
  double aperture_x = std::numeric_limits<double>::quiet_NaN();
  std::vector<Obstacle> obstacles{};
};

// How the fields of a Filling_spec are named in messages: the command-line flags
// ("--sigma") or the scene keys ("scene.toml: particles.sigma"). The defaults are
// the field names.
struct Filling_names {
  std::string n = "n", width = "width", radius = "radius", radius2 = "radius2", fraction2 = "fraction2",
              radius_min = "radius_min", radius_max = "radius_max", sigma = "sigma", fill_fraction = "fill_fraction";
};

// The one check of a size distribution, for the command line, the scene loader
// and the engine alike. Throws silo::Error (one line "NAME = VALUE must be ...")
// unless: radius > 0; bidisperse: radius2 > 0, fraction2 in [0, 1]; uniform:
// 0 < radius_min <= radius_max; gaussian: 0 < radius_min < radius_max and
// sigma > 0 (a gaussian of zero width is the monodisperse filling: refused, so
// that one scene has one meaning). The gaussian's mean may lie outside its
// truncation (the mass then piles up at the nearer end; filling_radii samples it).
void validate_size_distribution(const Filling_spec& spec, const Filling_names& names = {});

// validate_size_distribution, and the filling itself is possible: n is a disk
// count, fill_fraction a packing fraction random placement reaches, and the
// largest disk fits (require_fillable: width >= 2 max_radius).
void validate_filling(const Filling_spec& spec, const Filling_names& names = {});

// Largest radius the spec can produce (for container and index sizing).
double max_radius(const Filling_spec& spec);

// The spec.n radii of the spec, drawn from `rng`. For compatibility, a mono spec
// with fraction2 > 0 is bidisperse. Bidisperse: exactly llround(fraction2 * n)
// disks get radius2, spread at random through the ids. Gaussian: rejection
// sampling from a uniform proposal over [radius_min, radius_max] clipped to
// 9 sigma around the mode (the density beyond is below 1e-17 of its peak).
// Throws silo::Error if the distribution is invalid (validate_size_distribution).
std::vector<double> filling_radii(const Filling_spec& spec, Rng& rng);

// The container of the spec's filling (width, periodic, and the container beyond the box).
Container filling_container(const Filling_spec& spec);

// The random initial filling of the spec (stream 1 of its seed): radii from
// filling_radii, placed by random_filling; supports empty. Throws silo::Error
// if the spec is invalid (validate_filling).
Packing make_filling(const Filling_spec& spec);

}  // namespace silo
