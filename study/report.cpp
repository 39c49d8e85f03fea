// Figures (SPEC section 7), summary.json and index.html of a finished study.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numeric>
#include <sstream>

#include "analysis/arches.h"
#include "analysis/statistics.h"
#include "core/error.h"
#include "core/io/atomic_file.h"
#include "plot/plot.h"
#include "study/manifest.h"
#include "study/pipeline.h"
#include "study/scene_io.h"

namespace silo::study {

namespace fs = std::filesystem;

namespace {

std::string num(double v) { return io::format_double(v); }
std::string label_of(double a) { return a > 0 ? "A = " + num(a) : "deposits"; }
std::string file_label(double a) { return a > 0 ? "A" + num(a) : "deposits"; }

// Mean and SEM over the finite values (a bulk window can be empty: NaN).
analysis::Mean_sem mean_sem(const std::vector<double>& v) {
  std::vector<double> x;
  for (double d : v)
    if (std::isfinite(d)) x.push_back(d);
  return analysis::mean_sem(x);
}

nlohmann::json to_json_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

std::vector<double> fractions(const std::vector<analysis::Arch_report>& reps) {
  std::vector<double> f;
  for (const auto& r : reps) f.push_back(r.fraction_in_arches);
  return f;
}

// ----- figures --------------------------------------------------------------

struct Figure_writer {
  Study& st;
  fs::path dir;
  void add(const std::string& stem, const std::string& caption) {
    st.figures.push_back(stem + ".png");
    st.captions[stem + ".png"] = caption;
  }
  void plot(const plot::Plot& p, const std::string& stem, const std::string& caption) {
    const fs::path svg = dir / (stem + ".svg");
    plot::write_plot(p, dir / (stem + ".png"), &svg);
    add(stem, caption);
  }
};

double cell_x(const analysis::Density_cell& c, analysis::Density_family f, double scale) {
  const auto& s = c.shape;
  switch (f) {
    case analysis::Density_family::rings:
    case analysis::Density_family::cone_rings: {
      const double hi = std::isfinite(s.r_out) ? s.r_out : s.r_in + 1;
      return 0.5 * (s.r_in + hi) * scale;
    }
    case analysis::Density_family::sectors:
    case analysis::Density_family::semicircle_sectors: return 0.5 * (s.theta_lo + s.theta_hi);
    case analysis::Density_family::column: return 0.5 * (s.y_lo + s.y_hi) * scale;
  }
  return 0;
}

plot::Series density_series(const analysis::Density_map& m, const std::string& label, double scale, bool points) {
  plot::Series s;
  s.label = label;
  s.points = points;
  for (std::size_t k = 0; k < m.cells.size(); ++k) {
    const auto& cs = m.stats[k];
    if (!(m.cells[k].area > 1e-9) || !std::isfinite(cs.density)) continue;
    s.x.push_back(cell_x(m.cells[k], m.params.family, scale));
    s.y.push_back(cs.density / (scale * scale));
    s.err.push_back(std::isfinite(cs.density_sem) ? cs.density_sem / (scale * scale) : 0.0);
  }
  return s;
}

// Area-weighted mean density of a map: all centers counted / all area.
double mean_density(const analysis::Density_map& m) {
  double n = 0, area = 0;
  for (std::size_t k = 0; k < m.cells.size(); ++k) {
    if (!std::isfinite(m.stats[k].density)) continue;
    n += m.stats[k].density * m.cells[k].area;
    area += m.cells[k].area;
  }
  return area > 0 ? n / area : NAN;
}

void density_figures(Figure_writer& fw, double aperture_index_value, std::size_t ai) {
  const Scene& sc = fw.st.scene;
  if (!sc.analysis) return;
  const bool au = sc.analysis->unit == Scene_analysis::Unit::au;
  const double scale = au ? Scene_analysis::au_per_d : 1.0;
  const std::string unit = au ? "a.u." : "d";
  const std::string dunit = "density (1/" + unit + "\u00b2)";
  // Every CSV stem present for this aperture, in scene order.
  std::vector<std::string> stems;
  for (const auto& a : fw.st.amplitudes)
    if (ai < a.apertures.size())
      for (const auto& [stem, maps] : a.apertures[ai].density)
        if (std::find(stems.begin(), stems.end(), stem) == stems.end()) stems.push_back(stem);
  const bool discharged = aperture_index_value > 0;
  const std::string dtag = discharged ? "_D" + num(aperture_index_value) : "";
  for (const auto& stem : stems) {
    plot::Plot p;
    analysis::Density_family fam{};
    for (const auto& a : fw.st.amplitudes) {
      if (ai >= a.apertures.size()) continue;
      const auto it = a.apertures[ai].density.find(stem);
      if (it == a.apertures[ai].density.end()) continue;
      fam = it->second.before.params.family;
      const std::string l = label_of(a.amplitude);
      p.series.push_back(density_series(it->second.before, l + (discharged ? " initial" : ""), scale, false));
      if (discharged) p.series.push_back(density_series(it->second.after, l + " after discharge", scale, true));
      if (fam == analysis::Density_family::sectors)
        p.hlines.push_back({mean_density(it->second.before) / (scale * scale), l + " initial mean"});
    }
    if (p.series.empty()) continue;
    std::string what, xl;
    switch (fam) {
      case analysis::Density_family::rings:
        what = "rings about the outlet";
        xl = "ring radius r (" + unit + ")";
        break;
      case analysis::Density_family::sectors:
        what = "angular sectors";
        xl = "sector angle \u03b8 (degrees)";
        break;
      case analysis::Density_family::cone_rings:
        what = "rings in the 60-120\u00b0 cone";
        xl = "ring radius r (" + unit + ")";
        break;
      case analysis::Density_family::semicircle_sectors:
        what = "sectors inside the half-disk of radius W/2";
        xl = "sector angle \u03b8 (degrees)";
        break;
      case analysis::Density_family::column:
        what = "column above the outlet";
        xl = "height y (" + unit + ")";
        break;
    }
    // Semicircle sectors: the unlimited sectors of the same opening for comparison.
    if (fam == analysis::Density_family::semicircle_sectors) {
      const std::string other = "sectors" + stem.substr(std::string("semicircle-sectors").size());
      for (const auto& a : fw.st.amplitudes) {
        if (ai >= a.apertures.size()) continue;
        const auto it = a.apertures[ai].density.find(other);
        if (it == a.apertures[ai].density.end()) continue;
        auto s =
            density_series(discharged ? it->second.after : it->second.before,
                           label_of(a.amplitude) + " unlimited sectors" + (discharged ? " after" : ""), scale, false);
        s.err.clear();
        p.series.push_back(std::move(s));
      }
    }
    p.title = "Density in " + what + (discharged ? " (clogged runs, D = " + num(aperture_index_value) + ")" : "");
    p.xlabel = xl;
    p.ylabel = dunit;
    fw.plot(p, "density_" + stem + dtag,
            "Density of disk centers in " + what + ", " + (discharged ? "before and after the discharge" : "deposits") +
                ", one curve per amplitude, error bars one standard error.");
  }
}

}  // namespace

void write_study_figures(Study& st) {
  Figure_writer fw{st, st.out / "figures"};
  fs::create_directories(fw.dir);
  st.figures.clear();
  // Snapshots before and after a discharge: the first clogged run of each amplitude.
  for (const auto& a : st.amplitudes) {
    if (a.apertures.empty() || a.apertures[0].outcomes.empty()) continue;
    const auto& r = a.apertures[0];
    std::size_t k = 0;
    while (k < r.outcomes.size() && !r.outcomes[k].clogged) ++k;
    if (k == r.outcomes.size()) k = 0;
    const std::string stem = "snapshot_" + file_label(a.amplitude) + "_D" + num(r.aperture);
    for (const bool after : {false, true}) {
      const std::string s = stem + (after ? "_after" : "_before");
      const fs::path svg = fw.dir / (s + ".svg");
      plot::write_snapshot(after ? r.discharged[k] : a.deposits[k], fw.dir / (s + ".png"), &svg,
                           label_of(a.amplitude) + (after ? ", after the discharge" : ", before the discharge") +
                               " (D = " + num(r.aperture) + ")");
      fw.add(s, std::string(after ? "After" : "Before") + " the discharge through D = " + num(r.aperture) + " (" +
                    label_of(a.amplitude) +
                    "): disks, thin blue lines for contacts, thick red lines joining mutually stable disks (arches).");
    }
  }
  // Packing fraction against tap number.
  const fs::path phi_csv = st.out / "ensembles" / "phi_vs_tap.csv";
  if (fs::exists(phi_csv)) {
    plot::Plot p;
    p.title = "Packing fraction during tapping";
    p.xlabel = "tap number";
    p.ylabel = "bulk packing fraction";
    const Csv_table t = Csv_table::read(phi_csv);
    const std::size_t ca = t.column("amplitude"), cr = t.column("replica"), ct = t.column("tap"),
                      cb = t.column("phi_bulk");
    std::map<double, plot::Series> by_a;
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (t.integer(i, cr) != 0) continue;  // replica 0 of each amplitude
      const double a = t.number(i, ca);
      auto& s = by_a[a];
      s.label = label_of(a);
      s.points = false;
      s.x.push_back(t.number(i, ct));
      s.y.push_back(t.number(i, cb));
    }
    for (auto& [a, s] : by_a) p.series.push_back(std::move(s));
    if (!p.series.empty())
      fw.plot(p, "phi_vs_tap", "Bulk packing fraction of every deposit against the tap number (replica 0).");
  }
  // Steady-state packing fraction against A.
  {
    plot::Plot p;
    p.title = "Steady-state packing fraction";
    p.xlabel = "tap amplitude A";
    p.ylabel = "packing fraction";
    plot::Series bulk, global;
    bulk.label = "bulk window";
    global.label = "whole bed";
    for (const auto& a : st.amplitudes) {
      if (a.amplitude <= 0) continue;
      const auto b = mean_sem(a.phi_bulk), g = mean_sem(a.phi_global);
      bulk.x.push_back(a.amplitude);
      bulk.y.push_back(b.mean);
      bulk.err.push_back(std::isfinite(b.sem) ? b.sem : 0);
      global.x.push_back(a.amplitude);
      global.y.push_back(g.mean);
      global.err.push_back(std::isfinite(g.sem) ? g.sem : 0);
    }
    if (bulk.x.size() >= 1) {
      p.series = {bulk, global};
      fw.plot(p, "phi_vs_amplitude", "Mean packing fraction of the stored deposits against the tap amplitude.");
    }
  }
  // Avalanche sizes.
  const std::size_t n_apertures = st.scene.container.apertures.size();
  for (std::size_t ai = 0; ai < n_apertures; ++ai) {
    const double D = st.scene.container.apertures[ai];
    plot::Plot p;
    p.title = "Avalanche size distribution (D = " + num(D) + ")";
    p.xlabel = "avalanche size s (disks)";
    p.ylabel = "fraction of discharges";
    for (const auto& a : st.amplitudes) {
      if (ai >= a.apertures.size()) continue;
      const auto& h = a.apertures[ai].stats.all;
      plot::Series s;
      s.label = label_of(a.amplitude);
      s.lines = false;
      for (std::size_t k = 0; k < h.histogram.size(); ++k)
        if (h.histogram[k] > 0) {
          s.x.push_back(static_cast<double>(k * h.bin_width) + 0.5 * static_cast<double>(h.bin_width - 1));
          s.y.push_back(static_cast<double>(h.histogram[k]) / static_cast<double>(h.runs));
        }
      if (!s.x.empty()) p.series.push_back(std::move(s));
    }
    if (!p.series.empty())
      fw.plot(p, "avalanche_distribution_D" + num(D),
              "Distribution of avalanche sizes (disks removed before the clog) for D = " + num(D) + ".");
  }
  if (n_apertures > 0) {
    plot::Plot p;
    p.title = "Mean avalanche size";
    p.xlabel = "tap amplitude A";
    p.ylabel = "mean avalanche size (disks)";
    for (std::size_t ai = 0; ai < n_apertures; ++ai) {
      plot::Series s;
      s.label = "D = " + num(st.scene.container.apertures[ai]);
      for (const auto& a : st.amplitudes) {
        if (ai >= a.apertures.size() || a.amplitude <= 0) continue;
        s.x.push_back(a.amplitude);
        s.y.push_back(a.apertures[ai].stats.all.mean);
        s.err.push_back(std::isfinite(a.apertures[ai].stats.all.sem) ? a.apertures[ai].stats.all.sem : 0);
      }
      if (!s.x.empty()) p.series.push_back(std::move(s));
    }
    if (!p.series.empty())
      fw.plot(p, "mean_avalanche", "Mean avalanche size against the tap amplitude, one curve per aperture.");
  }
  // Arch sizes before (and after) the discharge.
  {
    plot::Plot p;
    p.title = "Arch size distribution";
    p.xlabel = "arch size (disks)";
    p.ylabel = "arches per packing";
    p.integer_xticks = true;
    for (const auto& a : st.amplitudes) {
      const auto h = analysis::arch_size_histogram(a.arches_before);
      plot::Series s;
      s.label = label_of(a.amplitude) + " deposits";
      for (std::size_t k = 2; k < h.size(); ++k)
        if (h[k] > 0) {
          s.x.push_back(static_cast<double>(k));
          s.y.push_back(static_cast<double>(h[k]) / static_cast<double>(std::max<std::size_t>(1, a.deposits.size())));
        }
      if (!s.x.empty()) p.series.push_back(std::move(s));
    }
    if (!p.series.empty()) {
      p.logy = true;
      fw.plot(p, "arch_sizes", "Number of arches of each size per deposit (chains of mutually stable disks).");
    }
  }
  // Density maps.
  if (n_apertures == 0) density_figures(fw, 0, 0);
  for (std::size_t ai = 0; ai < n_apertures; ++ai) density_figures(fw, st.scene.container.apertures[ai], ai);
}

