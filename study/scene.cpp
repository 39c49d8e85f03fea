// The engine's settings of a scene.
#include "study/scene.h"

namespace silo::study {

Filling_spec filling_spec(const Scene& sc) {
  Filling_spec f;
  f.n = static_cast<std::size_t>(sc.particles.count);
  f.width = sc.container.width;
  f.periodic = sc.container.periodic;
  f.distribution = sc.particles.distribution;
  f.radius = sc.particles.distribution == Size_distribution::gaussian ? sc.particles.mean : sc.particles.radius;
  if (sc.particles.distribution == Size_distribution::bidisperse) {
    f.radius2 = sc.particles.radius2;
    f.fraction2 = sc.particles.fraction2;
  }
  if (sc.particles.distribution == Size_distribution::uniform ||
      sc.particles.distribution == Size_distribution::gaussian) {
    f.radius_min = sc.particles.radius_min;
    f.radius_max = sc.particles.radius_max;
  }
  if (sc.particles.distribution == Size_distribution::gaussian) f.sigma = sc.particles.sigma;
  f.fill_fraction = sc.deposition.fill_fraction;
  f.delta = sc.deposition.delta;
  f.seed = static_cast<std::uint64_t>(sc.run.seed);
  const Container c = scene_container(sc);
  f.wall_angle = c.wall_angle;
  f.hopper_outlet = c.hopper_outlet;
  f.aperture_x = c.aperture_x;
  f.obstacles = c.obstacles;
  return f;
}

Container scene_container(const Scene& sc) {
  Container c;
  c.width = sc.container.width;
  c.periodic = sc.container.periodic;
  c.wall_angle = sc.container.wall_angle;
  if (c.has_hopper()) c.hopper_outlet = sc.container.bottom();
  if (sc.container.aperture_x) c.aperture_x = *sc.container.aperture_x;
  c.obstacles = sc.container.obstacles;
  return c;
}

Deposition_options deposition_options(const Scene& sc) {
  Deposition_options o;
  o.delta = sc.deposition.delta;
  o.index = sc.deposition.index;
  o.numeric = sc.deposition.numeric;
  o.seed = static_cast<std::uint64_t>(sc.run.seed);
  return o;
}

Ensemble_protocol ensemble_protocol(const Scene& sc) {
  const Scene_tapping& t = sc.tapping;
  Ensemble_protocol p;
  p.mc_sweeps = static_cast<int>(t.mc_sweeps);
  p.deposition = deposition_options(sc);
  p.equilibration_taps = t.equilibration_taps;
  p.production_taps = t.production_taps;
  p.save_every = t.save_every;
  p.equilibration = t.equilibration;
  p.store = t.store;
  p.target_sem = t.target_sem.value_or(0);
  p.seed = static_cast<std::uint64_t>(sc.run.seed);
  return p;
}

Chain_start chain_start(const Scene& sc) {
  Chain_start c;
  c.n = static_cast<std::size_t>(sc.particles.count);
  c.container = scene_container(sc);
  c.radius = sc.particles.radius;
  c.fill_fraction = sc.deposition.fill_fraction;
  if (sc.particles.distribution != Size_distribution::mono) c.sizes = filling_spec(sc);
  return c;
}

}  // namespace silo::study
