#include "study/accuracy_study.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <sstream>
#include <thread>

#include "analysis/arches.h"
#include "analysis/packing_fraction.h"
#include "analysis/statistics.h"
#include "core/check.h"
#include "core/discharge.h"
#include "core/error.h"
#include "core/filling.h"
#include "core/format.h"
#include "core/parallel.h"
#include "core/random.h"
#include "core/size_distributions.h"
#include "core/tapping.h"
#include "core/validate.h"
#include "study/run_control.h"

namespace silo::study {
namespace {

// The shared definition, with 0 (not NaN) where it is undefined, as the
// report's table prints it.
analysis::Mean_sem mean_sem(const std::vector<double>& v) {
  analysis::Mean_sem m = analysis::mean_sem(v);
  if (!std::isfinite(m.mean) && v.empty()) m.mean = 0;
  if (v.size() < 2) m.sem = 0;
  return m;
}

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

const char* numeric_name(geo::Numeric_mode m) {
  switch (m) {
    case geo::Numeric_mode::filtered: return "filtered";
    case geo::Numeric_mode::plain_double: return "double";
    case geo::Numeric_mode::extended: return "extended";
  }
  return "?";
}

Deposition_options engine_with(double delta, geo::Numeric_mode numeric, geo::Index_kind index) {
  Deposition_options o;
  o.delta = delta;
  o.numeric = numeric;
  o.index = index;
  return o;
}

void record_check(Chain_measurement& m, const Packing& p) {
  const Check_report c = check_packing(p);
  m.max_overlap = std::max(m.max_overlap, c.max_overlap);
  m.max_support_gap = std::max(m.max_support_gap, c.max_support_gap);
  if (!c.valid()) ++m.invalid_packings;
  ++m.packings;
}

std::string fixed(double v, int digits) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string sci(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.1e", v);
  return buf;
}

std::string machine_name() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(' ', colon + 1));
    }
  return "unknown";
}

std::string today() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d", std::gmtime(&t));
  return buf;
}

}  // namespace

std::vector<Accuracy_setting> default_accuracy_settings() {
  using geo::Index_kind;
  using geo::Numeric_mode;
  std::vector<Accuracy_setting> s;
  for (double d : {0.1, 0.05, 0.02, 0.01, 0.0062, 0.004, 0.002, 0.001})
    s.push_back({"delta", engine_with(d, Numeric_mode::filtered, Index_kind::grid)});
  s.push_back({"numeric", engine_with(0.0062, Numeric_mode::plain_double, Index_kind::grid)});
  s.push_back({"numeric", engine_with(0.0062, Numeric_mode::extended, Index_kind::grid)});
  s.push_back({"index", engine_with(0.0062, Numeric_mode::filtered, Index_kind::delaunay)});
  s.push_back({"reference", engine_with(0.001, Numeric_mode::extended, Index_kind::grid)});
  return s;
}

std::string setting_label(const Deposition_options& e) {
  return "delta=" + number(e.delta) + " " + numeric_name(e.numeric) + " " + geo::to_string(e.index);
}

void Accuracy_study_options::validate() const {
  Filling_spec filling;
  filling.n = n;
  filling.width = width;
  filling.fill_fraction = fill_fraction;
  Filling_names names;
  names.n = "--n", names.width = "--width", names.fill_fraction = "fill_fraction";
  require_disk_count(static_cast<std::int64_t>(std::min<std::size_t>(n, INT64_MAX)), "--n");
  validate_filling(filling, names);
  if (chains < 2) throw Error("--deposits " + std::to_string(chains) + " must be >= 2 (a standard error needs two)");
  require_non_negative_count(taps, "--taps");
  if (skip_taps < 0 || skip_taps >= taps)
    throw Error("--skip-taps " + std::to_string(skip_taps) + " must be in [0, --taps)");
  require_amplitude(amplitude, "--amplitude");
  require_aperture(aperture, width, "--aperture");
  require_non_negative_count(mc_sweeps, "--mc-sweeps");
  require_thread_count(threads < 0 ? 0 : threads, "--threads");
}

