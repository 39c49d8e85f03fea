// The study pipeline: stages in order, each one resumable (see pipeline.h).
//
// Output folder:
//   scene.toml          the effective scene (a rerun with another scene is refused)
//   ensembles/          tapping ensembles (study/ensemble_folder.h layout)
//   discharges/A<A>/    discharged states and manifests per aperture (study/discharge_folder.h)
//   density/            density CSVs, clogged runs, before and after (columns of docs/formats.md + stage)
//   structure/          per-configuration structure and its distributions ([structure] only)
//   sequences/A<A>/     discharge.mode = "sequence": one folder of avalanches per deposit and aperture
//   figures/            PNG and SVG figures of docs/protocol.md section 7
//   summary.json        per amplitude and aperture
//   index.html          the report
#include "study/pipeline.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <numeric>
#include <optional>
#include <span>
#include <sstream>
#include <stdexcept>

#include "analysis/packing_fraction.h"
#include "core/check.h"
#include "core/discharge.h"
#include "core/error.h"
#include "core/format.h"
#include "core/io/atomic_file.h"
#include "core/io/folder_lock.h"
#include "core/io/packing_io.h"
#include "core/parallel.h"
#include "core/size_distributions.h"
#include "study/analysis_cache.h"
#include "study/ensemble_folder.h"
#include "study/job_runner.h"
#include "study/labels.h"
#include "study/manifest.h"
#include "study/scene_io.h"
#include "study/work_job.h"

namespace silo::study {

namespace fs = std::filesystem;

namespace {

// Rows of ensembles/manifest.csv grouped by amplitude, in file order.
void read_tapping_manifest(const fs::path& dir, Study& st) {
  const Csv_table t = Csv_table::read(dir / "manifest.csv");
  const std::size_t ca = t.column("amplitude"), cf = t.column("file"), cb = t.column("phi_bulk"),
                    cg = t.column("phi_global"), cr = t.column("replica"), ct = t.column("tap");
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double a = t.number(i, ca);
    auto it = std::find_if(st.amplitudes.begin(), st.amplitudes.end(),
                           [&](const Amplitude_results& r) { return r.amplitude == a; });
    if (it == st.amplitudes.end()) {
      st.amplitudes.push_back({});
      it = st.amplitudes.end() - 1;
      it->amplitude = a;
    }
    it->deposit_files.push_back(dir / t.text(i, cf));
    it->phi_bulk.push_back(t.number(i, cb));
    it->phi_global.push_back(t.number(i, cg));
    it->replicas.push_back(static_cast<int>(t.integer(i, cr)));
    it->taps.push_back(t.integer(i, ct));
  }
}

Ensemble_folder_options tapping_folder(const Study& st) {
  Ensemble_folder_options eo;
  eo.out = st.out / "ensembles";
  eo.amplitudes = st.scene.tapping.amplitudes;
  eo.replicas = static_cast<int>(st.scene.tapping.replicas);
  eo.protocol = ensemble_protocol(st.scene);
  eo.start = chain_start(st.scene);
  eo.start_description = "random filling";
  return eo;
}

[[noreturn]] void stopped(const Study& st) {
  throw Stopped("stopped; finished work is kept in " + st.out.string() + " (run the same command again to resume)");
}

Ensemble_discharge_options discharge_options(const Study& st, double aperture, double amplitude) {
  Ensemble_discharge_options o;
  o.aperture = aperture;
  o.engine = deposition_options(st.scene);
  o.seed = static_cast<std::uint64_t>(st.scene.run.seed);
  o.task = "discharge " + amplitude_stem(amplitude) + " D=" + format_double(aperture);
  return o;
}

fs::path discharge_dir(const Study& st, double amplitude) { return st.out / "discharges" / amplitude_stem(amplitude); }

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
          jobs.push_back({name + "_dtheta" + format_double(dt), p});
        }
        break;
    }
  }
  return jobs;
}

