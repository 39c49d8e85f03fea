// Sweeps: the points' studies in one job, then sweep.json, the comparison figures
// and index.html (see sweep.h).
#include "study/sweep.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.h"
#include "core/io/atomic_file.h"
#include "core/io/folder_lock.h"
#include "plot/plot.h"
#include "study/job_runner.h"
#include "study/report_values.h"
#include "viewer/viewer_page.h"

namespace silo::study {

namespace fs = std::filesystem;

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// A field of summary.json as a number (NaN for null or absent).
double number_at(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : nan;
}

// {mean, sem_corrected} of a statistics entry of summary.json (the error corrected for
// the chains' correlation; the plain one where no chain statistics exist).
Sweep_measure measure_of(const nlohmann::json& entry) {
  Sweep_measure m{number_at(entry, "mean"), number_at(entry, "sem_corrected")};
  if (!std::isfinite(m.sem)) m.sem = number_at(entry, "sem");
  return m;
}

// The "after" rows of a rings CSV: r_out, phi_coverage, phi_coverage_sem.
struct Ring {
  double r_in, r_out, phi, sem;
};
std::vector<Ring> rings_after(const fs::path& csv) {
  std::istringstream in(io::read_file(csv));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  {
    std::stringstream ss(line);
    for (std::string f; std::getline(ss, f, ',');) header.push_back(f);
  }
  auto column = [&](const char* name) -> std::size_t {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw Error(csv.string() + ": no column " + name);
    return static_cast<std::size_t>(it - header.begin());
  };
  const std::size_t c_in = column("r_in"), c_out = column("r_out"), c_stage = column("stage"),
                    c_phi = column("phi_coverage"), c_sem = column("phi_coverage_sem");
  std::vector<Ring> rings;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    if (f.size() != header.size() || f[c_stage] != "after") continue;
    rings.push_back({std::stod(f[c_in]), std::stod(f[c_out]), std::stod(f[c_phi]), std::stod(f[c_sem])});
  }
  return rings;
}

// The rarefied region of one rings map (sweep.h: Sweep_row).
void rarefied_region(const std::vector<Ring>& rings, Sweep_measure bulk, double width, Sweep_row& row) {
  row.rarefied_depth = row.rarefied_extent = {nan, nan};
  std::size_t lowest = rings.size();
  for (std::size_t k = 0; k < rings.size(); ++k) {
    if (!(rings[k].r_out <= 0.5 * width) || !std::isfinite(rings[k].phi)) continue;
    if (lowest == rings.size() || rings[k].phi < rings[lowest].phi) lowest = k;
  }
  if (lowest == rings.size() || !std::isfinite(bulk.mean)) return;
  const double bulk_sem = std::isfinite(bulk.sem) ? bulk.sem : 0.0;
  auto error = [&](const Ring& g) { return std::hypot(std::isfinite(g.sem) ? g.sem : 0.0, bulk_sem); };
  row.rarefied_depth = {bulk.mean - rings[lowest].phi, error(rings[lowest])};
  for (std::size_t k = lowest + 1; k < rings.size() && rings[k].r_out <= 0.5 * width; ++k) {
    if (rings[k].phi >= bulk.mean - 2.0 * error(rings[k])) {
      row.rarefied_extent = {rings[k].r_out, 0.5 * (rings[k].r_out - rings[k].r_in)};
      return;
    }
  }
}

// The x of a point in the comparison figures: the first axis's number, or the value's
// position when the first axis is not numeric.
double axis_x(const Sweep& sweep, const Sweep_point& p) {
  const Sweep_axis& a = sweep.axes.front();
  return a.numeric() ? a.numbers[p.values.front()] : static_cast<double>(p.values.front());
}

// A swept value in sweep.json: a number as a number (an integer as one), anything else as its text.
nlohmann::json json_value(const Sweep_setting& v) {
  if (!std::isfinite(v.number)) return v.text;
  if (v.text.find_first_of(".eEn") == std::string::npos && std::abs(v.number) < 9e15)
    return static_cast<std::int64_t>(v.number);
  return v.number;
}

// The keys a value of a table sets, key to value.
nlohmann::json settings_json(const std::vector<Sweep_setting>& settings) {
  nlohmann::json j = nlohmann::json::object();
  for (const Sweep_setting& v : settings) j[v.key] = json_value(v);
  return j;
}