Chain_measurement run_accuracy_chain(const Deposition_options& engine, const Accuracy_study_options& o, std::size_t k) {
  Rng rng(o.seed, k);
  Chain_measurement m;
  Container box;
  box.width = o.width;
  Filling_options fill;
  fill.packing_fraction = o.fill_fraction;
  fill.clearance = 2 * engine.delta + 1e-6;  // as in the ensembles (study/ensemble.cpp)
  Packing p = random_filling(box, std::vector<double>(o.n, 0.5), fill, rng);
  Deposition_options d = engine;
  d.progress = nullptr;
  d.seed = rng.next();
  const std::uint64_t discharge_seed = rng.next();

  double t0 = thread_cpu_seconds();
  deposit(p, d);
  m.deposit_cpu_seconds = thread_cpu_seconds() - t0;
  record_check(m, p);

  Tap_options tap_options;
  tap_options.amplitude = o.amplitude;
  tap_options.mc_sweeps = o.mc_sweeps;
  tap_options.deposition = d;
  validate_tap_options(tap_options);  // once for the chain: its taps use tap_validated
  double phi_sum = 0, arch_sum = 0;
  int recorded = 0;
  for (int t = 1; t <= o.taps; ++t) {
    t0 = thread_cpu_seconds();
    tap_validated(p, tap_options, rng);
    m.tap_cpu_seconds += thread_cpu_seconds() - t0;
    record_check(m, p);
    if (t > o.skip_taps) {
      phi_sum += bulk_packing_fraction(p, o.bulk_margin);
      arch_sum += analysis::analyse_arches(p).fraction_in_arches;
      ++recorded;
    }
  }
  m.mean_phi_bulk = recorded > 0 ? phi_sum / recorded : NAN;
  m.mean_fraction_in_arches = recorded > 0 ? arch_sum / recorded : NAN;

  Deposition_options dd = d;
  dd.seed = discharge_seed;
  const Discharge_result r = discharge(p, o.aperture, dd);
  m.avalanche = r.avalanche();
  m.clogged = r.clogged;
  record_check(m, p);
  return m;
}

Accuracy_row run_accuracy_setting(const Accuracy_setting& setting, const Accuracy_study_options& o) {
  o.validate();
  Accuracy_row row;
  row.setting = setting;
  row.chains.resize(static_cast<std::size_t>(o.chains));
  const auto start = std::chrono::steady_clock::now();
  run_jobs_in_parallel(row.chains.size(), o.threads,
                       [&](std::size_t k) { row.chains[k] = run_accuracy_chain(setting.engine, o, k); });
  row.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::vector<double> phi, avalanche;
  double deposit_s = 0, tap_s = 0, arches = 0, clogged = 0;
  for (const Chain_measurement& c : row.chains) {
    phi.push_back(c.mean_phi_bulk);
    avalanche.push_back(static_cast<double>(c.avalanche));
    deposit_s += c.deposit_cpu_seconds;
    tap_s += c.tap_cpu_seconds;
    arches += c.mean_fraction_in_arches;
    clogged += c.clogged ? 1 : 0;
    row.max_overlap = std::max(row.max_overlap, c.max_overlap);
    row.max_support_gap = std::max(row.max_support_gap, c.max_support_gap);
    row.invalid_packings += c.invalid_packings;
    row.packings += c.packings;
  }
  const auto chains = static_cast<double>(row.chains.size());
  row.ms_per_deposit = 1e3 * deposit_s / chains;
  row.ms_per_tap = o.taps > 0 ? 1e3 * tap_s / (chains * o.taps) : 0;
  const analysis::Mean_sem p = mean_sem(phi), a = mean_sem(avalanche);
  row.phi_mean = p.mean;
  row.phi_sem = p.sem;
  row.avalanche_mean = a.mean;
  row.avalanche_sem = a.sem;
  row.fraction_in_arches = arches / chains;
  row.clog_fraction = clogged / chains;
  return row;
}

void compare_with_reference(std::vector<Accuracy_row>& rows, std::size_t reference) {
  if (reference >= rows.size()) throw Error("reference setting " + std::to_string(reference) + " does not exist");
  const Accuracy_row ref = rows[reference];
  auto z = [](double m, double s, double m_ref, double s_ref) {
    const double e = std::sqrt(s * s + s_ref * s_ref);
    if (e > 0) return (m - m_ref) / e;
    return m == m_ref ? 0.0 : (m > m_ref ? INFINITY : -INFINITY);
  };
  for (Accuracy_row& r : rows) {
    r.z_phi = z(r.phi_mean, r.phi_sem, ref.phi_mean, ref.phi_sem);
    r.z_avalanche = z(r.avalanche_mean, r.avalanche_sem, ref.avalanche_mean, ref.avalanche_sem);
  }
}

std::vector<Accuracy_row> run_accuracy_study(const std::vector<Accuracy_setting>& settings,
                                             const Accuracy_study_options& options, std::size_t reference,
                                             const std::function<void(const Accuracy_row&)>& row_done) {
  options.validate();
  if (reference >= settings.size()) throw Error("reference setting " + std::to_string(reference) + " does not exist");
  std::vector<Accuracy_row> rows;
  for (const Accuracy_setting& s : settings) {
    rows.push_back(run_accuracy_setting(s, options));
    if (row_done) row_done(rows.back());
  }
  compare_with_reference(rows, reference);
  return rows;
}

