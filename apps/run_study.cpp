// The study pipeline: stages in order, each one resumable (see run_study.h).
//
// Output folder:
//   scene.toml          the effective scene (a rerun with another scene is refused)
//   ensembles/          tapping ensembles (apps/ensemble_io.h layout); or deposits/ without tapping
//   discharges/A<A>/    discharged states and manifests per aperture (apps/discharge_io.h)
//   density/            density CSVs, clogged runs, before and after (CONTRACT columns + stage)
//   figures/            PNG and SVG figures of SPEC section 7
//   summary.json        per amplitude and aperture
//   index.html          the report
#include "apps/run_study.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "analysis/packing_fraction.h"
#include "apps/discharge_io.h"
#include "apps/ensemble_io.h"
#include "apps/progress.h"
#include "apps/stop_signal.h"
#include "core/check.h"
#include "core/error.h"
#include "core/io/atomic_file.h"
#include "core/io/csv.h"
#include "core/io/packing_io.h"
#include "core/io/scene_io.h"
#include "core/scenes.h"

namespace silo::app {

namespace fs = std::filesystem;

namespace {

std::string num(double v) { return io::format_double(v); }

Deposition_options engine_options(const Scene& sc) {
  Deposition_options o;
  o.delta = sc.deposition.delta;
  o.index = sc.deposition.index == Scene_deposition::Index::delaunay ? geo::Index_kind::delaunay : geo::Index_kind::grid;
  switch (sc.deposition.numeric) {
    case Scene_deposition::Numeric::filtered: o.numeric = geo::Numeric_mode::filtered; break;
    case Scene_deposition::Numeric::plain_double: o.numeric = geo::Numeric_mode::plain_double; break;
    case Scene_deposition::Numeric::extended: o.numeric = geo::Numeric_mode::extended; break;
  }
  o.seed = sc.run.seed;
  return o;
}

Filling_spec filling_of(const Scene& sc) {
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

// Rows of ensembles/manifest.csv grouped by amplitude, in file order.
void read_tapping_manifest(const fs::path& dir, Study& st) {
  const fs::path manifest = dir / "manifest.csv";
  std::istringstream in(io::read_file(manifest));
  std::string line;
  std::getline(in, line);
  const auto header = io::split_csv_line(line);
  auto col = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw Error(manifest.string() + ": no column '" + name + "'");
    return static_cast<std::size_t>(it - header.begin());
  };
  const std::size_t ca = col("amplitude"), cf = col("file"), cb = col("phi_bulk"), cg = col("phi_global");
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto f = io::split_csv_line(line);
    const double a = std::stod(f[ca]);
    auto it = std::find_if(st.amplitudes.begin(), st.amplitudes.end(),
                           [&](const Amplitude_results& r) { return r.amplitude == a; });
    if (it == st.amplitudes.end()) {
      st.amplitudes.push_back({});
      it = st.amplitudes.end() - 1;
      it->amplitude = a;
    }
    it->deposit_files.push_back(dir / f[cf]);
    it->phi_bulk.push_back(std::stod(f[cb]));
    it->phi_global.push_back(std::stod(f[cg]));
  }
}

void run_tapping(Study& st, int threads, bool quiet) {
  const Scene& sc = st.scene;
  Ensemble_folder_options eo;
  eo.out = st.out / "ensembles";
  eo.amplitudes = sc.tapping.amplitudes;
  eo.replicas = static_cast<int>(sc.tapping.replicas);
  eo.protocol.tap.mc_sweeps = static_cast<int>(sc.tapping.mc_sweeps);
  eo.protocol.tap.deposition = engine_options(sc);
  eo.protocol.equilibration_taps = sc.tapping.equilibration_taps;
  eo.protocol.production_taps = sc.tapping.production_taps;
  eo.protocol.save_every = sc.tapping.save_every;
  eo.protocol.seed = sc.run.seed;
  eo.start.n = static_cast<std::size_t>(sc.particles.count);
  eo.start.container.width = sc.container.width;
  eo.start.container.periodic = sc.container.periodic;
  eo.start.radius = sc.particles.radius;
  eo.start.fill_fraction = sc.deposition.fill_fraction;
  if (sc.particles.distribution != Scene_particles::Distribution::mono) eo.start.sizes = filling_of(sc);
  eo.start_description = "random filling";
  eo.threads = threads;
  eo.stop = &stop_flag();
  eo.quiet = quiet;
  const auto res = run_ensemble_folder(eo);
  if (!res.complete)
    throw Interrupted("silo run: stopped; finished work is kept in " + st.out.string() +
                      " (run the same command again to resume)");
  read_tapping_manifest(eo.out, st);
}

// Without tapping: `replicas` deposits from independent random fillings.
void run_plain_deposits(Study& st, int threads, bool quiet) {
  const Scene& sc = st.scene;
  const fs::path dir = st.out / "deposits";
  fs::create_directories(dir);
  const auto count = static_cast<std::size_t>(std::max<std::int64_t>(1, sc.tapping.replicas));
  Amplitude_results res;
  res.deposit_files.resize(count);
  for (std::size_t k = 0; k < count; ++k) {
    char name[64];
    std::snprintf(name, sizeof name, "deposit_%06zu.csv", k);
    res.deposit_files[k] = dir / name;
  }
  Progress bar("deposits", "deposits", static_cast<double>(count), quiet);
  std::size_t done = 0;
  std::string error;
#pragma omp parallel for schedule(dynamic) num_threads(threads > 0 ? threads : omp_get_max_threads())
  for (std::size_t k = 0; k < count; ++k) {
    if (fs::exists(res.deposit_files[k])) continue;
    try {
      Filling_spec f = filling_of(sc);
      f.seed = sc.run.seed * 1000003 + k;
      Packing p = make_filling(f);
      Deposition_options o = engine_options(sc);
      o.seed = f.seed;
      deposit(p, o);
      p.set_meta("seed", std::to_string(f.seed));
      io::write_packing(res.deposit_files[k], p);
    } catch (const std::exception& e) {
#pragma omp critical
      error = e.what();
    }
#pragma omp critical
    bar.update(static_cast<double>(++done));
  }
  bar.finish();
  if (!error.empty()) throw Error(error);
  st.amplitudes.push_back(std::move(res));
}

void load_deposits(Study& st) {
  for (auto& a : st.amplitudes) {
    a.deposits.resize(a.deposit_files.size());
    for (std::size_t k = 0; k < a.deposit_files.size(); ++k) a.deposits[k] = io::read_packing(a.deposit_files[k]);
    if (a.phi_bulk.empty()) {
      for (const auto& p : a.deposits) {
        a.phi_bulk.push_back(bulk_packing_fraction(p));
        a.phi_global.push_back(global_packing_fraction(p));
      }
    }
    a.arches_before.clear();
    for (const auto& p : a.deposits) a.arches_before.push_back(analysis::analyse_arches(p));
  }
}

std::string amplitude_label(double a) { return a > 0 ? "A" + num(a) : "deposits"; }

void run_discharges(Study& st, int threads, bool quiet) {
  const Scene& sc = st.scene;
  for (auto& a : st.amplitudes) {
    for (const double D : sc.container.apertures) {
      Amplitude_results::Aperture_results r;
      r.aperture = D;
      Ensemble_discharge_options o;
      o.aperture = D;
      o.engine = engine_options(sc);
      o.seed = sc.run.seed;
      o.threads = threads;
      Progress bar("discharge " + amplitude_label(a.amplitude) + " D=" + num(D), "discharges",
                   static_cast<double>(a.deposit_files.size()), quiet);
      o.progress = [&](std::size_t done, std::size_t) { bar.update(static_cast<double>(done)); };
      const fs::path dir = st.out / "discharges" / amplitude_label(a.amplitude);
      const auto records = discharge_ensemble(a.deposit_files, dir, o);
      bar.finish();
      for (const auto& rec : records) {
        r.discharged.push_back(io::read_packing(dir / rec.output_file));
        r.outcomes.push_back({rec.removed, rec.clogged});
        r.arches_after.push_back(analysis::analyse_arches(r.discharged.back()));
      }
      r.stats = discharge_statistics(r.outcomes);
      a.apertures.push_back(std::move(r));
    }
  }
}

struct Family_job {
  std::string stem;
  analysis::Density_parameters params;
};

std::vector<Family_job> family_jobs(const Scene_analysis& an, double aperture) {
  std::vector<Family_job> jobs;
  for (const auto& name : an.families) {
    analysis::Density_parameters p;
    p.family = analysis::parse_density_family(name);
    switch (p.family) {
      case analysis::Density_family::rings:
        p.rho = an.to_d(an.rho);
        jobs.push_back({name, p});
        break;
      case analysis::Density_family::cone_rings:
        p.rho = an.to_d(an.cone_rho);
        jobs.push_back({name, p});
        break;
      case analysis::Density_family::column:
        if (aperture <= 0) break;
        p.rho = an.to_d(an.column_rho);
        p.aperture = aperture;
        jobs.push_back({name, p});
        break;
      case analysis::Density_family::sectors:
      case analysis::Density_family::semicircle_sectors:
        for (const double dt : an.dtheta) {
          p.dtheta = dt;
          jobs.push_back({name + "_dtheta" + num(dt), p});
        }
        break;
    }
  }
  return jobs;
}

void run_density(Study& st) {
  const Scene& sc = st.scene;
  if (!sc.analysis) return;
  const Scene_analysis& an = *sc.analysis;
  const double scale = an.unit == Scene_analysis::Unit::au ? Scene_analysis::au_per_d : 1.0;
  const fs::path dir = st.out / "density";
  fs::create_directories(dir);
  for (auto& a : st.amplitudes) {
    const double H = an.height ? an.to_d(*an.height) : analysis::default_sampling_height(a.deposits);
    if (a.apertures.empty()) {
      // No discharge: the maps of the deposits alone.
      Amplitude_results::Aperture_results r;
      for (const auto& job : family_jobs(an, 0)) {
        const auto map = analysis::compute_density_map(a.deposits, job.params, H);
        const std::string file = amplitude_label(a.amplitude) + "_" + job.stem + ".csv";
        analysis::write_density_csv(dir / file, map, scale);
        r.density_csvs.push_back(file);
        r.density[job.stem] = {map, map};
      }
      a.apertures.push_back(std::move(r));
      continue;
    }
    for (auto& r : a.apertures) {
      std::vector<Packing> before, after;
      for (std::size_t k = 0; k < r.outcomes.size(); ++k)
        if (r.outcomes[k].clogged) {
          before.push_back(a.deposits[k]);
          after.push_back(r.discharged[k]);
        }
      if (before.empty()) continue;
      for (const auto& job : family_jobs(an, r.aperture)) {
        auto maps = analysis::compute_density_before_after(before, after, job.params, H);
        const std::string file = amplitude_label(a.amplitude) + "_D" + num(r.aperture) + "_" + job.stem + ".csv";
        analysis::write_density_csv(dir / file, maps, scale);
        r.density_csvs.push_back(file);
        r.density[job.stem] = std::move(maps);
      }
    }
  }
}

void record_scene(const Study& st) {
  const fs::path file = st.out / "scene.toml";
  const std::string text = io::scene_to_toml(st.scene);
  if (fs::exists(file)) {
    const Scene previous = io::load_scene(file);
    Scene mine = st.scene;
    mine.run.threads = previous.run.threads;  // the thread count does not change results
    if (!(previous == mine))
      throw Error(st.out.string() + ": holds a run of another scene (" + file.string() +
                  "); choose another --out or remove it");
  }
  io::write_file_atomically(file, text);
}

}  // namespace

void run_study(Study& st, int threads, bool quiet) {
  if (threads <= 0) threads = static_cast<int>(st.scene.run.threads);
  fs::create_directories(st.out);
  record_scene(st);
  install_stop_on_sigint();
  if (!st.scene.tapping.amplitudes.empty()) run_tapping(st, threads, quiet);
  else run_plain_deposits(st, threads, quiet);
  if (stop_flag().load()) throw Interrupted("silo run: stopped; run the same command again to resume");
  load_deposits(st);
  run_discharges(st, threads, quiet);
  run_density(st);
  if (st.scene.figures.enabled) write_study_figures(st);
  write_study_summary(st);
  write_study_report(st);
}

}  // namespace silo::app