// "section.key" -> value of every line of a scene_to_toml text, in order.
std::vector<std::pair<std::string, std::string>> scene_keys(const std::string& toml) {
  std::vector<std::pair<std::string, std::string>> keys;
  std::istringstream in(toml);
  std::string line, section;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (line[0] == '[') {
      section = line.substr(line.find_first_not_of('['));
      section = section.substr(0, section.find(']'));
      continue;
    }
    const auto eq = line.find(" = ");
    if (eq == std::string::npos) continue;
    keys.emplace_back(section + "." + line.substr(0, eq), line.substr(eq + 3));
  }
  return keys;
}

// The first key whose value differs between two scenes, as "key 'K' was V, now W".
std::string first_difference(const Scene& was, const Scene& now) {
  const auto a = scene_keys(scene_to_toml(was)), b = scene_keys(scene_to_toml(now));
  for (const auto& [key, value] : b) {
    const auto it = std::find_if(a.begin(), a.end(), [&k = key](const auto& kv) { return kv.first == k; });
    if (it == a.end()) return "key '" + key + "' was not set, now " + excerpt(value);
    if (it->second != value) return "key '" + key + "' was " + excerpt(it->second) + ", now " + excerpt(value);
  }
  for (const auto& [key, value] : a)
    if (std::none_of(b.begin(), b.end(), [&k = key](const auto& kv) { return kv.first == k; }))
      return "key '" + key + "' was " + excerpt(value) + ", now not set";
  return "the scenes differ";
}

void record_scene(const Study& st) {
  const fs::path file = st.out / "scene.toml";
  const std::string text = scene_to_toml(st.scene);
  if (fs::exists(file)) {
    const Scene previous = load_scene(file);
    Scene mine = st.scene;
    mine.run.threads = previous.run.threads;  // the thread count does not change results
    // The structure stage reruns from the stored packings on every run: a finished study
    // may gain (or drop) its [structure] section.
    mine.structure = previous.structure;
    if (!(previous == mine))
      throw Error(st.out.string() + ": holds a run of another scene (" + first_difference(previous, mine) + " in " +
                  file.string() + "); choose another --out or remove it");
  }
  io::write_file_atomically(file, text);
}

}  // namespace