nlohmann::json measure_json(const Sweep_measure& m) {
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  return {{"mean", num(m.mean)}, {"sem", num(m.sem)}};
}

struct Quantity {
  const char* file;
  const char* title;
  const char* ylabel;
  Sweep_measure Sweep_row::*field;
};
const Quantity quantities[] = {
    {"sweep_phi_bulk", "Bulk packing fraction of the deposits", "phi_bulk", &Sweep_row::phi_bulk},
    {"sweep_mean_avalanche", "Mean avalanche", "mean avalanche (disks)", &Sweep_row::mean_avalanche},
    {"sweep_fraction_in_arches", "Fraction of disks in arches (deposits)", "fraction in arches",
     &Sweep_row::fraction_in_arches},
    {"sweep_rarefied_depth", "Depth of the rarefied region (phi_bulk - lowest ring, after discharge)",
     "depth (packing fraction)", &Sweep_row::rarefied_depth},
    {"sweep_rarefied_extent", "Extent of the rarefied region (radius back to phi_bulk, after discharge)",
     "extent (d)", &Sweep_row::rarefied_extent},
};

// The other axes' values of a point, for the series labels ("aperture=2.5"); empty for one axis.
std::string other_axes(const Sweep& sweep, const Sweep_point& p) {
  std::string s;
  for (std::size_t a = 1; a < sweep.axes.size(); ++a)
    s += (s.empty() ? "" : ", ") + (sweep.axes[a].points_table() ? "" : sweep.axes[a].key + " = ") +
         sweep.axes[a].values[p.values[a]];
  return s;
}

