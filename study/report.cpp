// Figures (docs/protocol.md section 7), summary.json and index.html of a finished study.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <numeric>
#include <sstream>

#include "analysis/arches.h"
#include "analysis/statistics.h"
#include "analysis/structure_ensemble.h"
#include "core/error.h"
#include "core/io/atomic_file.h"
#include "core/io/folder_lock.h"
#include "core/io/packing_io.h"
#include "core/parallel.h"
#include "plot/plot.h"
#include "study/manifest.h"
#include "study/pipeline.h"
#include "study/scene_io.h"
#include "viewer/viewer_page.h"

namespace silo::study {

namespace fs = std::filesystem;

namespace {

std::string num(double v) { return io::format_double(v); }
std::string label_of(double a) { return a > 0 ? "A = " + num(a) : "deposits"; }
std::string file_label(double a) { return a > 0 ? "A" + num(a) : "deposits"; }

// Mean and SEM over the finite values (a bulk window can be empty: NaN).
analysis::Mean_sem mean_sem(const std::vector<double>& v) { return analysis::finite_mean_sem(v); }

nlohmann::json to_json_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

using viewer::html_escape;

std::string cell(double v, int digits = 4) {
  if (!std::isfinite(v)) return "&ndash;";
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

std::vector<double> fractions(const std::vector<analysis::Arch_summary>& reps) {
  std::vector<double> f;
  for (const auto& r : reps) f.push_back(r.fraction_in_arches);
  return f;
}

// ----- figures --------------------------------------------------------------

// The figures are listed (names and captions, in report order) as they are decided, and
// drawn at the end by draw(), in parallel: each drawing is independent, writes its own
// files and depends on nothing the others do, so the files are the same on any team.
struct Figure_writer {
  Study& st;
  fs::path dir;
  Figure_part part;
  std::size_t next = 0;  // number of the next figure, in report order
  std::vector<std::function<void()>> drawings;
  // Whether this call draws the next figure: call once per figure, before add().
  bool draws() {
    const bool mine = part.draw && next % part.count == part.index;
    ++next;
    return mine;
  }
  void add(const std::string& stem, const std::string& caption) {
    st.figures.push_back(stem + ".png");
    st.captions[stem + ".png"] = caption;
  }
  void later(std::function<void()> drawing) { drawings.push_back(std::move(drawing)); }
  void plot(const plot::Plot& p, const std::string& stem, const std::string& caption) {
    if (draws())
      later([p, png = dir / (stem + ".png"), svg = dir / (stem + ".svg")] { plot::write_plot(p, png, &svg); });
    add(stem, caption);
  }
  void draw(int threads) {
    run_jobs_in_parallel(drawings.size(), threads, [&](std::size_t k) {
      drawings[k]();
      drawings[k] = nullptr;  // frees what it held
    });
    drawings.clear();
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

// ----- statistics of the chains ------------------------------------------------

// Replicas combined (k >= 2), the fields of `silo stats --replica-column`: split R-hat,
// Cochran's test of the replica means, the error from their spread, and whether they agree.
void replica_json(nlohmann::json& j, const analysis::Replica_analysis& r) {
  j["rhat"] = to_json_or_null(r.rhat);
  j["replicas_agree"] = r.replicas_agree;
  j["sem_between"] = to_json_or_null(r.sem_between);
  j["heterogeneity"] = {{"q", to_json_or_null(r.heterogeneity.q)},
                        {"p_value", to_json_or_null(r.heterogeneity.p_value)},
                        {"i2", to_json_or_null(r.heterogeneity.i2)}};
}

// The fields of silo stats (docs/formats.md) for one observable of the stored deposits.
nlohmann::json observable_json(const Observable_statistics& o) {
  nlohmann::json j;
  const auto& r = o.stats;
  j["analysed"] = o.analysed;
  j["n"] = r.n;
  j["mean"] = to_json_or_null(r.mean);
  j["sem"] = to_json_or_null(r.sem);
  j["g"] = to_json_or_null(r.g);
  j["tau_int"] = to_json_or_null(r.g / 2);
  j["n_eff"] = to_json_or_null(r.n_eff);
  j["sem_corrected"] = to_json_or_null(r.sem_corrected);
  j["verdict"] = o.analysed ? nlohmann::json(analysis::to_string(r.verdict)) : nlohmann::json(nullptr);
  if (r.replicas.size() >= 2) replica_json(j, r);
  return j;
}

// Plain deposits are independent by construction: g = 1 exactly.
nlohmann::json independent_json(const std::vector<double>& v) {
  const auto m = mean_sem(v);
  nlohmann::json j;
  j["analysed"] = m.n >= 2;
  j["n"] = m.n;
  j["mean"] = to_json_or_null(m.mean);
  j["sem"] = to_json_or_null(m.sem);
  j["g"] = 1.0;
  j["tau_int"] = 0.5;
  j["n_eff"] = m.n;
  j["sem_corrected"] = to_json_or_null(m.sem);
  j["verdict"] = "stationary";
  return j;
}

// The per-amplitude fields of summary.json: phi_bulk of the stored deposits with the
// contract's names, the chains' equilibration and verdict, every observable.
void statistics_json(nlohmann::json& ja, const Amplitude_results& a) {
  const Amplitude_statistics& s = a.statistics;
  nlohmann::json stats;
  if (!s.computed) {
    stats["phi_bulk"] = independent_json(a.phi_bulk);
    stats["phi_global"] = independent_json(a.phi_global);
    stats["fraction_in_arches"] = independent_json(fractions(a.arches_before));
    for (const char* k : {"n", "mean", "sem", "g", "tau_int", "n_eff", "sem_corrected", "verdict"})
      ja[k] = stats["phi_bulk"][k];
    ja["t0"] = 0;
    ja["independent"] = true;
    ja["warnings"] = nlohmann::json::array();
    ja["statistics"] = stats;
    return;
  }
  for (const auto& o : s.observables) stats[o.name] = observable_json(o);
  const nlohmann::json& phi = stats["phi_bulk"];
  for (const char* k : {"n", "mean", "sem", "g", "tau_int", "n_eff", "sem_corrected"}) ja[k] = phi[k];
  ja["packing_fraction_sem_corrected"] = phi["sem_corrected"];
  // t0 and the verdict come from the per-tap histories (taps, not stored deposits).
  double t0 = NAN;
  for (const auto& c : s.chains)
    if (c.analysed) t0 = std::isfinite(t0) ? std::max(t0, c.t0_tap) : c.t0_tap;
  ja["t0"] = to_json_or_null(t0);
  ja["production_start"] = s.chains.empty() ? nlohmann::json(nullptr) : nlohmann::json(s.chains[0].production_start);
  ja["g_per_tap"] = to_json_or_null(s.g_per_tap);
  ja["tau_int_taps"] = to_json_or_null(s.g_per_tap / 2);
  ja["verdict"] = s.analysed ? nlohmann::json(analysis::to_string(s.verdict)) : nlohmann::json(nullptr);
  nlohmann::json chains = nlohmann::json::array();
  for (const auto& c : s.chains) {
    nlohmann::json jc;
    jc["replica"] = c.replica;
    jc["production_start"] = c.production_start;
    jc["analysed"] = c.analysed;
    if (c.analysed) {
      const auto& p = c.production;
      jc["t0"] = c.t0_tap;
      jc["production_taps"] = p.region.n;
      jc["mean"] = to_json_or_null(p.region.mean);
      jc["g_per_tap"] = to_json_or_null(p.region.g);
      jc["n_eff"] = to_json_or_null(p.region.n_eff);
      jc["sem_corrected"] = to_json_or_null(p.region.sem_corrected);
      jc["verdict"] = analysis::to_string(c.verdict);
      jc["verdict_values"] = analysis::to_string(p.verdict);
      nlohmann::json changes = nlohmann::json::array();
      for (std::size_t q = 0; q < p.changes.size(); ++q) {
        const auto& ch = p.changes[q];
        changes.push_back({{"tap", c.change_taps[q]},
                           {"mean_before", ch.mean_before},
                           {"mean_after", ch.mean_after},
                           {"p_value", to_json_or_null(ch.p_value)}});
      }
      jc["change_points"] = changes;
      jc["thirds_p_value"] = to_json_or_null(p.thirds.p_value);
      jc["repeat_fraction"] = p.repeats;
    }
    if (c.positions)
      jc["positions"] = {{"deposits", c.positions->deposits()},
                         {"max_escaped_fraction", to_json_or_null(c.positions->max_escaped_fraction())},
                         {"last_mean_displacement", to_json_or_null(c.positions->last_mean_displacement())},
                         {"frozen", c.positions->is_frozen()}};
    chains.push_back(jc);
  }
  ja["chains"] = chains;
  if (s.chains.size() >= 2) replica_json(ja, s.production);
  ja["warnings"] = s.warnings;
  ja["statistics"] = stats;
}

// The corrected SEM of observable `k` of the stored deposits, `naive` without chains.
double corrected_sem(const Amplitude_results& a, std::size_t k, double naive) {
  if (!a.statistics.computed) return naive;
  if (k >= a.statistics.observables.size() || !a.statistics.observables[k].analysed) return NAN;
  return a.statistics.observables[k].stats.sem_corrected;
}

// A vertical marker from y_lo to y_hi at x (a two-point series without points).
plot::Series vertical(double x, double y_lo, double y_hi, const std::string& label, plot::Rgb color) {
  plot::Series s;
  s.label = label;
  s.color = color;
  s.points = false;
  s.x = {x, x};
  s.y = {y_lo, y_hi};
  return s;
}

// Per amplitude: phi_bulk against tap of every chain with the detected t0, the start
// of production, the change points and the levels between them; and the
// autocorrelation of the per-tap production region of every amplitude.
void chain_figures(Figure_writer& fw, const Csv_table& t) {
  const std::size_t ca = t.column("amplitude"), cr = t.column("replica"), ct = t.column("tap"),
                    cb = t.column("phi_bulk");
  plot::Plot acf;
  acf.title = "Autocorrelation of the packing fraction (production taps)";
  acf.xlabel = "lag (taps)";
  acf.ylabel = "autocorrelation of bulk packing fraction";
  for (const auto& a : fw.st.amplitudes) {
    const Amplitude_statistics& s = a.statistics;
    if (!s.computed) continue;
    plot::Plot p;
    p.title = "Packing fraction of the chains, " + label_of(a.amplitude) +
              (s.analysed ? std::string(" (") + analysis::to_string(s.verdict) + ")" : "");
    p.xlabel = "tap number";
    p.ylabel = "bulk packing fraction";
    std::vector<plot::Series> markers;
    double lo = INFINITY, hi = -INFINITY;
    const bool several = s.chains.size() > 1;
    for (const auto& c : s.chains) {
      plot::Series line;
      line.label = several ? "replica " + std::to_string(c.replica) : "phi (bulk)";
      line.points = false;
      for (std::size_t i = 0; i < t.size(); ++i)
        if (t.number(i, ca) == a.amplitude && t.integer(i, cr) == c.replica && std::isfinite(t.number(i, cb))) {
          line.x.push_back(t.number(i, ct));
          line.y.push_back(t.number(i, cb));
          lo = std::min(lo, line.y.back());
          hi = std::max(hi, line.y.back());
        }
      if (line.x.empty()) continue;
      const std::string tag = several ? "r" + std::to_string(c.replica) + ": " : "";
      if (c.analysed) {
        const auto& pr = c.production;
        // Levels: the production mean, or the segments between change points.
        std::vector<std::size_t> cuts{pr.region_start};
        for (const auto& ch : pr.changes) cuts.push_back(ch.index);
        cuts.push_back(pr.n);
        const std::vector<double>& finite_taps = line.x;  // the finite values, as analysed
        for (std::size_t q = 0; q + 1 < cuts.size(); ++q) {
          if (cuts[q + 1] <= cuts[q]) continue;
          double sum = 0;
          for (std::size_t i = cuts[q]; i < cuts[q + 1]; ++i) sum += line.y[i];
          plot::Series level;
          level.label = q == 0 ? tag + (pr.changes.empty() ? "production mean" : "levels between change points") : "";
          level.points = false;
          level.color = plot::Rgb{0, 0, 0};
          level.x = {finite_taps[cuts[q]], finite_taps[cuts[q + 1] - 1]};
          const double m = sum / static_cast<double>(cuts[q + 1] - cuts[q]);
          level.y = {m, m};
          markers.push_back(level);
        }
        markers.push_back(
            vertical(c.t0_tap, 0, 0, tag + "detected t0 = tap " + num(c.t0_tap), plot::Rgb{0.1, 0.6, 0.1}));
        markers.push_back(vertical(static_cast<double>(c.production_start), 0, 0,
                                   tag + "production from tap " + std::to_string(c.production_start),
                                   plot::Rgb{0.5, 0.5, 0.5}));
        for (const double tap : c.change_taps)
          markers.push_back(vertical(tap, 0, 0, tag + "change at tap ~" + analysis::approximate_position(tap),
                                     plot::Rgb{0.85, 0.1, 0.1}));
        // Autocorrelation of the production region (replica 0 of each amplitude).
        if (c.replica == 0 && !pr.frozen_values) {
          const std::span<const double> region = std::span(line.y).subspan(pr.region_start);
          const double g = std::isfinite(pr.region.g) ? pr.region.g : 1;
          const auto lags =
              static_cast<std::size_t>(std::min<double>(static_cast<double>(region.size()) / 2, std::max(20.0, 5 * g)));
          const auto rho = analysis::autocorrelation(region, std::min<std::size_t>(lags, 2000));
          plot::Series r;
          r.label = label_of(a.amplitude) + " (tau_int = " + cell(g / 2, 3) + " taps)";
          r.points = false;
          for (std::size_t k = 0; k < rho.size(); ++k)
            if (std::isfinite(rho[k])) {
              r.x.push_back(static_cast<double>(k));
              r.y.push_back(rho[k]);
            }
          if (r.x.size() >= 2) acf.series.push_back(std::move(r));
        }
      }
      p.series.push_back(std::move(line));
    }
    if (p.series.empty()) continue;
    const double pad = hi > lo ? 0.02 * (hi - lo) : 1e-4;
    for (auto& m : markers) {
      if (m.x.size() == 2 && m.x[0] == m.x[1] && m.y[0] == 0 && m.y[1] == 0) m.y = {lo - pad, hi + pad};
      p.series.push_back(std::move(m));
    }
    fw.plot(p, "chain_" + file_label(a.amplitude),
            "Bulk packing fraction against the tap number at " + label_of(a.amplitude) +
                ", with the equilibration point t0 detected on the whole history (largest effective sample size), "
                "the start of production, the detected change points and the mean level between them. Verdict: " +
                (s.analysed ? analysis::to_string(s.verdict) : "not assessed") + ".");
  }
  if (!acf.series.empty()) {
    acf.hlines.push_back({0.0, "zero"});
    fw.plot(acf, "autocorrelation",
            "Autocorrelation function of the bulk packing fraction over the production taps (replica 0), up to "
            "five integrated autocorrelation times; g = 1 + 2 sum rho = 2 tau_int is the number of taps per "
            "independent sample.");
  }
}

// The run whose snapshots are drawn: the first clogged one (the first one if none clogged).
std::size_t snapshot_run(const Amplitude_results::Aperture_results& r) {
  std::size_t k = 0;
  while (k < r.outcomes.size() && !r.outcomes[k].clogged) ++k;
  return k == r.outcomes.size() ? 0 : k;
}

// ----- structure figures ([structure] only) ----------------------------------

using analysis::Structure_region;

// local_phi of every disk of `p`, NaN for the cells that reach the free surface (their
// local_phi depends on the top of the region).
std::vector<double> local_phi_values(const Packing& p, const analysis::Structure_options& o) {
  const analysis::Packing_structure s = analysis::analyse_structure(p, o);
  std::vector<double> v = s.local_phi;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (s.free_surface[i]) v[i] = NAN;
  return v;
}

// Colour range of the local_phi maps: the 2% and 98% quantiles of the values of all the
// maps drawn together, widened to multiples of 0.01 (a few extreme wall cells would
// otherwise flatten the picture).
std::pair<double, double> local_phi_range(const std::vector<std::vector<double>>& maps) {
  std::vector<double> all;
  for (const auto& m : maps)
    for (double v : m)
      if (std::isfinite(v)) all.push_back(v);
  if (all.empty()) return {0, 1};
  std::sort(all.begin(), all.end());
  const auto at = [&](double q) { return all[static_cast<std::size_t>(q * static_cast<double>(all.size() - 1))]; };
  double lo = std::floor(at(0.02) * 100) / 100, hi = std::ceil(at(0.98) * 100) / 100;
  if (!(hi > lo)) hi = lo + 0.01;
  return {lo, hi};
}

// One ensemble drawn in the structure figures.
struct Structure_curve {
  std::string label;
  const analysis::Structure_ensemble* ensemble = nullptr;
  bool after = false;      // after a discharge: points only
  std::size_t colour = 0;  // one colour per amplitude
};

std::vector<Structure_curve> structure_curves(const Study& st) {
  std::vector<Structure_curve> curves;
  for (std::size_t ai = 0; ai < st.amplitudes.size(); ++ai) {
    const auto& a = st.amplitudes[ai];
    if (a.structure) curves.push_back({label_of(a.amplitude) + " deposits", &*a.structure, false, ai});
    for (const auto& r : a.apertures)
      if (r.structure_after && r.structure_after->configurations > 0)
        curves.push_back(
            {label_of(a.amplitude) + " after discharge D = " + num(r.aperture), &*r.structure_after, true, ai});
  }
  return curves;
}

void structure_figures(Figure_writer& fw) {
  const Study& st = fw.st;
  if (!st.scene.structure) return;
  const analysis::Structure_options o = structure_ensemble_options(*st.scene.structure).structure;
  // Local packing fraction maps, before and after the discharge of the snapshot run.
  for (const auto& a : st.amplitudes) {
    if (a.deposit_files.empty()) continue;
    const bool discharged = !a.apertures.empty() && !a.apertures[0].outcomes.empty();
    const std::size_t k = discharged ? snapshot_run(a.apertures[0]) : 0;
    std::vector<bool> draw{fw.draws()};
    if (discharged) draw.push_back(fw.draws());
    std::vector<fs::path> files{a.deposit_files[k]};
    if (discharged) files.push_back(a.apertures[0].discharged_files[k]);
    const std::string stem =
        "local_phi_map_" + file_label(a.amplitude) + (discharged ? "_D" + num(a.apertures[0].aperture) : "");
    std::vector<std::string> stems;
    std::vector<plot::Snapshot_options> options;
    for (std::size_t m = 0; m < files.size(); ++m) {
      const bool after = m == 1;
      stems.push_back(stem + (discharged ? (after ? "_after" : "_before") : ""));
      plot::Snapshot_options so;
      so.title = "Local packing fraction, " + label_of(a.amplitude) +
                 (discharged ? (after ? ", after" : ", before") + std::string(" the discharge (D = ") +
                                   num(a.apertures[0].aperture) + ")"
                             : ", deposit " + std::to_string(k));
      so.contacts = false;
      so.arches = false;  // most disks of a deposit are in some arch: the lines would hide the colours
      options.push_back(std::move(so));
      fw.add(stems.back(),
             "Local packing fraction (disk area over its power cell) of " +
                 std::string(discharged ? (after ? "the discharged state" : "the deposit") : "a deposit") + " (" +
                 label_of(a.amplitude) + (discharged ? ", D = " + num(a.apertures[0].aperture) : "") +
                 "); grey: cells reaching the free surface.");
    }
    // Both maps share one colour range: drawn together.
    if (std::find(draw.begin(), draw.end(), true) == draw.end()) continue;
    fw.later([o, files, stems, options, draw, dir = fw.dir]() mutable {
      std::vector<Packing> packings;
      std::vector<std::vector<double>> maps;
      for (const auto& file : files) {
        packings.push_back(io::read_packing(file));
        maps.push_back(local_phi_values(packings.back(), o));
      }
      const auto [lo, hi] = local_phi_range(maps);
      for (std::size_t m = 0; m < packings.size(); ++m) {
        if (!draw[m]) continue;
        options[m].colour_by =
            plot::Snapshot_colouring{maps[m], lo, hi, "local packing fraction \u03c0r\u00b2 / power cell area"};
        const fs::path svg = dir / (stems[m] + ".svg");
        plot::write_snapshot(packings[m], dir / (stems[m] + ".png"), &svg, options[m]);
      }
    });
  }
  const std::vector<Structure_curve> curves = structure_curves(st);
  // Distribution of local_phi over the cells below the free surface.
  {
    plot::Plot p;
    p.title = "Distribution of the local packing fraction";
    p.xlabel = "local packing fraction";
    p.ylabel = "probability density";
    for (const auto& c : curves) {
      const analysis::Histogram& h = c.ensemble->region(Structure_region::all).local_phi;
      const double total = static_cast<double>(h.total());
      if (!(total > 0)) continue;
      plot::Series s;
      s.label = c.label;
      s.points = c.after;
      s.lines = !c.after;
      s.color = plot::palette_color(c.colour);
      // The range of the occupied bins only, so the peak is not squeezed against an empty [0, 1].
      for (std::size_t k = 0; k < h.counts.size(); ++k) {
        if (h.counts[k] == 0 && (s.x.empty() || k + 1 == h.counts.size())) continue;
        s.x.push_back(h.lo + h.bin_width() * (static_cast<double>(k) + 0.5));
        s.y.push_back(static_cast<double>(h.counts[k]) / (total * h.bin_width()));
      }
      while (!s.y.empty() && s.y.back() == 0) {
        s.x.pop_back();
        s.y.pop_back();
      }
      if (!s.x.empty()) p.series.push_back(std::move(s));
    }
    if (!p.series.empty())
      fw.plot(p, "local_phi_distribution",
              "Distribution of the local packing fraction (disk area over its power cell) over every cell below the "
              "free surface, stored deposits and clogged discharged states.");
  }
  // Distribution of the coordination number.
  {
    plot::Plot p;
    p.title = "Distribution of the coordination number";
    p.xlabel = "disk-disk contacts Z";
    p.ylabel = "fraction of disks";
    p.integer_xticks = true;
    for (const auto& c : curves) {
      const auto& counts = c.ensemble->region(Structure_region::all).coordination_counts;
      double disks = 0;
      for (std::size_t n : counts) disks += static_cast<double>(n);
      if (!(disks > 0)) continue;
      plot::Series s;
      s.label = c.label;
      s.lines = !c.after;
      s.color = plot::palette_color(c.colour);
      for (std::size_t z = 0; z < counts.size(); ++z) {
        s.x.push_back(static_cast<double>(z));
        s.y.push_back(static_cast<double>(counts[z]) / disks);
      }
      p.series.push_back(std::move(s));
    }
    if (!p.series.empty())
      fw.plot(p, "coordination_distribution",
              "Fraction of disks with Z disk-disk contacts (surfaces within the contact tolerance), stored deposits "
              "and clogged discharged states.");
  }
  // Mean Z, <|psi6|> and the fabric anisotropy against A.
  struct Quantity {
    std::string stem, title, ylabel, caption;
    std::vector<double> analysis::Structure_region_statistics::*series;
  };
  const Quantity quantities[] = {
      {"coordination_vs_amplitude", "Mean coordination number", "mean Z (disk-disk contacts)",
       "Mean coordination number against the tap amplitude", &analysis::Structure_region_statistics::mean_coordination},
      {"psi6_vs_amplitude", "Bond-orientational order", "<|\u03c8\u2086|>",
       "Mean magnitude of the bond-orientational order psi6 against the tap amplitude",
       &analysis::Structure_region_statistics::psi6_mean},
      {"fabric_anisotropy_vs_amplitude", "Fabric anisotropy", "anisotropy 2 (\u03bb\u2081 - \u03bb\u2082)",
       "Anisotropy of the contact fabric tensor <n n> against the tap amplitude",
       &analysis::Structure_region_statistics::anisotropy},
  };
  const std::pair<Structure_region, const char*> regions[] = {
      {Structure_region::all, "whole bed"}, {Structure_region::bulk, "bulk"}, {Structure_region::cone, "cone"}};
  for (const auto& q : quantities) {
    plot::Plot p;
    p.title = q.title;
    p.xlabel = "tap amplitude A";
    p.ylabel = q.ylabel;
    auto add = [&](const std::string& label, bool after, auto ensemble_of) {
      for (std::size_t ri = 0; ri < std::size(regions); ++ri) {
        const auto& [region, name] = regions[ri];
        plot::Series s;
        s.label = label + ", " + name;
        s.lines = !after;
        s.color = plot::palette_color(ri);  // one colour per region, before (lines) and after (points)
        for (const auto& a : st.amplitudes) {
          const analysis::Structure_ensemble* e = ensemble_of(a);
          if (a.amplitude <= 0 || !e || e->configurations == 0) continue;
          const analysis::Mean_sem m = analysis::finite_mean_sem(e->region(region).*q.series);
          if (!std::isfinite(m.mean)) continue;
          s.x.push_back(a.amplitude);
          s.y.push_back(m.mean);
          s.err.push_back(std::isfinite(m.sem) ? m.sem : 0);
        }
        if (!s.x.empty()) p.series.push_back(std::move(s));
      }
    };
    add("deposits", false, [](const Amplitude_results& a) { return a.structure ? &*a.structure : nullptr; });
    for (std::size_t ai = 0; ai < st.scene.container.apertures.size(); ++ai)
      add("after D = " + num(st.scene.container.apertures[ai]), true,
          [ai](const Amplitude_results& a) -> const analysis::Structure_ensemble* {
            return ai < a.apertures.size() && a.apertures[ai].structure_after ? &*a.apertures[ai].structure_after
                                                                              : nullptr;
          });
    if (!p.series.empty())
      fw.plot(p, q.stem,
              q.caption +
                  ": stored deposits (lines) and clogged discharged states (points), in the whole bed, the "
                  "bulk window and the 60-120\u00b0 cone above the outlet; error bars one standard error "
                  "over the configurations.");
  }
}

}  // namespace

void write_study_figures(Study& st, Figure_part part, const Run_control& control) {
  if (part.count == 0 || part.index >= part.count)
    throw Error("figure part " + std::to_string(part.index) + " of " + std::to_string(part.count) + " does not exist");
  Figure_writer fw{st, st.out / "figures", part, 0, {}};
  io::create_folder(fw.dir);
  st.figures.clear();
  // Snapshots before and after a discharge: the first clogged run of each amplitude.
  for (const auto& a : st.amplitudes) {
    if (a.apertures.empty() || a.apertures[0].outcomes.empty()) continue;
    const auto& r = a.apertures[0];
    const std::size_t k = snapshot_run(r);
    const std::string stem = "snapshot_" + file_label(a.amplitude) + "_D" + num(r.aperture);
    for (const bool after : {false, true}) {
      const std::string s = stem + (after ? "_after" : "_before");
      if (fw.draws())
        fw.later([file = after ? r.discharged_files[k] : a.deposit_files[k], png = fw.dir / (s + ".png"),
                  svg = fw.dir / (s + ".svg"),
                  title = label_of(a.amplitude) + (after ? ", after the discharge" : ", before the discharge") +
                          " (D = " + num(r.aperture) +
                          ")"] { plot::write_snapshot(io::read_packing(file), png, &svg, title); });
      fw.add(s, std::string(after ? "After" : "Before") + " the discharge through D = " + num(r.aperture) + " (" +
                    label_of(a.amplitude) +
                    "): disks, thin blue lines for contacts, thick red lines joining mutually stable disks (arches).");
    }
  }
  // Packing fraction against tap number.
  const fs::path phi_csv = st.out / "ensembles" / "phi_vs_tap.csv";
  if (fs::exists(phi_csv)) chain_figures(fw, Csv_table::read(phi_csv));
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
      const double eb = corrected_sem(a, 0, b.sem), eg = corrected_sem(a, 1, g.sem);
      bulk.x.push_back(a.amplitude);
      bulk.y.push_back(b.mean);
      bulk.err.push_back(std::isfinite(eb) ? eb : 0);
      global.x.push_back(a.amplitude);
      global.y.push_back(g.mean);
      global.err.push_back(std::isfinite(eg) ? eg : 0);
    }
    if (bulk.x.size() >= 1) {
      p.series = {bulk, global};
      fw.plot(p, "phi_vs_amplitude",
              "Mean packing fraction of the stored deposits against the tap amplitude; error bars one standard "
              "error corrected for the correlation of the deposits of a chain (docs/statistics.md).");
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
        const double e = ai < a.statistics.avalanches.size() && a.statistics.avalanches[ai].analysed
                             ? a.statistics.avalanches[ai].stats.sem_corrected
                             : a.apertures[ai].stats.all.sem;
        s.err.push_back(std::isfinite(e) ? e : 0);
      }
      if (!s.x.empty()) p.series.push_back(std::move(s));
    }
    if (!p.series.empty())
      fw.plot(p, "mean_avalanche",
              "Mean avalanche size against the tap amplitude, one curve per aperture; error bars one standard "
              "error corrected for the correlation of the deposits of a chain.");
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
          s.y.push_back(static_cast<double>(h[k]) /
                        static_cast<double>(std::max<std::size_t>(1, a.deposit_files.size())));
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
  structure_figures(fw);
  fw.draw(study_threads(st, control));
}

namespace {

// summary.json's view of a structure ensemble: per region the means over the configurations
// (with their standard errors and the number of configurations where the region had
// disks), the pooled counts and the coordination distribution; the distributions of
// local_phi are in structure/distributions.csv.
nlohmann::json structure_json(const analysis::Structure_ensemble& e) {
  nlohmann::json j;
  j["configurations"] = e.configurations;
  const auto g = analysis::finite_mean_sem(e.psi6_global);
  j["psi6_global"] = to_json_or_null(g.mean);
  j["psi6_global_sem"] = to_json_or_null(g.sem);
  nlohmann::json regions;
  for (const Structure_region r : analysis::structure_regions) {
    const auto& rs = e.region(r);
    nlohmann::json jr;
    jr["disks"] = rs.disks;
    jr["contacts"] = rs.contacts;
    jr["configurations"] = analysis::finite_mean_sem(rs.mean_coordination).n;
    const std::pair<const char*, const std::vector<double>*> series[] = {{"mean_coordination", &rs.mean_coordination},
                                                                         {"psi6_mean", &rs.psi6_mean},
                                                                         {"mean_local_phi", &rs.mean_local_phi},
                                                                         {"phi", &rs.phi},
                                                                         {"anisotropy", &rs.anisotropy},
                                                                         {"fabric_major", &rs.fabric_major}};
    for (const auto& [name, values] : series) {
      const auto m = analysis::finite_mean_sem(*values);
      jr[name] = to_json_or_null(m.mean);
      jr[std::string(name) + "_sem"] = to_json_or_null(m.sem);
    }
    double disks = 0;
    for (std::size_t n : rs.coordination_counts) disks += static_cast<double>(n);
    nlohmann::json z = nlohmann::json::array();
    for (std::size_t n : rs.coordination_counts) z.push_back(static_cast<double>(n) / disks);
    jr["coordination_distribution"] = z;
    regions[std::string(analysis::region_name(r))] = jr;
  }
  j["regions"] = regions;
  return j;
}

nlohmann::json structure_json_or_null(const std::optional<analysis::Structure_ensemble>& e) {
  return e && e->configurations > 0 ? structure_json(*e) : nlohmann::json(nullptr);
}

}  // namespace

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
    ja["deposits"] = a.deposit_files.size();
    ja["packing_fraction_mean"] = to_json_or_null(b.mean);
    ja["packing_fraction_sem"] = to_json_or_null(b.sem);
    ja["packing_fraction_global_mean"] = to_json_or_null(g.mean);
    ja["packing_fraction_global_sem"] = to_json_or_null(g.sem);
    ja["fraction_in_arches"] = to_json_or_null(fa.mean);
    statistics_json(ja, a);
    if (sc.structure) ja["structure"] = structure_json_or_null(a.structure);
    nlohmann::json jd = nlohmann::json::array();
    for (std::size_t ai = 0; ai < a.apertures.size(); ++ai) {
      const auto& r = a.apertures[ai];
      if (r.outcomes.empty()) continue;
      const auto fafter = mean_sem(fractions(r.arches_after));
      std::vector<double> blocking;
      for (std::size_t k = 0; k < r.arches_after.size(); ++k)
        if (r.outcomes[k].clogged && r.arches_after[k].blocking_size)
          blocking.push_back(static_cast<double>(*r.arches_after[k].blocking_size));
      nlohmann::json e;
      e["amplitude"] = ja["amplitude"];
      e["aperture"] = r.aperture;
      e["deposits"] = a.deposit_files.size();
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
      e["packing_fraction_sem_corrected"] = ja["sem_corrected"];
      e["verdict"] = ja["verdict"];
      std::vector<double> sizes;
      for (const auto& o : r.outcomes) sizes.push_back(static_cast<double>(o.removed));
      const nlohmann::json av =
          ai < a.statistics.avalanches.size() ? observable_json(a.statistics.avalanches[ai]) : independent_json(sizes);
      e["avalanche_sem_corrected"] = av["sem_corrected"];
      e["avalanche_n_eff"] = av["n_eff"];
      e["avalanche_statistics"] = av;
      e["density_csvs"] = r.density_csvs;
      if (sc.structure) {
        e["structure_before"] = structure_json_or_null(r.structure_before);
        e["structure_after"] = structure_json_or_null(r.structure_after);
      }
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
// Equilibration, correlation and verdict of the chains, and the warnings.
void write_chain_section(std::ostringstream& h, const Study& st) {
  bool any = false;
  for (const auto& a : st.amplitudes) any = any || a.statistics.computed;
  if (!any) return;
  h << "<h2>Chains: equilibration, correlation, stationarity</h2>\n"
       "<p>Per amplitude: t0 is the equilibration point detected on the whole per-tap history (the start with the "
       "largest effective sample size); g is the statistical inefficiency (samples per independent sample), per "
       "tap over the production taps and per stored deposit; the corrected error is the naive one times "
       "&radic;g. The verdict tests the production taps for steps and drifts and the stored deposits for a "
       "frozen bed (docs/statistics.md).</p>\n";
  h << "<table><tr><th>A</th><th>replica</th><th>t0 (tap)</th><th>production from</th><th>g per tap</th>"
       "<th>&phi; production</th><th>stored</th><th>g per deposit</th><th>n<sub>eff</sub></th><th>&plusmn; naive</th>"
       "<th>&plusmn; corrected</th><th>verdict</th></tr>\n";
  for (const auto& a : st.amplitudes) {
    const Amplitude_statistics& s = a.statistics;
    if (!s.computed) continue;
    const Observable_statistics* phi = s.observables.empty() ? nullptr : &s.observables[0];
    for (std::size_t k = 0; k < s.chains.size(); ++k) {
      const Chain_statistics& c = s.chains[k];
      const analysis::Series_analysis* sr =
          phi && phi->analysed && k < phi->stats.replicas.size() ? &phi->stats.replicas[k] : nullptr;
      h << "<tr><td>" << num(a.amplitude) << "</td><td>" << c.replica << "</td><td>"
        << (c.analysed ? num(c.t0_tap) : "&ndash;") << "</td><td>" << c.production_start << "</td><td>"
        << (c.analysed ? cell(c.production.region.g, 3) : "&ndash;") << "</td><td>"
        << (c.analysed ? cell(c.production.region.mean) : "&ndash;") << "</td><td>"
        << (sr ? std::to_string(sr->region.n) : "&ndash;") << "</td><td>" << (sr ? cell(sr->region.g, 3) : "&ndash;")
        << "</td><td>" << (sr ? cell(sr->region.n_eff, 3) : "&ndash;") << "</td><td>"
        << (sr ? cell(sr->region.sem, 2) : "&ndash;") << "</td><td>"
        << (sr ? cell(sr->region.sem_corrected, 2) : "&ndash;") << "</td><td>"
        << (c.analysed ? analysis::to_string(c.verdict) : "&ndash;") << "</td></tr>\n";
    }
  }
  h << "</table>\n";
  // Replicas of one amplitude: do the chains sit in one state?
  bool replicas = false;
  for (const auto& a : st.amplitudes) replicas = replicas || a.statistics.production.replicas.size() >= 2;
  if (replicas) {
    h << "<p>Replicas: split R-hat of the per-tap production regions (near 1 when the chains sample one "
         "state), Cochran's Q of the replica means against their corrected errors (k &minus; 1 degrees of "
         "freedom; p &lt; 0.01: the replicas disagree and the error of the mean is the spread of their means, "
         "&plusmn; between).</p>\n"
         "<table><tr><th>A</th><th>replicas</th><th>R-hat</th><th>Q</th><th>p</th><th>I<sup>2</sup></th>"
         "<th>&plusmn; between</th><th>agree</th></tr>\n";
    for (const auto& a : st.amplitudes) {
      const analysis::Replica_analysis& r = a.statistics.production;
      if (r.replicas.size() < 2) continue;
      h << "<tr><td>" << num(a.amplitude) << "</td><td>" << r.replicas.size() << "</td><td>" << cell(r.rhat)
        << "</td><td>" << cell(r.heterogeneity.q, 3) << "</td><td>" << cell(r.heterogeneity.p_value, 2) << "</td><td>"
        << cell(r.heterogeneity.i2, 2) << "</td><td>" << cell(r.sem_between, 2) << "</td><td>"
        << (r.replicas_agree ? "yes" : "no") << "</td></tr>\n";
    }
    h << "</table>\n";
  }
  const auto warnings = study_warnings(st);
  if (warnings.empty()) {
    h << "<p>No warning: every chain is stationary over its production taps.</p>\n";
  } else {
    h << "<h3>Warnings</h3>\n<ul class=\"warnings\">\n";
    for (const auto& w : warnings) h << "<li>" << html_escape(w) << "</li>\n";
    h << "</ul>\n";
  }
}

// Disk-snapshots (disks summed over the snapshots) the viewer of the report holds at most: keeps
// index.html under about 20 MB for large studies (about 110 bytes of JSON per disk with its
// structure fields). Every group gets an equal share and at least one deposit.
constexpr std::size_t report_viewer_budget = 150000;

std::string count_of(std::size_t n, const std::string& what) {
  return std::to_string(n) + " " + what + (n == 1 ? "" : "s");
}

// The structure fields of a snapshot; none for an emptied silo (no disks, no cells).
std::vector<viewer::Disk_field> structure_fields(const Packing& p) {
  return p.size() == 0 ? std::vector<viewer::Disk_field>{} : viewer::structure_fields(p);
}

// The viewer's data (docs/viewer.md): one group per amplitude and aperture (per amplitude when
// nothing was discharged), the stored deposits in order, each followed by its discharged state;
// colour by the structure fields; the density overlays are the study's ensemble means.
viewer::Viewer_data report_viewer_data(const Study& st) {
  std::vector<std::pair<const Amplitude_results*, const Amplitude_results::Aperture_results*>> groups;
  for (const auto& a : st.amplitudes) {
    if (a.deposit_files.empty()) continue;
    bool any = false;
    for (const auto& r : a.apertures)
      if (!r.discharged_files.empty()) {
        groups.emplace_back(&a, &r);
        any = true;
      }
    if (!any) groups.emplace_back(&a, a.apertures.empty() ? nullptr : &a.apertures.front());
  }
  viewer::Viewer_data data;
  data.title = st.scene.run.name;
  if (groups.empty()) return data;
  const std::size_t share = report_viewer_budget / groups.size();
  for (const auto& [a, r] : groups) {
    const bool discharged = r && !r->discharged_files.empty();
    viewer::Group g;
    std::size_t disks = 0, shown = 0;
    for (std::size_t k = 0; k < a->deposit_files.size(); ++k) {
      // Read from the folder: only the snapshots shown are held, inside the viewer's budget.
      Packing before = io::read_packing(a->deposit_files[k]);
      Packing after = discharged ? io::read_packing(r->discharged_files[k]) : Packing{};
      const std::size_t cost = before.size() + after.size();
      if (shown > 0 && disks + cost > share) break;
      disks += cost;
      ++shown;
      const std::string name = "deposit " + std::to_string(k) + " (" + a->deposit_files[k].filename().string() + ")";
      auto fields = structure_fields(before);
      if (!discharged) {
        g.snapshots.push_back({name, std::move(before), std::move(fields), std::nullopt});
        continue;
      }
      auto match = viewer::match_disks(before, after);
      g.snapshots.push_back({name, std::move(before), std::move(fields), std::nullopt});
      const auto& o = r->outcomes[k];
      g.snapshots.push_back({name + " after the discharge (" + (o.clogged ? "clogged, " : "not clogged, ") +
                                 std::to_string(o.removed) + " out)",
                             after, structure_fields(after), std::move(match)});
    }
    g.label = label_of(a->amplitude) + (discharged ? ", D = " + num(r->aperture) : "") + ": " +
              (shown < a->deposit_files.size() ? "first " + std::to_string(shown) + " of " : "") +
              count_of(a->deposit_files.size(), "deposit");
    if (r) {
      const std::size_t clogged = discharged ? r->stats.clogged : a->deposit_files.size();
      const std::string runs = discharged ? count_of(clogged, "clogged run") : count_of(clogged, "deposit");
      // In the order of the density CSVs (the scene's), a file name ending in _<stem>.csv.
      for (const std::string& file : r->density_csvs) {
        const auto it = std::find_if(r->density.begin(), r->density.end(), [&](const auto& e) {
          const std::string tail = "_" + e.first + ".csv";
          return file.size() >= tail.size() && file.compare(file.size() - tail.size(), tail.size(), tail) == 0;
        });
        if (it == r->density.end()) continue;
        const analysis::Density_before_after& maps = it->second;
        viewer::Density_overlay d;
        d.name = viewer::density_overlay_name(maps.before.params);
        d.before = maps.before;
        d.before_label = (discharged ? "mean before, " : "mean of ") + runs;
        if (discharged) {
          d.after = maps.after;
          d.after_label = "mean after, " + runs;
        }
        g.density.push_back(std::move(d));
      }
    }
    data.groups.push_back(std::move(g));
  }
  return data;
}

// The structure summary: one row per ensemble (the stored deposits of each amplitude,
// and the clogged runs of each aperture before and after the discharge).
void write_structure_table(std::ostringstream& h, const Study& st) {
  h << "<h2>Structure</h2>\n<p>Per-grain structure (power cells, docs/structure.md): means over the "
       "configurations of the whole-bed values (&plusmn; one standard error); local &phi; over the cells below "
       "the free surface; per-configuration values in <a href=\"structure/configurations.csv\">"
       "structure/configurations.csv</a>, distributions in <a href=\"structure/distributions.csv\">"
       "structure/distributions.csv</a>.</p>\n"
       "<table><tr><th>A</th><th>ensemble</th><th>configurations</th><th>mean Z</th><th>&plusmn;</th>"
       "<th>Z bulk</th><th>&lt;|&psi;<sub>6</sub>|&gt;</th><th>&plusmn;</th><th>local &phi;</th><th>&phi; bulk "
       "cells</th><th>fabric anisotropy</th><th>&plusmn;</th></tr>\n";
  auto row = [&](double amplitude, const std::string& what, const analysis::Structure_ensemble& e) {
    const auto& all = e.region(Structure_region::all);
    const auto& bulk = e.region(Structure_region::bulk);
    const auto z = analysis::finite_mean_sem(all.mean_coordination), psi = analysis::finite_mean_sem(all.psi6_mean),
               an = analysis::finite_mean_sem(all.anisotropy);
    h << "<tr><td>" << (amplitude > 0 ? num(amplitude) : "&ndash;") << "</td><td>" << html_escape(what) << "</td><td>"
      << e.configurations << "</td><td>" << cell(z.mean) << "</td><td>" << cell(z.sem, 2) << "</td><td>"
      << cell(analysis::finite_mean_sem(bulk.mean_coordination).mean) << "</td><td>" << cell(psi.mean) << "</td><td>"
      << cell(psi.sem, 2) << "</td><td>" << cell(analysis::finite_mean_sem(all.mean_local_phi).mean) << "</td><td>"
      << cell(analysis::finite_mean_sem(bulk.phi).mean) << "</td><td>" << cell(an.mean) << "</td><td>"
      << cell(an.sem, 2) << "</td></tr>\n";
  };
  for (const auto& a : st.amplitudes) {
    if (a.structure) row(a.amplitude, "stored deposits", *a.structure);
    for (const auto& r : a.apertures) {
      if (r.structure_before && r.structure_before->configurations > 0)
        row(a.amplitude, "clogged at D = " + num(r.aperture) + ", before", *r.structure_before);
      if (r.structure_after && r.structure_after->configurations > 0)
        row(a.amplitude, "clogged at D = " + num(r.aperture) + ", after", *r.structure_after);
    }
  }
  h << "</table>\n";
}

}  // namespace

void write_study_report_viewer(const Study& st, const viewer::Text_sink& out) {
  if (!st.scene.figures.enabled) return;
  const viewer::Viewer_data data = report_viewer_data(st);
  if (data.groups.empty()) return;
  out("<h2>Packings</h2>\n<p>The stored deposits and their discharged states, one set per amplitude and "
      "aperture (docs/viewer.md): drag to pan, wheel to zoom, point at or click a disk for its supports and "
      "arch. Lengths in disk diameters; density overlays are the means of the density CSVs.</p>\n");
  viewer::write_viewer_element(data, out);
}

void write_study_report_viewer(const Study& st, const fs::path& file) {
  io::Atomic_file_writer out(file);
  write_study_report_viewer(st, [&](std::string_view piece) { out.write(piece); });
  out.commit();
}

void write_study_report(const Study& st, const std::optional<fs::path>& viewer_file) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>silo: " << html_escape(st.scene.run.name)
    << "</title>\n<style>body{font-family:sans-serif;max-width:1100px;margin:2em auto}table{border-collapse:collapse}"
       "td,th{border:1px solid #aaa;padding:3px 8px;text-align:right}figure{margin:1.5em 0}img{max-width:100%}"
       "pre{background:#f4f4f4;padding:1em;overflow:auto}</style>\n<link rel=\"icon\" href=\"data:,\">\n"
    << viewer::viewer_assets() << "</head><body>\n";
  h << "<h1>silo study: " << html_escape(st.scene.run.name) << "</h1>\n";
  h << "<p>" << st.scene.particles.count << " disks in a box " << num(st.scene.container.width)
    << " diameters wide, step &delta; = " << num(st.scene.deposition.delta)
    << ". Files: <a href=\"summary.json\">summary.json</a>, "
    << "<a href=\"scene.toml\">scene.toml</a>, density CSVs in <a href=\"density/\">density/</a>.</p>\n";
  h << "<h2>Summary</h2>\n<table><tr><th>A</th><th>D</th><th>deposits</th><th>&phi; (bulk)</th><th>&plusmn;</th>"
       "<th>&plusmn; corrected</th><th>n<sub>eff</sub></th><th>verdict</th><th>in "
       "arches</th><th>discharges</th><th>clogged</th><th>mean avalanche</th><th>&plusmn;</th>"
       "<th>in arches after</th></tr>\n";
  for (const auto& a : st.amplitudes) {
    const auto b = mean_sem(a.phi_bulk), fa = mean_sem(fractions(a.arches_before));
    auto row_start = [&] { h << "<tr><td>" << (a.amplitude > 0 ? num(a.amplitude) : "&ndash;") << "</td>"; };
    const Amplitude_statistics& s = a.statistics;
    const bool phi_ok = s.computed && !s.observables.empty() && s.observables[0].analysed;
    const double n_eff = !s.computed ? static_cast<double>(b.n) : phi_ok ? s.observables[0].stats.n_eff : NAN;
    const std::string verdict = !s.computed ? "independent" : s.analysed ? analysis::to_string(s.verdict) : "&ndash;";
    const std::string stats_cells =
        "<td>" + cell(corrected_sem(a, 0, b.sem), 2) + "</td><td>" + cell(n_eff, 3) + "</td><td>" + verdict + "</td>";
    bool any = false;
    for (const auto& r : a.apertures) {
      if (r.outcomes.empty()) continue;
      any = true;
      row_start();
      h << "<td>" << num(r.aperture) << "</td><td>" << a.deposit_files.size() << "</td><td>" << cell(b.mean)
        << "</td><td>" << cell(b.sem, 2) << "</td>" << stats_cells << "<td>" << cell(fa.mean, 3) << "</td><td>"
        << r.stats.runs << "</td><td>" << r.stats.clogged << "</td><td>" << cell(r.stats.all.mean) << "</td><td>"
        << cell(r.stats.all.sem, 2) << "</td><td>" << cell(mean_sem(fractions(r.arches_after)).mean, 3)
        << "</td></tr>\n";
    }
    if (!any) {
      row_start();
      h << "<td>&ndash;</td><td>" << a.deposit_files.size() << "</td><td>" << cell(b.mean) << "</td><td>"
        << cell(b.sem, 2) << "</td>" << stats_cells << "<td>" << cell(fa.mean, 3)
        << "</td><td colspan=\"5\">no discharge</td></tr>\n";
    }
  }
  h << "</table>\n";
  write_chain_section(h, st);
  if (st.scene.structure) write_structure_table(h, st);
  // The page goes to the file as it is made (the viewer's data and the inline figures
  // are tens of MB for a reference study): `h` holds one section at a time.
  io::Atomic_file_writer page(st.out / "index.html");
  const auto flush = [&] {
    page.write(h.view());
    h.str({});
  };
  flush();
  if (viewer_file) {  // copied a piece at a time: the section is tens of MB for a reference study
    std::ifstream in(*viewer_file, std::ios::binary);
    if (!in) throw Error(viewer_file->string() + ": cannot read the report's viewer section");
    std::string piece(1 << 20, '\0');
    while (in) {
      in.read(piece.data(), static_cast<std::streamsize>(piece.size()));
      page.write(std::string_view(piece.data(), static_cast<std::size_t>(in.gcount())));
    }
    if (!in.eof()) throw Error(viewer_file->string() + ": cannot read the report's viewer section");
  } else
    write_study_report_viewer(st, [&](std::string_view piece) { page.write(piece); });
  h << "<h2>Figures</h2>\n";
  for (std::size_t k = 0; k < st.figures.size(); ++k) {
    const std::string& f = st.figures[k];
    const auto it = st.captions.find(f);
    const std::string stem = f.substr(0, f.size() - 4);
    const fs::path svg = st.out / "figures" / (stem + ".svg");
    h << "<figure id=\"" << html_escape(stem) << "\">";
    flush();
    if (fs::exists(svg))
      page.write(viewer::inline_svg(io::read_file(svg), "f" + std::to_string(k) + "-"));
    else
      h << "<img src=\"figures/" << f << "\" alt=\"" << html_escape(stem) << "\">";
    h << "<figcaption>" << html_escape(it != st.captions.end() ? it->second : stem) << " <a href=\"figures/" << f
      << "\">PNG</a>" << (fs::exists(svg) ? " <a href=\"figures/" + stem + ".svg\">SVG</a>" : std::string())
      << "</figcaption></figure>\n";
  }
  h << "<h2>Scene</h2>\n<pre>" << html_escape(scene_to_toml(st.scene)) << "</pre>\n</body></html>\n";
  flush();
  page.commit();
}

}  // namespace silo::study
