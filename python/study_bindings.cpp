// The study layer from Python: scenes (silo.Scene, silo.load_scene) and
// silo.run, which is the pipeline of `silo run` (study/pipeline.h run_study)
// with the same files, byte for byte, and its results as NumPy arrays and
// dicts (silo.Study).
//
// silo.run runs the pipeline on a worker thread while the calling thread waits
// for its progress events with the GIL released, hands them to the Python
// callback, and runs Python's signal handlers in between. So the callback always
// runs in the caller's thread, never concurrently, and Ctrl-C (or an exception
// raised by the callback) asks the pipeline to stop at its next safe point
// (study/run_control.h): finished work stays on disk, the exception reaches the
// caller once the worker has stopped, and the same call again resumes.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>
#include <vector>

#include "core/error.h"
#include "core/io/packing_io.h"
#include "core/validate.h"
#include "python/docstrings.h"
#include "python/glue.h"
#include "study/analysis_cache.h"
#include "study/pipeline.h"
#include "study/scene_io.h"
#include "study/sweep.h"

namespace py = pybind11;
using namespace pybind11::literals;

namespace silo::python {
namespace {

// Progress events from the pipeline's threads to the caller's thread.
class Event_queue {
 public:
  void push(const study::Progress_event& event) {
    {
      std::lock_guard lock(mutex_);
      events_.push_back(event);
    }
    ready_.notify_one();
  }
  void close() {
    {
      std::lock_guard lock(mutex_);
      closed_ = true;
    }
    ready_.notify_one();
  }
  // Waits up to `timeout` for events; moves them into `out`. True once the
  // queue is closed and every event has been taken.
  bool take(std::vector<study::Progress_event>& out, std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    ready_.wait_for(lock, timeout, [this] { return closed_ || !events_.empty(); });
    out.assign(events_.begin(), events_.end());
    events_.clear();
    return closed_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<study::Progress_event> events_;
  bool closed_ = false;
};

const char* kind_name(study::Progress_event::Kind kind) {
  switch (kind) {
    case study::Progress_event::Kind::start: return "start";
    case study::Progress_event::Kind::advance: return "advance";
    case study::Progress_event::Kind::finish: return "finish";
    case study::Progress_event::Kind::cancel: return "cancel";
  }
  return "advance";
}

py::dict event_dict(const study::Progress_event& e) {
  return py::dict("kind"_a = kind_name(e.kind), "task"_a = e.task, "unit"_a = e.unit, "done"_a = e.done,
                  "total"_a = e.total, "note"_a = e.note);
}

// A Scene, or the path of a scene file (str or os.PathLike).
study::Scene scene_argument(const py::object& scene) {
  if (py::isinstance<study::Scene>(scene)) return scene.cast<study::Scene>();
  if (py::isinstance<py::str>(scene) || py::hasattr(scene, "__fspath__")) {
    const std::filesystem::path path = py::module_::import("os").attr("fspath")(scene).cast<std::string>();
    Released_call release;
    return study::load_scene(path);
  }
  throw Error("scene: expected a silo.Scene or the path of a scene file, got " +
              py::str(py::type::of(scene).attr("__name__")).cast<std::string>());
}

// The pipeline's error with the output folder named as silo.run's `out`, not as the
// command line's --out (the same class: File_error stays an OSError).
[[noreturn]] void rethrow_in_python_terms(const std::exception_ptr& failure) {
  try {
    std::rethrow_exception(failure);
  } catch (const Error& e) {
    std::string message = e.what();
    bool changed = false;
    for (std::size_t at; (at = message.find("choose another --out")) != std::string::npos; changed = true)
      message.replace(at, 20, "choose another out");
    if (!changed) throw;
    if (const auto* file = dynamic_cast<const File_error*>(&e)) throw File_error(message, file->error_number());
    throw Error(message);
  }
}

// A sweep run by silo.run (study/sweep.h): its folder and every point's study.
struct Sweep_result {
  study::Sweep sweep;
  std::filesystem::path out;
  std::vector<std::shared_ptr<study::Study>> studies;  // one per point, in sweep.json's order
};

// Runs `body` on a worker thread while this thread hands its progress events to
// `progress` and runs Python's signal handlers; rethrows the worker's error or the
// Python one (which stopped the worker at its next safe point).
void run_on_worker(const py::object& progress, int threads,
                   const std::function<void(const study::Run_control&)>& body) {
  std::atomic<bool> stop{false};
  Event_queue queue;
  study::Run_control control;
  control.threads = threads;
  control.stop = &stop;
  control.progress = [&queue](const study::Progress_event& e) { queue.push(e); };
  std::exception_ptr failure;
  std::optional<py::error_already_set> python_error;
  std::thread worker([&] {
    try {
      body(control);
    } catch (...) {
      failure = std::current_exception();
    }
    queue.close();
  });
  // Until the worker has finished, nothing here may throw: the thread must be joined.
  for (bool closed = false; !closed;) {
    std::vector<study::Progress_event> events;
    {
      py::gil_scoped_release release;
      closed = queue.take(events, std::chrono::milliseconds(50));
      if (exit_registry().exiting) stop = true;
    }
    if (python_error) continue;  // stopping: drain the events, call nothing more
    try {
      if (!progress.is_none())
        for (const auto& e : events) progress(event_dict(e));
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    } catch (py::error_already_set& e) {
      python_error.emplace(std::move(e));
      stop = true;
    } catch (...) {
      python_error.emplace();  // not reached: the calls above raise only Python errors
      stop = true;
    }
  }
  worker.join();
  if (python_error) {
    if (failure) {
      // The pipeline's own message says where the finished work is.
      try {
        std::rethrow_exception(failure);
      } catch (const std::exception& e) {
        if (py::hasattr(python_error->value(), "add_note"))
          python_error->value().attr("add_note")(std::string("silo.run: ") + e.what());
      }
    }
    throw std::move(*python_error);
  }
  if (failure && exit_registry().exiting) throw Interpreter_exit();
  if (failure) rethrow_in_python_terms(failure);
}

py::object run_command(const py::object& scene, const std::optional<std::filesystem::path>& out,
                       const py::object& progress, const py::object& threads_arg) {
  const std::int64_t threads = int64_argument(threads_arg, "threads");
  require_thread_count(threads, "threads");  // the bound of --threads
  const Call_in_flight in_flight;
  if (!progress.is_none() && !PyCallable_Check(progress.ptr()))
    throw Error("progress: expected a callable or None, got " +
                py::str(py::type::of(progress).attr("__name__")).cast<std::string>());
  // A scene file with [[sweep]] tables is a sweep: every point's study, then the comparison.
  std::optional<study::Sweep> sweep;
  if (!py::isinstance<study::Scene>(scene) && (py::isinstance<py::str>(scene) || py::hasattr(scene, "__fspath__"))) {
    const std::filesystem::path path = py::module_::import("os").attr("fspath")(scene).cast<std::string>();
    Released_call release;
    sweep = study::load_sweep(path);
  }
  if (sweep) {
    auto result = std::make_shared<Sweep_result>();
    result->sweep = std::move(*sweep);
    result->out = out ? *out : std::filesystem::path("out") / result->sweep.name;
    std::vector<study::Study> finished;
    run_on_worker(progress, static_cast<int>(threads), [&](const study::Run_control& control) {
      study::run_sweep(result->sweep, result->out, control, &finished);
    });
    for (auto& st : finished) result->studies.push_back(std::make_shared<study::Study>(std::move(st)));
    return py::cast(result);
  }
  auto st = std::make_shared<study::Study>();
  st->scene = scene_argument(scene);
  // The default of `silo run`: out/<scene name>.
  if (!out && st->scene.run.name.empty()) throw Error("out: the scene has no run.name, so give the output folder");
  st->out = out ? *out : std::filesystem::path("out") / st->scene.run.name;
  run_on_worker(progress, static_cast<int>(threads),
                [&](const study::Run_control& control) { study::run_study(*st, control); });
  return py::cast(st);
}

// A JSON file of an output folder, as Python values.
py::object json_file(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw File_error(file.string() + ": cannot be read", ENOENT);
  std::stringstream text;
  text << in.rdbuf();
  return to_python(nlohmann::json::parse(text.str()));
}

// The density maps as the CSV's columns, lengths in the scene's unit.
double length_scale(const study::Scene& scene) {
  return scene.analysis && scene.analysis->unit == study::Scene_analysis::Unit::au ? study::Scene_analysis::au_per_d
                                                                                   : 1.0;
}

// A structure ensemble (structure/configurations.csv's values, per region): the
// per-configuration series as arrays, the counts and the local_phi histogram.
py::dict ensemble_dict(const analysis::Structure_ensemble& e) {
  py::dict regions;
  for (const analysis::Structure_region r : analysis::structure_regions) {
    const analysis::Structure_region_statistics& s = e.region(r);
    const analysis::Histogram& h = s.local_phi;
    regions[py::str(std::string(analysis::region_name(r)))] = py::dict(
        "disks"_a = s.disks, "contacts"_a = s.contacts, "mean_coordination"_a = array_copy(s.mean_coordination),
        "psi6_mean"_a = array_copy(s.psi6_mean), "mean_local_phi"_a = array_copy(s.mean_local_phi),
        "phi"_a = array_copy(s.phi), "anisotropy"_a = array_copy(s.anisotropy),
        "fabric_major"_a = array_copy(s.fabric_major),
        "coordination_counts"_a =
            array_copy(std::vector<std::int64_t>(s.coordination_counts.begin(), s.coordination_counts.end())),
        "local_phi_histogram"_a =
            py::dict("lo"_a = h.lo, "hi"_a = h.hi,
                     "counts"_a = array_copy(std::vector<std::int64_t>(h.counts.begin(), h.counts.end())),
                     "below"_a = h.below, "above"_a = h.above));
  }
  return py::dict("configurations"_a = e.configurations, "psi6_global"_a = array_copy(e.psi6_global),
                  "regions"_a = regions);
}

py::object optional_ensemble(const std::optional<analysis::Structure_ensemble>& e) {
  return e ? py::object(ensemble_dict(*e)) : py::object(py::none());
}

py::list results_of(const study::Study& st) {
  const double scale = length_scale(st.scene);
  py::list amplitudes;
  for (const auto& a : st.amplitudes) {
    py::dict entry;
    entry["amplitude"] = a.amplitude;
    entry["deposit_files"] = py::cast(a.deposit_files);
    entry["phi_bulk"] = array_copy(a.phi_bulk);
    entry["phi_global"] = array_copy(a.phi_global);
    std::vector<double> arches_before;
    for (const auto& r : a.arches_before) arches_before.push_back(r.fraction_in_arches);
    entry["fraction_in_arches"] = array_copy(arches_before);
    py::list apertures;
    py::dict plain_density;  // the maps of the deposits when the scene has no discharge
    for (const auto& r : a.apertures) {
      if (r.outcomes.empty()) {
        for (const auto& [stem, maps] : r.density) plain_density[py::str(stem)] = table_dict(maps.before, scale);
        continue;
      }
      py::dict d;
      d["aperture"] = r.aperture;
      std::vector<std::int64_t> removed, blocking;
      std::vector<bool> clogged;
      std::vector<double> arches_after;
      for (std::size_t k = 0; k < r.outcomes.size(); ++k) {
        removed.push_back(static_cast<std::int64_t>(r.outcomes[k].removed));
        clogged.push_back(r.outcomes[k].clogged);
        const auto& arches = r.arches_after[k];
        arches_after.push_back(arches.fraction_in_arches);
        blocking.push_back(arches.blocking_size ? static_cast<std::int64_t>(*arches.blocking_size) : 0);
      }
      d["removed"] = array_copy(removed);
      py::array_t<bool> clogged_array(static_cast<py::ssize_t>(clogged.size()));
      for (std::size_t k = 0; k < clogged.size(); ++k) clogged_array.mutable_data()[k] = clogged[k];
      d["clogged"] = clogged_array;
      d["fraction_in_arches_after"] = array_copy(arches_after);
      d["blocking_arch_size"] = array_copy(blocking);
      d["clogging_fraction"] = r.stats.clogging_fraction;
      py::dict density;
      for (const auto& [stem, maps] : r.density)
        density[py::str(stem)] =
            py::dict("before"_a = table_dict(maps.before, scale), "after"_a = table_dict(maps.after, scale));
      d["density"] = density;
      d["density_csvs"] = py::cast(r.density_csvs);
      d["structure_before"] = optional_ensemble(r.structure_before);
      d["structure_after"] = optional_ensemble(r.structure_after);
      apertures.append(d);
    }
    entry["apertures"] = apertures;
    if (!plain_density.empty()) entry["density"] = plain_density;
    entry["structure"] = optional_ensemble(a.structure);
    amplitudes.append(entry);
  }
  return amplitudes;
}

const study::Amplitude_results& amplitude_at(const study::Study& st, std::size_t amplitude) {
  if (amplitude >= st.amplitudes.size())
    throw Error("amplitude = " + std::to_string(amplitude) + " is not an index of the study's " +
                std::to_string(st.amplitudes.size()) + " amplitudes");
  return st.amplitudes[amplitude];
}

// The stored packings of `files` (they stay on disk during the run: study/pipeline.h).
std::vector<Packing> read_packings(const std::vector<std::filesystem::path>& files) {
  Released_call release;
  std::vector<Packing> packings;
  packings.reserve(files.size());
  for (const auto& f : files) packings.push_back(io::read_packing(f));
  return packings;
}

// A Study pickled: its scene, folder, figures and each amplitude's results as the
// bytes of its analysis file (study/analysis_cache.h), so nothing is run again.
py::tuple study_state(const study::Study& st) {
  py::list amplitudes;
  for (std::size_t k = 0; k < st.amplitudes.size(); ++k) {
    std::vector<std::string> files;
    for (const auto& f : st.amplitudes[k].deposit_files) files.push_back(f.string());
    amplitudes.append(
        py::make_tuple(st.amplitudes[k].amplitude, files, py::bytes(study::encode_analysis(st, k))));
  }
  return py::make_tuple(study::scene_to_toml(st.scene), st.out.string(), st.figures, st.captions, amplitudes);
}

std::shared_ptr<study::Study> study_from_state(const py::tuple& state) {
  if (state.size() != 5) throw Error("Study pickle: expected 5 fields, got " + std::to_string(state.size()));
  auto st = std::make_shared<study::Study>();
  st->scene = study::parse_scene(state[0].cast<std::string>(), "pickle");
  st->out = state[1].cast<std::string>();
  st->figures = state[2].cast<std::vector<std::string>>();
  st->captions = state[3].cast<std::map<std::string, std::string>>();
  for (const py::handle item : state[4].cast<py::list>()) {
    const auto entry = item.cast<py::tuple>();
    study::Amplitude_results a;
    a.amplitude = entry[0].cast<double>();
    for (const auto& f : entry[1].cast<std::vector<std::string>>()) a.deposit_files.emplace_back(f);
    st->amplitudes.push_back(std::move(a));
    if (!study::decode_analysis(*st, st->amplitudes.size() - 1, std::string(entry[2].cast<py::bytes>()), "pickle"))
      throw Error("Study pickle: the results of amplitude " + std::to_string(st->amplitudes.size() - 1) +
                  " are not of this scene or of this version");
  }
  return st;
}

}  // namespace

void bind_study(py::module_& m) {
  namespace doc = silo::python::doc;
  py::class_<study::Scene> scene_class(m, "Scene", doc::scene);
  scene_class
      .def_static(
          "from_toml",
          [](const std::string& text, const std::string& source) { return study::parse_scene(text, source); }, "text"_a,
          "source"_a = "<scene>", doc::scene_from_toml)
      .def("to_toml", &study::scene_to_toml, doc::scene_to_toml)
      .def_property_readonly(
          "name", [](const study::Scene& s) { return s.run.name; }, doc::scene_name)
      .def("__eq__", [](const study::Scene& a, const study::Scene& b) { return a == b; })
      .def("__repr__",
           [](const study::Scene& s) {
             return "<silo.Scene " + s.run.name + ": " + std::to_string(s.particles.count) + " disks, " +
                    std::to_string(s.tapping.amplitudes.size()) + " amplitudes, " +
                    std::to_string(s.container.apertures.size()) + " apertures>";
           })
      .def("__reduce__",
           [](const study::Scene& s) {
             return py::make_tuple(py::module_::import("silo").attr("_scene_from_toml"), py::make_tuple(study::scene_to_toml(s)));
           });
  m.def(
      "_scene_from_toml", [](const std::string& text) { return study::parse_scene(text, "pickle"); }, "text"_a,
      "A Scene from its scene file's text (what a pickled Scene holds).");
  forbid_new(scene_class, "use silo.load_scene, silo.Scene.from_dict or silo.Scene.from_toml");
  m.def(
      "load_scene",
      [](const std::filesystem::path& path) {
        Released_call release;
        return study::load_scene(path);
      },
      "path"_a, doc::load_scene);

  py::class_<study::Study, std::shared_ptr<study::Study>> study_class(m, "Study", doc::study);
  study_class
      .def_property_readonly(
          "scene", [](const study::Study& st) { return st.scene; }, doc::study_scene)
      .def_property_readonly(
          "out", [](const study::Study& st) { return st.out; }, doc::study_out)
      .def_property_readonly(
          "summary", [](const study::Study& st) { return json_file(st.out / "summary.json"); }, doc::study_summary)
      .def_property_readonly(
          "figures",
          [](const study::Study& st) {
            std::vector<std::filesystem::path> files;
            for (const auto& f : st.figures) files.push_back(st.out / "figures" / f);
            return files;
          },
          doc::study_figures)
      .def_property_readonly("results", &results_of, doc::study_results)
      .def(
          "deposits",
          [](const study::Study& st, const py::object& amplitude) {
            return read_packings(amplitude_at(st, position_argument(amplitude, "amplitude")).deposit_files);
          },
          "amplitude"_a = 0, doc::study_deposits)
      .def(
          "discharged",
          [](const study::Study& st, const py::object& amplitude_arg, const py::object& aperture_arg) {
            const auto& a = amplitude_at(st, position_argument(amplitude_arg, "amplitude"));
            const std::size_t aperture = position_argument(aperture_arg, "aperture");
            if (aperture >= a.apertures.size() || a.apertures[aperture].outcomes.empty())
              throw Error("aperture = " + std::to_string(aperture) + " is not an index of the scene's " +
                          std::to_string(st.scene.container.apertures.size()) + " apertures");
            return read_packings(a.apertures[aperture].discharged_files);
          },
          "amplitude"_a = 0, "aperture"_a = 0, doc::study_discharged)
      .def("__repr__",
           [](const study::Study& st) { return "<silo.Study " + st.scene.run.name + " in " + st.out.string() + ">"; })
      .def("__reduce__", [](const study::Study& st) {
        return py::make_tuple(py::module_::import("silo").attr("_study_from_state"), py::make_tuple(study_state(st)));
      });
  m.def("_study_from_state", &study_from_state, "state"_a,
        "A Study from its pickled state (scene, folder, figures, results).");
  forbid_new(study_class, "silo.run returns one");

  py::class_<Sweep_result, std::shared_ptr<Sweep_result>> sweep_class(m, "Sweep", doc::sweep);
  sweep_class
      .def_property_readonly(
          "name", [](const Sweep_result& r) { return r.sweep.name; }, doc::sweep_name)
      .def_property_readonly(
          "out", [](const Sweep_result& r) { return r.out; }, doc::study_out)
      .def_property_readonly(
          "summary", [](const Sweep_result& r) { return json_file(r.out / "sweep.json"); }, doc::sweep_summary)
      .def_property_readonly(
          "axes", [](const Sweep_result& r) { return py::object(json_file(r.out / "sweep.json")["axes"]); },
          doc::sweep_axes)
      .def_property_readonly(
          "points",
          [](const Sweep_result& r) {
            const py::object summary = json_file(r.out / "sweep.json");
            const py::list listed = summary["points"];
            py::list points;
            for (std::size_t p = 0; p < r.studies.size(); ++p) {
              const py::object entry = listed[p];
              points.append(py::dict("label"_a = r.sweep.points[p].label, "values"_a = entry["values"],
                                     "folder"_a = study::sweep_point_folder(r.out, r.sweep.points[p]),
                                     "results"_a = entry["results"], "study"_a = r.studies[p]));
            }
            return points;
          },
          doc::sweep_points)
      .def_property_readonly(
          "figures",
          [](const Sweep_result& r) {
            std::vector<std::filesystem::path> files;
            const std::filesystem::path folder = r.out / "figures";
            if (std::filesystem::is_directory(folder))
              for (const auto& e : std::filesystem::directory_iterator(folder))
                if (e.path().extension() == ".png") files.push_back(e.path());
            std::sort(files.begin(), files.end());
            return files;
          },
          doc::sweep_figures)
      .def("__len__", [](const Sweep_result& r) { return r.studies.size(); })
      .def("__repr__", [](const Sweep_result& r) {
        return "<silo.Sweep " + r.sweep.name + ": " + std::to_string(r.studies.size()) + " points in " + r.out.string() +
               ">";
      });
  forbid_new(sweep_class, "silo.run returns one for a scene file with [[sweep]] tables");

  m.def("run", &run_command, "scene"_a, "out"_a = py::none(), py::kw_only(), "progress"_a = py::none(), "threads"_a = 0,
        doc::run);
}

}  // namespace silo::python