void write_sweep_outputs(const Sweep& sweep, const fs::path& out, bool figures) {
  const std::size_t n = sweep.points.size();
  std::vector<std::vector<Sweep_row>> rows(n);
  for (std::size_t p = 0; p < n; ++p)
    rows[p] = sweep_rows(sweep_point_folder(out, sweep.points[p]), sweep.points[p].scene.container.width);

  // sweep.json
  nlohmann::json j;
  j["name"] = sweep.name;
  j["axes"] = nlohmann::json::array();
  for (const Sweep_axis& a : sweep.axes) {
    nlohmann::json values = nlohmann::json::array();
    if (!a.points_table()) {
      for (const auto& settings : a.settings) values.push_back(json_value(settings.front()));
      j["axes"].push_back({{"key", a.key}, {"values", values}});
      continue;
    }
    nlohmann::json points = nlohmann::json::array();
    for (std::size_t k = 0; k < a.values.size(); ++k) {
      values.push_back(a.values[k]);
      points.push_back(settings_json(a.settings[k]));
    }
    j["axes"].push_back({{"keys", a.keys()}, {"values", values}, {"points", points}});
  }
  j["points"] = nlohmann::json::array();
  for (std::size_t p = 0; p < n; ++p) {
    const Sweep_point& pt = sweep.points[p];
    nlohmann::json jp;
    jp["label"] = pt.label;
    jp["folder"] = (fs::path("points") / pt.label).generic_string();
    nlohmann::json values = nlohmann::json::object();
    for (std::size_t a = 0; a < sweep.axes.size(); ++a) values.update(settings_json(sweep.axes[a].settings[pt.values[a]]));
    jp["values"] = values;
    jp["results"] = nlohmann::json::array();
    for (const Sweep_row& r : rows[p]) {
      nlohmann::json jr{{"amplitude", r.amplitude}};
      jr["aperture"] = std::isfinite(r.aperture) ? nlohmann::json(r.aperture) : nlohmann::json();
      for (const Quantity& q : quantities) jr[std::string(q.file).substr(6)] = measure_json(r.*q.field);
      jp["results"].push_back(jr);
    }
    j["points"].push_back(jp);
  }
  io::write_file_atomically(out / "sweep.json", j.dump(2) + "\n");

  // Comparison figures: one series per amplitude, aperture and value of the other axes.
  std::vector<std::string> pngs;
  if (figures) {
    io::create_folder(out / "figures");
    const Sweep_axis& first = sweep.axes.front();
    for (const Quantity& q : quantities) {
      plot::Plot plot;
      plot.title = q.title;
      plot.xlabel = first.numeric() || !first.points_table() ? first.title() : "point";
      if (!first.numeric()) plot.xcategories = first.values;
      plot.ylabel = q.ylabel;
      std::vector<std::string> names;
      for (std::size_t p = 0; p < n; ++p) {
        for (const Sweep_row& r : rows[p]) {
          std::string name = "A = " + short_number(r.amplitude);
          if (std::isfinite(r.aperture)) name += ", D = " + short_number(r.aperture);
          const std::string others = other_axes(sweep, sweep.points[p]);
          if (!others.empty()) name += ", " + others;
          auto it = std::find(names.begin(), names.end(), name);
          if (it == names.end()) {
            names.push_back(name);
            plot.series.push_back({});
            plot.series.back().label = name;
            plot.series.back().lines = first.numeric();  // no lines between categories
            it = names.end() - 1;
          }
          plot::Series& s = plot.series[static_cast<std::size_t>(it - names.begin())];
          const Sweep_measure m = r.*q.field;
          if (!std::isfinite(m.mean)) continue;
          s.x.push_back(axis_x(sweep, sweep.points[p]));
          s.y.push_back(m.mean);
          s.err.push_back(std::isfinite(m.sem) ? m.sem : 0.0);
        }
      }
      const fs::path png = out / "figures" / (std::string(q.file) + ".png");
      const fs::path svg = out / "figures" / (std::string(q.file) + ".svg");
      plot::write_plot(plot, png, &svg);
      pngs.push_back(std::string(q.file) + ".png");
    }
  }

  // index.html: the points, their values and results, and the figures.
  using viewer::html_escape;
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" << html_escape(sweep.name)
    << " (sweep)</title>\n<style>body{font-family:sans-serif;margin:2em}table{border-collapse:collapse}"
       "td,th{border:1px solid #bbb;padding:2px 8px;text-align:right}img{max-width:48%}</style></head><body>\n"
    << "<h1>" << html_escape(sweep.name) << ": sweep of ";
  for (std::size_t a = 0; a < sweep.axes.size(); ++a) h << (a ? " &times; " : "") << html_escape(sweep.axes[a].title());
  h << "</h1>\n<p>" << n << " points, each a study of its own (its report linked); errors are standard errors"
    << " of the mean, corrected for the chains' correlation. sweep.json holds these numbers.</p>\n<table><tr><th>point</th>";
  for (const Sweep_axis& a : sweep.axes) h << "<th>" << html_escape(a.title()) << "</th>";
  h << "<th>A</th><th>D</th><th>phi_bulk</th><th>mean avalanche</th><th>fraction in arches</th>"
       "<th>rarefied depth</th><th>rarefied extent (d)</th></tr>\n";
  auto cell = [&](const Sweep_measure& m) {
    h << "<td>" << short_number(m.mean) << " &plusmn; " << short_number(m.sem, 2) << "</td>";
  };
  for (std::size_t p = 0; p < n; ++p) {
    const Sweep_point& pt = sweep.points[p];
    const std::string link = html_escape((fs::path("points") / pt.label / "index.html").generic_string());
    for (const Sweep_row& r : rows[p]) {
      h << "<tr><td><a href=\"" << link << "\">" << html_escape(pt.label) << "</a></td>";
      for (std::size_t a = 0; a < sweep.axes.size(); ++a)
        h << "<td>" << html_escape(sweep.axes[a].values[pt.values[a]]) << "</td>";
      h << "<td>" << short_number(r.amplitude) << "</td><td>" << short_number(r.aperture) << "</td>";
      cell(r.phi_bulk), cell(r.mean_avalanche), cell(r.fraction_in_arches), cell(r.rarefied_depth),
          cell(r.rarefied_extent);
      h << "</tr>\n";
    }
  }
  h << "</table>\n";
  for (const std::string& png : pngs) h << "<img src=\"figures/" << html_escape(png) << "\" alt=\"" << png << "\">\n";
  h << "</body></html>\n";
  io::write_file_atomically(out / "index.html", h.str());
}

}  // namespace

bool Sweep_axis::numeric() const {
  return std::all_of(numbers.begin(), numbers.end(), [](double v) { return std::isfinite(v); });
}

std::vector<std::string> Sweep_axis::keys() const {
  std::vector<std::string> out;
  for (const auto& value : settings)
    for (const Sweep_setting& v : value)
      if (std::find(out.begin(), out.end(), v.key) == out.end()) out.push_back(v.key);
  return out;
}

std::string Sweep_axis::title() const {
  if (!points_table()) return key;
  std::string t;
  for (const std::string& k : keys()) t += (t.empty() ? "" : ", ") + k;
  return t;
}