namespace {

// Stage 5 for one amplitude.
void run_amplitude_density(const Study& st, Amplitude_results& a, int threads) {
  const Scene& sc = st.scene;
  if (!sc.analysis) return;
  const Scene_analysis& an = *sc.analysis;
  const double scale = an.unit == Scene_analysis::Unit::au ? Scene_analysis::au_per_d : 1.0;
  const fs::path dir = st.out / "density";
  io::create_folder(dir);
  // Every family's accumulators are fed in one pass over the packings, read
  // one at a time from the folder (the maps are those of the packings in order).
  struct Family_maps {
    Family_job job;
    analysis::Density_accumulator before, after;
  };
  auto make_maps = [&](const Container& container, double H, double aperture) {
    std::vector<Family_maps> maps;
    for (auto& job : family_jobs(an, aperture)) {
      auto cells = analysis::make_density_cells(job.params, container, H);
      analysis::Density_accumulator before(job.params, container, H, cells);
      analysis::Density_accumulator after(job.params, container, H, std::move(cells));
      maps.push_back({std::move(job), std::move(before), std::move(after)});
    }
    return maps;
  };
  // The packings `files[k]` for k in `which`, read and counted in parallel, added in
  // order to the `stage` accumulator of every family.
  auto add_packings = [&](const std::vector<fs::path>& files, const std::vector<std::size_t>& which,
                          std::vector<Family_maps>& maps, analysis::Density_accumulator Family_maps::*stage) {
    std::vector<analysis::Density_accumulator*> accumulators;
    for (auto& m : maps) accumulators.push_back(&(m.*stage));
    analysis::accumulate_density(
        which.size(), [&](std::size_t k) { return io::read_packing(files[which[k]]); }, accumulators, threads);
  };
  if (a.deposit_files.empty()) return;
  const double H = an.height ? an.to_d(*an.height) : a.sampling_height;
  const Container container = io::read_packing(a.deposit_files.front()).container;
  if (a.apertures.empty()) {
    // No discharge: the maps of the deposits alone.
    auto maps = make_maps(container, H, 0);
    std::vector<std::size_t> all(a.deposit_files.size());
    std::iota(all.begin(), all.end(), std::size_t{0});
    add_packings(a.deposit_files, all, maps, &Family_maps::before);
    Amplitude_results::Aperture_results r;
    for (auto& m : maps) {
      const auto map = m.before.map();
      const std::string file = amplitude_stem(a.amplitude) + "_" + m.job.stem + ".csv";
      analysis::write_density_csv(dir / file, map, scale);
      r.density_csvs.push_back(file);
      r.density[m.job.stem] = {map, map};
    }
    a.apertures.push_back(std::move(r));
    return;
  }
  for (auto& r : a.apertures) {
    auto maps = make_maps(container, H, r.aperture);
    std::vector<std::size_t> clogged;
    for (std::size_t k = 0; k < r.outcomes.size(); ++k)
      if (r.outcomes[k].clogged) clogged.push_back(k);
    add_packings(a.deposit_files, clogged, maps, &Family_maps::before);
    add_packings(r.discharged_files, clogged, maps, &Family_maps::after);
    if (maps.empty() || maps.front().before.count() == 0) continue;
    for (auto& m : maps) {
      analysis::Density_before_after both{m.before.map(), m.after.map()};
      const std::string file =
          amplitude_stem(a.amplitude) + "_D" + format_double(r.aperture) + "_" + m.job.stem + ".csv";
      analysis::write_density_csv(dir / file, both, scale);
      r.density_csvs.push_back(file);
      r.density[m.job.stem] = std::move(both);
    }
  }
}

// Stage 3 for one amplitude.
void load_amplitude_deposits(Amplitude_results& a) {
  const bool measure = a.phi_bulk.empty();
  a.arches_before.clear();
  a.sampling_height = std::numeric_limits<double>::infinity();
  a.bed_heights.clear();
  a.chain_positions.clear();
  for (std::size_t k = 0; k < a.deposit_files.size(); ++k) {
    const auto& file = a.deposit_files[k];
    const Packing p = io::read_packing(file);
    if (measure) {
      a.phi_bulk.push_back(bulk_packing_fraction(p));
      a.phi_global.push_back(global_packing_fraction(p));
    }
    a.arches_before.push_back(analysis::summarize_arches(analysis::analyse_arches(p)));
    a.bed_heights.push_back(bed_height(p));
    // The lowest top over the deposits, as default_sampling_height of them all.
    a.sampling_height = std::min(a.sampling_height, analysis::default_sampling_height(std::span(&p, 1)));
    const auto r = static_cast<std::size_t>(a.replicas.at(k));
    if (r >= a.chain_positions.size()) a.chain_positions.resize(r + 1);
    try {
      a.chain_positions[r].add(p.x, p.y);
    } catch (const std::invalid_argument&) {
      throw Error(file.string() + ": " + std::to_string(p.size()) + " disks, unlike the chain's first deposit");
    }
  }
}

// Stage 4 for one amplitude.
void run_amplitude_discharges(const Study& st, Amplitude_results& a, const Run_control& c) {
  a.apertures.clear();
  for (const double D : st.scene.container.apertures) {
    Amplitude_results::Aperture_results r;
    r.aperture = D;
    const fs::path dir = discharge_dir(st, a.amplitude);
    // The arches of the outputs already on disk come from the packing the resume read
    // back (each was parsed twice); the others' are read from their files.
    std::vector<std::optional<analysis::Arch_summary>> arches(a.deposit_files.size());
    Ensemble_discharge_options o = discharge_options(st, D, a.amplitude);
    o.on_read_back = [&arches](std::size_t k, const Packing& p) {
      arches.at(k) = analysis::summarize_arches(analysis::analyse_arches(p));
    };
    const auto records = discharge_ensemble(a.deposit_files, dir, o, c);
    for (std::size_t k = 0; k < records.size(); ++k) {
      const auto& rec = records[k];
      r.discharged_files.push_back(dir / rec.output_file);
      r.outcomes.push_back({rec.removed, rec.clogged});
      r.arches_after.push_back(arches.at(k) ? *arches[k]
                                            : analysis::summarize_arches(analysis::analyse_arches(
                                                  io::read_packing(r.discharged_files.back()))));
    }
    r.stats = discharge_statistics(r.outcomes);
    a.apertures.push_back(std::move(r));
  }
}

bool sequence_mode(const Study& st) { return st.scene.discharge.mode == Scene_discharge::Mode::sequence; }

// Stage 4 for one amplitude, discharge.mode = "sequence": the sequences its units did
// not run (none when the deposits were planned), in parallel over its deposits.
void run_amplitude_sequences(const Study& st, std::size_t amplitude, const Run_control& c) {
  if (!sequence_mode(st)) return;
  const std::size_t deposits = st.amplitudes.at(amplitude).deposit_files.size();
  const std::size_t apertures = st.scene.container.apertures.size();
  std::atomic<bool> interrupted{false};
  run_jobs_in_parallel(deposits * apertures, c.threads, [&](std::size_t j) {
    if (interrupted || c.stop_requested()) return;
    try {
      run_one_sequence(st, amplitude, j / deposits, j % deposits, c.stop);
    } catch (const Interrupted&) {
      interrupted = true;
    }
  });
  if (interrupted || c.stop_requested()) stopped(st);
}

}  // namespace

