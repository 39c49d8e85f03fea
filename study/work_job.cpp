#include "study/work_job.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "core/error.h"
#include "core/format.h"
#include "core/io/atomic_file.h"
#include "core/io/folder_lock.h"
#include "study/analysis_cache.h"
#include "study/labels.h"
#include "study/scene_io.h"

namespace silo::study {

namespace fs = std::filesystem;

Unit_scheduler::Unit_scheduler(std::vector<std::vector<std::size_t>> needs)
    : needs_(std::move(needs)), state_(needs_.size(), State::waiting) {
  for (std::size_t u = 0; u < needs_.size(); ++u)
    for (const std::size_t n : needs_[u])
      if (n >= needs_.size() || n == u)
        throw Error("unit " + std::to_string(u) + " needs unit " + std::to_string(n) + ", which it cannot");
}

std::optional<std::size_t> Unit_scheduler::next() {
  while (first_waiting_ < state_.size() && state_[first_waiting_] != State::waiting) ++first_waiting_;
  for (std::size_t u = first_waiting_; u < state_.size(); ++u) {
    if (state_[u] != State::waiting) continue;
    const bool ready =
        std::all_of(needs_[u].begin(), needs_[u].end(), [&](std::size_t n) { return state_[n] == State::done; });
    if (ready) {
      state_[u] = State::running;
      return u;
    }
  }
  return std::nullopt;
}

void Unit_scheduler::done(std::size_t unit) {
  if (unit >= state_.size() || state_[unit] != State::running)
    throw Error("unit " + std::to_string(unit) + " reported done but was not running");
  state_[unit] = State::done;
  ++finished_;
}

namespace {

[[noreturn]] void stopped_in(const fs::path& out) {
  throw Stopped("stopped; finished work is kept in " + out.string() + " (run the same command again to resume)");
}

// One discharge of a stored deposit; false if it stopped on request inside the
// discharge (then nothing of it is kept).
bool run_discharge_unit(const Study& st, std::size_t amplitude, std::size_t aperture, std::size_t deposit,
                        const Run_control& control) {
  try {
    run_one_discharge(st, amplitude, aperture, deposit, control.stop, control.writer);
    return true;
  } catch (const Interrupted&) {
    return false;
  }
}

// The study with every amplitude analysed by its unit (read back from OUT/analysis/)
// and, with figures, their list and captions (none drawn); with `write_structure`
// also the structure files.
Study analysed_study(const Study& planned, const Run_control& control, bool list_figures = true,
                     bool write_structure = false) {
  Study whole;
  whole.scene = planned.scene;
  whole.out = planned.out;
  Run_control quiet = control;  // every chain finished: its (empty) tapping task is not shown again
  quiet.progress = {};
  run_deposits(whole, quiet);  // reads (and writes) the ensemble's manifest
  analyse_study(whole, control, write_structure);
  if (list_figures && whole.scene.figures.enabled) write_study_figures(whole, {0, 1, false});
  return whole;
}

// Where the unit "report" leaves the viewer section of index.html for `finish`.
fs::path viewer_file(const Study& st) { return st.out / "analysis" / "viewer.html"; }

}  // namespace

Work_job recorded(Work_job job) {
  if (job.lock_folder.empty()) return job;
  const fs::path dir = job.lock_folder;
  job.prepare = [dir, f = std::move(job.prepare)] {
    const io::Folder_record record(dir, io::Folder_record::Mode::own);
    f();
  };
  job.run_unit = [dir, f = std::move(job.run_unit)](std::size_t u, const Run_control& control) {
    const io::Folder_record record(dir, io::Folder_record::Mode::own);
    f(u, control);
  };
  job.finish = [dir, f = std::move(job.finish)](const Run_control& control) {
    const io::Folder_record record(dir, io::Folder_record::Mode::own);
    f(control);
  };
  return job;
}

Work_job study_work_job(const Study& study, Study* finished) {
  // A scene from a file was validated when it loaded; one built or changed in code is here.
  if (!scene_is_validated(study.scene))
    validate_scene(study.scene, study.scene.run.name.empty() ? "scene" : study.scene.run.name);
  auto st = std::make_shared<Study>();
  st->scene = study.scene;
  st->out = study.out;
  plan_deposits(*st);  // the files the chains will store, where the schedule says so in advance
  const Scene& sc = st->scene;
  const auto replicas = static_cast<std::size_t>(sc.tapping.replicas);

  Work_job job;
  struct Unit {
    enum class Kind { chain, discharge, sequence, analysis, report, figures } kind;
    std::size_t index = 0, amplitude = 0, aperture = 0;
  };
  auto units = std::make_shared<std::vector<Unit>>();
  const auto add = [&](Unit u, std::string name, std::vector<std::size_t> needs, Work_job::Unit_progress progress) {
    units->push_back(u);
    job.units.push_back(std::move(name));
    job.needs.push_back(std::move(needs));
    job.progress.push_back(std::move(progress));
    return units->size() - 1;
  };

  // 1. Deposits: one unit per tapping chain, longest first (a tap costs more at a larger
  //    amplitude, docs/performance-tapping.md), so the cheap ones fill the end.
  const double chain_taps = static_cast<double>(sc.tapping.equilibration_taps + sc.tapping.production_taps);
  std::vector<Chain_id> chains = tapping_chains(sc);
  std::stable_sort(chains.begin(), chains.end(),
                   [](const Chain_id& a, const Chain_id& b) { return a.amplitude > b.amplitude; });
  std::vector<std::size_t> chain_unit(chains.size());  // by chain index = amplitude * replicas + replica
  for (const Chain_id& c : chains)
    chain_unit[c.index] =
        add({Unit::Kind::chain, c.index, 0, 0}, "chain " + chain_folder_name(c), {}, {"ensemble", "taps", chain_taps});

  // 2. Discharges: one unit per planned stored deposit and aperture, needing the chain
  //    that stores it. An amplitude whose chains decide what they store (plan_deposits
  //    lists nothing) is discharged by its analysis unit.
  std::vector<std::vector<std::size_t>> analysis_needs(st->amplitudes.size());
  for (std::size_t a = 0; a < st->amplitudes.size(); ++a) {
    const Amplitude_results& amp = st->amplitudes[a];
    for (std::size_t r = 0; r < replicas; ++r) analysis_needs[a].push_back(chain_unit[a * replicas + r]);
    const std::size_t per_chain = amp.deposit_files.size() / replicas;
    for (std::size_t d = 0; d < sc.container.apertures.size(); ++d) {
      const std::string task =
          "discharge " + amplitude_stem(amp.amplitude) + " D=" + format_double(sc.container.apertures[d]);
      for (std::size_t k = 0; k < amp.deposit_files.size(); ++k)
        analysis_needs[a].push_back(add({Unit::Kind::discharge, k, a, d}, task + " #" + std::to_string(k),
                                        {chain_unit[a * replicas + k / per_chain]}, {task, "discharges", 1}));
    }
    // 2b. discharge.mode = "sequence": one sequence of avalanches per stored deposit and aperture.
    if (sc.discharge.mode == Scene_discharge::Mode::sequence)
      for (std::size_t d = 0; d < sc.container.apertures.size(); ++d) {
        const std::string task =
            "sequences " + amplitude_stem(amp.amplitude) + " D=" + format_double(sc.container.apertures[d]);
        for (std::size_t k = 0; k < amp.deposit_files.size(); ++k)
          analysis_needs[a].push_back(add({Unit::Kind::sequence, k, a, d}, task + " #" + std::to_string(k),
                                          {chain_unit[a * replicas + k / per_chain]}, {task, "sequences", 1}));
      }
  }

  // 3-4b. Arches, discharges read back (or run), density maps and structure: one unit
  //    per amplitude, its result kept in OUT/analysis/ (study/analysis_cache.h).
  std::vector<std::size_t> analysed;
  for (std::size_t a = 0; a < st->amplitudes.size(); ++a)
    analysed.push_back(add({Unit::Kind::analysis, 0, a, 0}, "analysis " + amplitude_stem(st->amplitudes[a].amplitude),
                           analysis_needs[a], {"analysis", "amplitudes", 1}));

  // 5 and 8. The viewer section of index.html, and the figures in parts.
  add({Unit::Kind::report, 0, 0, 0}, "report", analysed, {"report and figures", "parts", 1});
  auto figure_parts = std::make_shared<std::size_t>(0);
  if (sc.figures.enabled) {
    *figure_parts = std::max<std::size_t>(2, 2 * st->amplitudes.size());
    for (std::size_t g = 0; g < *figure_parts; ++g)
      add({Unit::Kind::figures, g, 0, 0}, "figures " + std::to_string(g + 1) + "/" + std::to_string(*figure_parts),
          analysed, {"report and figures", "parts", 1});
  }

  job.lock_folder = st->out;
  job.prepare = [st] {
    io::remove_stale_temporaries(st->out);
    prepare_folder(*st);
  };
  job.run_unit = [st, units, figure_parts](std::size_t u, const Run_control& control) {
    const Unit& unit = units->at(u);
    switch (unit.kind) {
      case Unit::Kind::chain:
        run_tapping_chains(*st, {unit.index}, control);
        if (control.stop_requested()) stopped_in(st->out);
        break;
      case Unit::Kind::discharge:
        if (!run_discharge_unit(*st, unit.amplitude, unit.aperture, unit.index, control)) stopped_in(st->out);
        break;
      case Unit::Kind::sequence:
        try {
          run_one_sequence(*st, unit.amplitude, unit.aperture, unit.index, control.stop);
        } catch (const Interrupted&) {
          stopped_in(st->out);  // stopped inside the sequence: its .partial folder is run again on resume
        }
        break;
      case Unit::Kind::analysis: {
        Study one = *st;  // this amplitude's stored deposits and their manifest columns, from its chains
        read_amplitude_deposits(one, unit.amplitude);
        if (!read_analysis_cache(one, unit.amplitude)) analyse_amplitude(one, unit.amplitude, control);
        break;
      }
      case Unit::Kind::report:  // the costly part of index.html: finish writes the page once the figures are drawn
        io::create_folder(viewer_file(*st).parent_path());
        write_study_report_viewer(analysed_study(*st, control, false), viewer_file(*st));
        break;
      case Unit::Kind::figures: {
        Study whole = analysed_study(*st, control, false);
        write_study_figures(whole, {unit.index, *figure_parts, true}, control);
        break;
      }
    }
  };
  // 6-8. Chain statistics, summary.json and index.html, from the units' files.
  job.finish = [st, finished](const Run_control& control) {
    Study whole = analysed_study(*st, control, true, true);
    write_study_summary(whole);
    write_study_report(whole, viewer_file(whole));
    remove_analysis_caches(whole);
    if (finished) *finished = std::move(whole);
  };
  return recorded(std::move(job));
}

Work_job ensemble_work_job(const Ensemble_folder_options& options, Ensemble_folder_result* result) {
  auto o = std::make_shared<Ensemble_folder_options>(options);
  o->chains.clear();
  Work_job job;
  for (const Chain_id& c : ensemble_chains(o->amplitudes, o->replicas)) {
    job.units.push_back("chain " + chain_folder_name(c));
    job.needs.emplace_back();
  }
  auto taps_before = std::make_shared<std::int64_t>(0);
  job.lock_folder = o->out;
  job.prepare = [o, taps_before] { *taps_before = prepare_ensemble_folder(*o); };
  job.run_unit = [o](std::size_t u, const Run_control& control) {
    Ensemble_folder_options one = *o;
    one.chains = {u};
    run_ensemble_folder(one, control);
    if (control.stop_requested()) stopped_in(o->out);
  };
  job.finish = [o, result, taps_before](const Run_control& control) {
    *result = run_ensemble_folder(*o, control);
    std::int64_t taps = 0;
    for (const Chain_summary& c : result->chains) taps += c.taps_done;
    result->taps_this_run = taps - *taps_before;  // what the units of this job tapped
  };
  return recorded(std::move(job));
}

Work_job discharge_work_job(const std::vector<fs::path>& deposits, const fs::path& out_dir,
                            const Ensemble_discharge_options& options, std::vector<Discharge_record>* records) {
  if (!std::isfinite(options.aperture) || !(options.aperture > 0))
    throw Error("aperture " + format_double(options.aperture) + " must be a finite number > 0");
  struct Shared {
    std::vector<fs::path> deposits;
    fs::path out;
    Ensemble_discharge_options options;
    std::vector<std::string> names;
    std::vector<bool> existed;
  };
  auto s = std::make_shared<Shared>(Shared{deposits, out_dir, options, {}, {}});
  s->names = discharge_output_names(deposits, options.aperture);
  Work_job job;
  for (std::size_t k = 0; k < deposits.size(); ++k) {
    job.units.push_back("discharge " + deposits[k].string());
    job.needs.emplace_back();
  }
  job.lock_folder = out_dir;
  job.prepare = [s] {
    io::create_folder(s->out);
    io::remove_stale_temporaries(s->out);
    for (const auto& name : s->names) s->existed.push_back(fs::exists(s->out / name));
  };
  job.run_unit = [s](std::size_t k, const Run_control& control) {
    Ensemble_discharge_options o = s->options;
    if (!o.stop) o.stop = control.stop;
    try {
      discharge_one(s->deposits[k], s->out, s->names[k], o, k);
    } catch (const Interrupted&) {
      stopped_in(s->out);  // stopped inside the discharge: nothing of it is kept
    }
  };
  job.finish = [s, records](const Run_control& control) {
    *records = discharge_ensemble(s->deposits, s->out, s->options, control);
    for (std::size_t k = 0; k < records->size(); ++k) (*records)[k].resumed = s->existed[k];
  };
  return recorded(std::move(job));
}

}  // namespace silo::study