std::string format_accuracy_csv(const std::vector<Accuracy_row>& rows) {
  std::ostringstream c;
  c << "group,delta,numeric,index,label,chains,ms_per_deposit,ms_per_tap,phi_mean,phi_sem,z_phi,avalanche_mean,"
       "avalanche_sem,z_avalanche,fraction_in_arches,clog_fraction,max_overlap,max_support_gap,invalid_packings,"
       "packings,wall_seconds\n";
  for (const Accuracy_row& r : rows) {
    const auto& e = r.setting.engine;
    const std::string label = setting_label(e);
    std::istringstream parts(label);
    std::string d, numeric, index;
    parts >> d >> numeric >> index;
    c << r.setting.group << ',' << format_double(e.delta) << ',' << numeric << ',' << index << ",\"" << label << "\","
      << r.chains.size() << ',' << format_double(r.ms_per_deposit) << ',' << format_double(r.ms_per_tap) << ','
      << format_double(r.phi_mean) << ',' << format_double(r.phi_sem) << ',' << format_double(r.z_phi) << ','
      << format_double(r.avalanche_mean) << ',' << format_double(r.avalanche_sem) << ',' << format_double(r.z_avalanche)
      << ',' << format_double(r.fraction_in_arches) << ',' << format_double(r.clog_fraction) << ','
      << format_double(r.max_overlap) << ',' << format_double(r.max_support_gap) << ',' << r.invalid_packings << ','
      << r.packings << ',' << format_double(r.wall_seconds) << '\n';
  }
  return c.str();
}

std::string format_accuracy_markdown(const Accuracy_study_options& s, const std::vector<Accuracy_row>& rows,
                                     const std::string& command, const std::string& csv_path, double total_seconds) {
  std::ostringstream m;
  m << "# Speed against accuracy, measured\n\n"
    << "docs/protocol.md section 8. Generated by `silo study-accuracy` (apps/cmd_study_accuracy.cpp, "
       "study/accuracy_study.h).\n\n"
    << "- Machine: `" << machine_name() << "` (`lscpu | grep 'Model name'`), " << std::thread::hardware_concurrency()
    << " hardware threads\n"
    << "- Date: " << today() << "\n"
    << "- Command (Release build): `" << command << "`\n"
    << "- Whole study: " << fixed(total_seconds, 0) << " s wall time\n\n"
    << "## The ensemble\n\n"
    << s.chains << " independent chains per setting (chain k uses Rng stream k of seed " << s.seed
    << ", the same seeds under every setting). Each chain: random filling (fill fraction "
    << format_double(s.fill_fraction) << ") of N = " << s.n << " monodisperse disks in W = " << format_double(s.width)
    << ", deposit; " << s.taps << " taps at A = " << format_double(s.amplitude) << " (" << s.mc_sweeps
    << " Monte Carlo sweeps each), the bulk packing fraction (margin " << format_double(s.bulk_margin)
    << ") and the fraction of disks in arches of taps " << s.skip_taps + 1 << ".." << s.taps
    << " recorded; then one discharge of the final deposit through D = " << format_double(s.aperture) << ".\n\n"
    << "- *ms/deposit*: CPU time of the initial deposit (thread CPU time, mean over chains); *ms/tap*: CPU time "
       "per tap (expansion, Monte Carlo, redeposition).\n"
    << "- *phi*: mean over chains of each chain's mean bulk packing fraction, +- its standard error (chains are "
       "independent; taps within a chain are not, so the error is taken over chain means).\n"
    << "- *avalanche*: mean number of disks removed by the discharge, +- standard error over chains.\n"
    << "- *z*: (mean - reference mean) / sqrt(sem^2 + sem_ref^2). The reference is the most accurate setting "
       "(delta 0.001, extended precision). Every setting uses the same seeds, so where two settings give "
       "correlated results this combined error overstates the error of the difference: |z| < 2 is agreement "
       "within statistical error, not a proof of equality.\n"
    << "- *overlap*, *gap*: the largest overlap and support gap (diameters) over all " << rows.front().packings
    << " packings of the setting (initial deposits, every tap, the discharged states), from check_packing; "
       "*invalid*: packings that check_packing rejects (tolerance 1e-9).\n\n"
    << "## Results\n\n"
    << "| setting | ms/deposit | ms/tap | phi | z(phi) | avalanche | z(aval.) | in arches | clogged | overlap | gap "
       "| invalid |\n"
    << "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
  for (const Accuracy_row& r : rows) {
    std::string label = setting_label(r.setting.engine);
    if (r.setting.group == "reference") label = "**" + label + "** (reference)";
    const auto& e = r.setting.engine;
    if (e.delta == 0.0062 && e.numeric == geo::Numeric_mode::filtered && e.index == geo::Index_kind::grid)
      label += " (default)";
    m << "| " << label << " | " << fixed(r.ms_per_deposit, 1) << " | " << fixed(r.ms_per_tap, 1) << " | "
      << fixed(r.phi_mean, 4) << " +- " << fixed(r.phi_sem, 4) << " | " << fixed(r.z_phi, 2) << " | "
      << fixed(r.avalanche_mean, 1) << " +- " << fixed(r.avalanche_sem, 1) << " | " << fixed(r.z_avalanche, 2) << " | "
      << fixed(r.fraction_in_arches, 3) << " | " << fixed(r.clog_fraction, 2) << " | " << sci(r.max_overlap) << " | "
      << sci(r.max_support_gap) << " | " << r.invalid_packings << " |\n";
  }
  m << "\nThe same numbers, unrounded: `" << (csv_path.empty() ? std::string("(no CSV written)") : csv_path) << "`.\n";
  return m.str();
}

}  // namespace silo::study