int study_threads(const Study& st, const Run_control& control) {
  return control.threads > 0 ? control.threads : static_cast<int>(st.scene.run.threads);
}

void prepare_folder(const Study& st) {
  io::create_folder(st.out);
  record_scene(st);
}

void run_deposits(Study& st, const Run_control& control) {
  st.amplitudes.clear();
  Run_control c = control;
  c.threads = study_threads(st, control);
  const Ensemble_folder_result res = run_ensemble_folder(tapping_folder(st), c);
  if (!res.complete) stopped(st);
  read_tapping_manifest(st.out / "ensembles", st);
}

void analyse_chains(Study& st) {
  const fs::path phi_csv = st.out / "ensembles" / "phi_vs_tap.csv";
  std::optional<Csv_table> history;
  for (auto& a : st.amplitudes) {
    a.statistics = {};
    if (!history) history = Csv_table::read(phi_csv);
    const Csv_table& t = *history;
    const std::size_t ca = t.column("amplitude"), cr = t.column("replica"), ct = t.column("tap"),
                      cb = t.column("phi_bulk");
    Amplitude_input in;
    in.amplitude = a.amplitude;
    const auto replicas = static_cast<int>(st.scene.tapping.replicas);
    in.chains.resize(static_cast<std::size_t>(replicas));
    for (int r = 0; r < replicas; ++r) {
      in.chains[static_cast<std::size_t>(r)].replica = r;
      in.chains[static_cast<std::size_t>(r)].production_start = st.scene.tapping.equilibration_taps + 1;
    }
    // The production start each chain decided (equilibration = "auto"); ensembles
    // made before chains.csv followed the fixed schedule.
    const fs::path schedule = st.out / "ensembles" / "chains.csv";
    if (fs::exists(schedule)) {
      const Csv_table c = Csv_table::read(schedule);
      const std::size_t sa = c.column("amplitude"), sr = c.column("replica"), sp = c.column("production_start");
      for (std::size_t i = 0; i < c.size(); ++i) {
        if (c.number(i, sa) != a.amplitude) continue;
        const std::int64_t r = c.integer(i, sr);
        if (r < 0 || r >= replicas) throw Error(c.where(i) + ": replica " + c.text(i, sr) + " is not in the scene");
        in.chains[static_cast<std::size_t>(r)].production_start = c.integer(i, sp);
      }
    }
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (t.number(i, ca) != a.amplitude) continue;
      const std::int64_t r = t.integer(i, cr);
      if (r < 0 || r >= replicas) throw Error(t.where(i) + ": replica " + t.text(i, cr) + " is not in the scene");
      Chain_input& c = in.chains[static_cast<std::size_t>(r)];
      c.taps.push_back(static_cast<double>(t.integer(i, ct)));
      c.phi_bulk.push_back(t.number(i, cb));
    }
    in.names = {"phi_bulk", "phi_global", "bed_height", "fraction_in_arches"};
    in.stored.assign(in.names.size(), std::vector<std::vector<double>>(in.chains.size()));
    in.avalanches.assign(a.apertures.size(), std::vector<std::vector<double>>(in.chains.size()));
    for (std::size_t k = 0; k < a.deposit_files.size(); ++k) {
      const auto r = static_cast<std::size_t>(a.replicas.at(k));
      if (r >= in.chains.size()) throw Error(a.deposit_files[k].string() + ": replica out of range");
      in.stored[0][r].push_back(a.phi_bulk[k]);
      in.stored[1][r].push_back(a.phi_global[k]);
      in.stored[2][r].push_back(a.bed_heights.at(k));
      in.stored[3][r].push_back(k < a.arches_before.size() ? a.arches_before[k].fraction_in_arches : NAN);
      for (std::size_t ap = 0; ap < a.apertures.size(); ++ap)
        if (k < a.apertures[ap].outcomes.size())
          in.avalanches[ap][r].push_back(static_cast<double>(a.apertures[ap].outcomes[k].removed));
    }
    for (std::size_t r = 0; r < in.chains.size() && r < a.chain_positions.size(); ++r)
      in.chains[r].positions = a.chain_positions[r];
    a.statistics = amplitude_statistics(in);
  }
}