void write_study_summary(const Study& st) {
  nlohmann::json j;
  const Scene& sc = st.scene;
  j["scene"] = sc.run.name;
  j["disks"] = sc.particles.count;
  j["width"] = sc.container.width;
  j["delta"] = sc.deposition.delta;
  j["seed"] = sc.run.seed;
  nlohmann::json results = nlohmann::json::array();
  nlohmann::json amplitudes = nlohmann::json::array();
  for (const auto& a : st.amplitudes) {
    const auto b = mean_sem(a.phi_bulk), g = mean_sem(a.phi_global), fa = mean_sem(fractions(a.arches_before));
    nlohmann::json ja;
    ja["amplitude"] = a.amplitude > 0 ? nlohmann::json(a.amplitude) : nlohmann::json(nullptr);
    ja["deposits"] = a.deposits.size();
    ja["packing_fraction_mean"] = to_json_or_null(b.mean);
    ja["packing_fraction_sem"] = to_json_or_null(b.sem);
    ja["packing_fraction_global_mean"] = to_json_or_null(g.mean);
    ja["packing_fraction_global_sem"] = to_json_or_null(g.sem);
    ja["fraction_in_arches"] = to_json_or_null(fa.mean);
    nlohmann::json jd = nlohmann::json::array();
    for (const auto& r : a.apertures) {
      if (r.outcomes.empty()) continue;
      const auto fafter = mean_sem(fractions(r.arches_after));
      std::vector<double> blocking;
      for (std::size_t k = 0; k < r.arches_after.size(); ++k)
        if (r.outcomes[k].clogged && r.arches_after[k].blocking)
          blocking.push_back(static_cast<double>(r.arches_after[k].arches[*r.arches_after[k].blocking].size()));
      nlohmann::json e;
      e["amplitude"] = ja["amplitude"];
      e["aperture"] = r.aperture;
      e["deposits"] = a.deposits.size();
      e["discharges"] = r.stats.runs;
      e["clogged"] = r.stats.clogged;
      e["clogging_fraction"] = to_json_or_null(r.stats.clogging_fraction);
      e["mean_avalanche"] = to_json_or_null(r.stats.all.mean);
      e["avalanche_sem"] = to_json_or_null(r.stats.all.sem);
      e["mean_avalanche_clogged"] = to_json_or_null(r.stats.clogged_runs.mean);
      e["packing_fraction_mean"] = ja["packing_fraction_mean"];
      e["packing_fraction_sem"] = ja["packing_fraction_sem"];
      e["fraction_in_arches"] = ja["fraction_in_arches"];
      e["fraction_in_arches_after"] = to_json_or_null(fafter.mean);
      e["blocking_arch_mean_size"] = to_json_or_null(mean_sem(blocking).mean);
      e["density_csvs"] = r.density_csvs;
      jd.push_back(e);
      results.push_back(e);
    }
    ja["apertures"] = jd;
    amplitudes.push_back(ja);
  }
  j["amplitudes"] = amplitudes;
  j["results"] = results;
  j["figures"] = st.figures;
  io::write_file_atomically(st.out / "summary.json", j.dump(2) + "\n");
}