fs::path sweep_point_folder(const fs::path& out, const Sweep_point& point) { return out / "points" / point.label; }

std::vector<Sweep_row> sweep_rows(const fs::path& folder, double width) {
  const nlohmann::json s = nlohmann::json::parse(io::read_file(folder / "summary.json"));
  std::vector<Sweep_row> rows;
  for (const auto& a : s.at("amplitudes")) {
    const nlohmann::json& stats = a.at("statistics");
    Sweep_row base;
    base.amplitude = number_at(a, "amplitude");
    base.phi_bulk = measure_of(stats.at("phi_bulk"));
    base.fraction_in_arches = measure_of(stats.at("fraction_in_arches"));
    base.mean_avalanche = base.rarefied_depth = base.rarefied_extent = {nan, nan};
    base.aperture = nan;
    const auto& apertures = a.at("apertures");
    if (apertures.empty()) rows.push_back(base);
    for (const auto& d : apertures) {
      Sweep_row r = base;
      r.aperture = number_at(d, "aperture");
      r.mean_avalanche = {number_at(d, "mean_avalanche"), number_at(d, "avalanche_sem_corrected")};
      if (!std::isfinite(r.mean_avalanche.sem)) r.mean_avalanche.sem = number_at(d, "avalanche_sem");
      if (const auto it = d.find("density_csvs"); it != d.end())
        for (const auto& name : *it) {
          const std::string file = name.get<std::string>();
          if (file.size() > 10 && file.compare(file.size() - 10, 10, "_rings.csv") == 0)
            rarefied_region(rings_after(folder / "density" / file), r.phi_bulk, width, r);
        }
      rows.push_back(r);
    }
  }
  return rows;
}

Work_job sweep_work_job(const Sweep& sweep, const fs::path& out, std::vector<Study>* finished) {
  if (sweep.points.empty()) throw Error("the sweep has no points");
  auto sw = std::make_shared<Sweep>(sweep);
  auto results = std::make_shared<std::vector<Study>>(sweep.points.size());
  auto jobs = std::make_shared<std::vector<Work_job>>();
  auto offsets = std::make_shared<std::vector<std::size_t>>();
  Work_job job;
  for (std::size_t p = 0; p < sweep.points.size(); ++p) {
    const Sweep_point& pt = sweep.points[p];
    Study st;
    st.scene = pt.scene;
    st.out = sweep_point_folder(out, pt);
    Work_job j = study_work_job(st, &(*results)[p]);
    const std::size_t offset = job.units.size();
    offsets->push_back(offset);
    for (std::size_t u = 0; u < j.units.size(); ++u) {
      job.units.push_back(pt.label + ": " + j.units[u]);
      std::vector<std::size_t> needs = j.needs[u];
      for (auto& k : needs) k += offset;
      job.needs.push_back(std::move(needs));
      Work_job::Unit_progress progress = u < j.progress.size() ? j.progress[u] : Work_job::Unit_progress{};
      progress.task = pt.label + " " + progress.task;
      job.progress.push_back(std::move(progress));
    }
    jobs->push_back(std::move(j));
  }
  job.lock_folder = out;
  job.prepare = [jobs, out] {
    io::remove_stale_temporaries(out);
    io::create_folder(out / "points");
    for (const Work_job& j : *jobs) j.prepare();
  };
  job.run_unit = [jobs, offsets](std::size_t u, const Run_control& control) {
    const std::size_t p =
        static_cast<std::size_t>(std::upper_bound(offsets->begin(), offsets->end(), u) - offsets->begin()) - 1;
    (*jobs)[p].run_unit(u - (*offsets)[p], control);
  };
  job.finish = [jobs, sw, results, out, finished](const Run_control& control) {
    for (const Work_job& j : *jobs) j.finish(control);
    write_sweep_outputs(*sw, out, sw->points.front().scene.figures.enabled);
    if (finished) *finished = std::move(*results);
  };
  return recorded(std::move(job));
}

void run_sweep(const Sweep& sweep, const fs::path& out, const Run_control& control, std::vector<Study>* finished) {
  Work_job job = sweep_work_job(sweep, out, finished);
  Study first;
  first.scene = sweep.points.front().scene;
  job.threads = study_threads(first, control);
  run_job(job, control);
}

}  // namespace silo::study