std::vector<std::string> study_warnings(const Study& st) {
  std::vector<std::string> out;
  for (const auto& a : st.amplitudes) out.insert(out.end(), a.statistics.warnings.begin(), a.statistics.warnings.end());
  return out;
}

void run_study(Study& st, const Run_control& control) {
  // The units of the study on the threads of this process (study/job_runner.h): one
  // run per folder (the job locks it before it touches anything, and clears the
  // temporary files of a killed run). The job checks the scene whole before it is
  // planned, so nothing is written for a refused scene.
  Work_job job = study_work_job(st, &st);
  job.threads = study_threads(st, control);
  run_job(job, control);
}

void analyse_amplitude(Study& st, std::size_t amplitude, const Run_control& control) {
  Amplitude_results& a = st.amplitudes.at(amplitude);
  Run_control c = control;
  c.threads = study_threads(st, control);
  load_amplitude_deposits(a);
  if (control.stop_requested()) stopped(st);
  run_amplitude_discharges(st, a, c);
  if (control.stop_requested()) stopped(st);
  run_amplitude_sequences(st, amplitude, c);
  run_amplitude_density(st, a, c.threads);
  if (control.stop_requested()) stopped(st);
  a.structure_rows = run_amplitude_structure(st, a, c.threads);
  write_analysis_cache(st, amplitude);
}

void analyse_study(Study& st, const Run_control& control, bool write_structure) {
  for (std::size_t k = 0; k < st.amplitudes.size(); ++k) {
    if (control.stop_requested()) stopped(st);
    if (!read_analysis_cache(st, k)) analyse_amplitude(st, k, control);
  }
  analyse_chains(st);
  read_study_sequences(st);
  if (write_structure) {
    std::vector<Structure_rows> rows;
    for (const auto& a : st.amplitudes) rows.push_back(a.structure_rows);
    write_structure_files(st, rows);
  }
}

void read_amplitude_deposits(Study& st, std::size_t amplitude) {
  Amplitude_results& a = st.amplitudes.at(amplitude);
  const Ensemble_folder_options folder = tapping_folder(st);
  const std::vector<fs::path> planned = std::move(a.deposit_files);
  a.deposit_files.clear();
  a.phi_bulk.clear();
  a.phi_global.clear();
  a.replicas.clear();
  a.taps.clear();
  // Each finished chain's checkpoint records the taps it stored and the values
  // ensembles/manifest.csv copies.
  for (const Chain_id& c : ensemble_chains({a.amplitude}, folder.replicas)) {
    const Chain_state s = finished_chain_state(folder, c);
    for (const std::int64_t tap : s.stored) {
      const Tap_record& r = s.history.at(static_cast<std::size_t>(tap));
      a.deposit_files.push_back(folder.out / chain_folder_name(c) / deposit_file_name(tap));
      a.phi_bulk.push_back(r.phi_bulk);
      a.phi_global.push_back(r.phi_global);
      a.replicas.push_back(c.replica);
      a.taps.push_back(tap);
    }
  }
  if (!planned.empty() && planned != a.deposit_files)
    throw Error(amplitude_name(a.amplitude) + ": " + std::to_string(a.deposit_files.size()) +
                " stored deposits in the chains' records, unlike the " + std::to_string(planned.size()) + " planned");
}