namespace {
std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<')
      o += "&lt;";
    else if (c == '>')
      o += "&gt;";
    else if (c == '&')
      o += "&amp;";
    else
      o += c;
  }
  return o;
}
std::string cell(double v, int digits = 4) {
  if (!std::isfinite(v)) return "&ndash;";
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}
}  // namespace

void write_study_report(const Study& st) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>silo: " << html_escape(st.scene.run.name)
    << "</title>\n<style>body{font-family:sans-serif;max-width:1100px;margin:2em auto}table{border-collapse:collapse}"
       "td,th{border:1px solid #aaa;padding:3px 8px;text-align:right}figure{margin:1.5em 0}img{max-width:100%}"
       "pre{background:#f4f4f4;padding:1em;overflow:auto}</style></head><body>\n";
  h << "<h1>silo study: " << html_escape(st.scene.run.name) << "</h1>\n";
  h << "<p>" << st.scene.particles.count << " disks in a box " << num(st.scene.container.width)
    << " diameters wide, step &delta; = " << num(st.scene.deposition.delta)
    << ". Files: <a href=\"summary.json\">summary.json</a>, "
    << "<a href=\"scene.toml\">scene.toml</a>, density CSVs in <a href=\"density/\">density/</a>.</p>\n";
  h << "<h2>Summary</h2>\n<table><tr><th>A</th><th>D</th><th>deposits</th><th>&phi; (bulk)</th><th>&plusmn;</th>"
       "<th>in arches</th><th>discharges</th><th>clogged</th><th>mean avalanche</th><th>&plusmn;</th>"
       "<th>in arches after</th></tr>\n";
  for (const auto& a : st.amplitudes) {
    const auto b = mean_sem(a.phi_bulk), fa = mean_sem(fractions(a.arches_before));
    auto row_start = [&] { h << "<tr><td>" << (a.amplitude > 0 ? num(a.amplitude) : "&ndash;") << "</td>"; };
    bool any = false;
    for (const auto& r : a.apertures) {
      if (r.outcomes.empty()) continue;
      any = true;
      row_start();
      h << "<td>" << num(r.aperture) << "</td><td>" << a.deposits.size() << "</td><td>" << cell(b.mean) << "</td><td>"
        << cell(b.sem, 2) << "</td><td>" << cell(fa.mean, 3) << "</td><td>" << r.stats.runs << "</td><td>"
        << r.stats.clogged << "</td><td>" << cell(r.stats.all.mean) << "</td><td>" << cell(r.stats.all.sem, 2)
        << "</td><td>" << cell(mean_sem(fractions(r.arches_after)).mean, 3) << "</td></tr>\n";
    }
    if (!any) {
      row_start();
      h << "<td>&ndash;</td><td>" << a.deposits.size() << "</td><td>" << cell(b.mean) << "</td><td>" << cell(b.sem, 2)
        << "</td><td>" << cell(fa.mean, 3) << "</td><td colspan=\"5\">no discharge</td></tr>\n";
    }
  }
  h << "</table>\n<h2>Figures</h2>\n";
  for (const auto& f : st.figures) {
    const auto it = st.captions.find(f);
    const std::string stem = f.substr(0, f.size() - 4);
    h << "<figure><a href=\"figures/" << stem << ".svg\"><img src=\"figures/" << f << "\" alt=\"" << stem
      << "\"></a><figcaption>" << html_escape(it != st.captions.end() ? it->second : stem)
      << "</figcaption></figure>\n";
  }
  h << "<h2>Scene</h2>\n<pre>" << html_escape(scene_to_toml(st.scene)) << "</pre>\n</body></html>\n";
  io::write_file_atomically(st.out / "index.html", h.str());
}

}  // namespace silo::study