std::vector<Chain_id> tapping_chains(const Scene& scene) {
  return ensemble_chains(scene.tapping.amplitudes, static_cast<int>(scene.tapping.replicas));
}

bool run_tapping_chains(const Study& st, const std::vector<std::size_t>& chains, const Run_control& control) {
  if (chains.empty()) throw Error("no tapping chain selected");
  Ensemble_folder_options eo = tapping_folder(st);
  eo.chains = chains;
  Run_control c = control;
  c.threads = study_threads(st, control);
  const Ensemble_folder_result res = run_ensemble_folder(eo, c);
  if (control.stop_requested()) stopped(st);
  return res.complete;
}

Discharge_record run_one_discharge(const Study& st, std::size_t amplitude, std::size_t aperture, std::size_t deposit,
                                   const std::atomic<bool>* stop, io::Background_writer* writer) {
  if (amplitude >= st.amplitudes.size())
    throw Error("amplitude index " + std::to_string(amplitude) + " out of range (run_deposits first)");
  if (aperture >= st.scene.container.apertures.size())
    throw Error("aperture index " + std::to_string(aperture) + " out of range");
  const Amplitude_results& a = st.amplitudes[amplitude];
  if (deposit >= a.deposit_files.size()) throw Error("deposit index " + std::to_string(deposit) + " out of range");
  const double D = st.scene.container.apertures[aperture];
  const fs::path dir = discharge_dir(st, a.amplitude);
  io::create_folder(dir);
  const std::vector<std::string> names = discharge_output_names(a.deposit_files, D);
  Ensemble_discharge_options o = discharge_options(st, D, a.amplitude);
  o.stop = stop;
  o.writer = writer;
  return discharge_one(a.deposit_files[deposit], dir, names[deposit], o, deposit);
}

fs::path sequence_folder(const Study& st, std::size_t amplitude, std::size_t aperture, std::size_t deposit) {
  const Amplitude_results& a = st.amplitudes.at(amplitude);
  const double D = st.scene.container.apertures.at(aperture);
  std::string name = discharge_output_names(a.deposit_files, D).at(deposit);  // X.discharge-D<D>.packing
  const std::string from = ".discharge-D", ext = ".packing";
  if (name.size() > ext.size() && name.compare(name.size() - ext.size(), ext.size(), ext) == 0)
    name.resize(name.size() - ext.size());
  if (const auto at = name.rfind(from); at != std::string::npos) name.replace(at, from.size(), ".sequence-D");
  return st.out / "sequences" / amplitude_stem(a.amplitude) / name;
}

void run_one_sequence(const Study& st, std::size_t amplitude, std::size_t aperture, std::size_t deposit,
                      const std::atomic<bool>* stop) {
  if (!sequence_mode(st)) throw Error("run_one_sequence: the scene's discharge.mode is not \"sequence\"");
  if (amplitude >= st.amplitudes.size())
    throw Error("amplitude index " + std::to_string(amplitude) + " out of range (run_deposits first)");
  const Amplitude_results& a = st.amplitudes[amplitude];
  if (aperture >= st.scene.container.apertures.size())
    throw Error("aperture index " + std::to_string(aperture) + " out of range");
  if (deposit >= a.deposit_files.size()) throw Error("deposit index " + std::to_string(deposit) + " out of range");
  const fs::path dir = sequence_folder(st, amplitude, aperture, deposit);
  if (fs::exists(dir / "avalanches.csv")) return;  // finished: renamed into place whole
  fs::path partial = dir;
  partial += ".partial";
  // A killed run's sequence: run again from its deposit. Only what the study recorded is
  // removed; a file of someone else's in the way is named.
  io::remove_recorded_tree(partial, true);
  io::remove_recorded_tree(dir, true);
  io::create_folder(partial);
  const Scene& sc = st.scene;
  Avalanche_run run;
  Sequence_options& o = run.options;
  o.aperture = sc.container.apertures[aperture];
  o.unclog.kind = sc.discharge.unclog;
  o.unclog.amplitude = sc.discharge.unclog_amplitude;
  o.unclog.radius = sc.discharge.unclog_radius;
  o.unclog.mc_sweeps = static_cast<int>(sc.tapping.mc_sweeps);
  o.max_clogs = sc.discharge.max_avalanches;
  o.seed = discharge_seed(static_cast<std::uint64_t>(sc.run.seed), deposit);
  o.deposition = deposition_options(sc);
  o.deposition.stop = stop;
  run.source = a.deposit_files[deposit].lexically_relative(st.out).generic_string();
  run.save_states = true;
  Packing p = io::read_packing(a.deposit_files[deposit]);
  run_avalanche_folder(p, run, partial);
  io::rename_recorded_folder(partial, dir);
}

void read_study_sequences(Study& st) {
  if (!sequence_mode(st)) return;
  for (std::size_t ai = 0; ai < st.amplitudes.size(); ++ai) {
    Amplitude_results& a = st.amplitudes[ai];
    std::vector<double> d, mean, sem, mean_c, sem_c;
    for (std::size_t di = 0; di < a.apertures.size(); ++di) {
      Amplitude_results::Aperture_results::Sequences s;
      Sequence_pool pool;
      for (std::size_t k = 0; k < a.deposit_files.size(); ++k) {
        s.folders.push_back(sequence_folder(st, ai, di, k));
        const fs::path csv = s.folders.back() / "avalanches.csv";
        if (!fs::exists(csv))
          throw Error(s.folders.back().string() + ": the sequence has not finished (run the same command again)");
        s.rows.push_back(read_avalanches_csv(csv));
        pool.add(s.rows.back());
      }
      s.statistics = analysis::sequence_statistics(pool.sample, static_cast<std::uint64_t>(st.scene.run.seed));
      s.arches = analysis::arch_distributions(pool.clogs);
      d.push_back(a.apertures[di].aperture);
      mean.push_back(s.statistics.mean_size);
      sem.push_back(s.statistics.sem);
      mean_c.push_back(s.statistics.mean_size_censored);
      sem_c.push_back(s.statistics.mean_size_censored_error);
      a.apertures[di].sequences = std::move(s);
    }
    a.clogging_fit = analysis::fit_clogging(d, mean, sem);
    a.clogging_fit_censored = analysis::fit_clogging(d, mean_c, sem_c);
  }
}

void plan_deposits(Study& st) {
  const Scene& sc = st.scene;
  st.amplitudes.clear();
  const Ensemble_protocol protocol = tapping_folder(st).protocol;
  // Stored deposits in all (the fixed schedule stores every save_every-th production tap).
  const double stored = static_cast<double>(sc.tapping.amplitudes.size()) *
                        static_cast<double>(std::max<std::int64_t>(1, sc.tapping.replicas)) *
                        static_cast<double>(protocol.production_taps / std::max<std::int64_t>(1, protocol.save_every));
  const bool known = protocol.is_fixed_schedule() && stored <= static_cast<double>(max_planned_deposits);
  for (const double a : sc.tapping.amplitudes) {
    Amplitude_results res;
    res.amplitude = a;
    if (!known) {  // the chains decide what they store (or too many to list): nothing planned
      st.amplitudes.push_back(std::move(res));
      continue;
    }
    for (const Chain_id& c : ensemble_chains({a}, static_cast<int>(sc.tapping.replicas)))
      for (std::int64_t t = 0; t <= protocol.total_taps(); ++t)
        if (protocol.is_stored_tap(t))
          res.deposit_files.push_back(st.out / "ensembles" / (chain_folder_name(c) + "/" + deposit_file_name(t)));
    st.amplitudes.push_back(std::move(res));
  }
}

}  // namespace silo::study
