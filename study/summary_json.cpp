// summary.json of a finished study (docs/formats.md): per amplitude and aperture the
// packing fractions, the chains' statistics, the discharges and the structure
// (write_study_summary, study/pipeline.h).
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "analysis/statistics.h"
#include "analysis/structure_ensemble.h"
#include "core/io/atomic_file.h"
#include "study/command_json.h"
#include "study/pipeline.h"
#include "study/report_values.h"

namespace silo::study {

namespace {

using analysis::Structure_region;

// Replicas combined (k >= 2), the fields of `silo stats --replica-column`: split R-hat,
// Cochran's test of the replica means, the error from their spread, and whether they agree.
void replica_json(nlohmann::json& j, const analysis::Replica_analysis& r) {
  j["rhat"] = number_or_null(r.rhat);
  j["replicas_agree"] = r.replicas_agree;
  j["sem_between"] = number_or_null(r.sem_between);
  j["heterogeneity"] = {{"q", number_or_null(r.heterogeneity.q)},
                        {"p_value", number_or_null(r.heterogeneity.p_value)},
                        {"i2", number_or_null(r.heterogeneity.i2)}};
}

// The fields of silo stats (docs/formats.md) for one observable of the stored deposits.
nlohmann::json observable_json(const Observable_statistics& o) {
  nlohmann::json j;
  const auto& r = o.stats;
  j["analysed"] = o.analysed;
  j["n"] = r.n;
  j["mean"] = number_or_null(r.mean);
  j["sem"] = number_or_null(r.sem);
  j["g"] = number_or_null(r.g);
  j["tau_int"] = number_or_null(r.g / 2);
  j["n_eff"] = number_or_null(r.n_eff);
  j["sem_corrected"] = number_or_null(r.sem_corrected);
  j["verdict"] = o.analysed ? nlohmann::json(analysis::to_string(r.verdict)) : nlohmann::json(nullptr);
  if (r.replicas.size() >= 2) replica_json(j, r);
  return j;
}

// Plain deposits are independent by construction: g = 1 exactly.
nlohmann::json independent_json(const std::vector<double>& v) {
  const auto m = analysis::finite_mean_sem(v);
  nlohmann::json j;
  j["analysed"] = m.n >= 2;
  j["n"] = m.n;
  j["mean"] = number_or_null(m.mean);
  j["sem"] = number_or_null(m.sem);
  j["g"] = 1.0;
  j["tau_int"] = 0.5;
  j["n_eff"] = m.n;
  j["sem_corrected"] = number_or_null(m.sem);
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
    stats["fraction_in_arches"] = independent_json(arch_fractions(a.arches_before));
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
  ja["t0"] = number_or_null(t0);
  ja["production_start"] = s.chains.empty() ? nlohmann::json(nullptr) : nlohmann::json(s.chains[0].production_start);
  ja["g_per_tap"] = number_or_null(s.g_per_tap);
  ja["tau_int_taps"] = number_or_null(s.g_per_tap / 2);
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
      jc["mean"] = number_or_null(p.region.mean);
      jc["g_per_tap"] = number_or_null(p.region.g);
      jc["n_eff"] = number_or_null(p.region.n_eff);
      jc["sem_corrected"] = number_or_null(p.region.sem_corrected);
      jc["verdict"] = analysis::to_string(c.verdict);
      jc["verdict_values"] = analysis::to_string(p.verdict);
      nlohmann::json changes = nlohmann::json::array();
      for (std::size_t q = 0; q < p.changes.size(); ++q) {
        const auto& ch = p.changes[q];
        changes.push_back({{"tap", c.change_taps[q]},
                           {"mean_before", ch.mean_before},
                           {"mean_after", ch.mean_after},
                           {"p_value", number_or_null(ch.p_value)}});
      }
      jc["change_points"] = changes;
      jc["thirds_p_value"] = number_or_null(p.thirds.p_value);
      jc["repeat_fraction"] = p.repeats;
    }
    if (c.positions)
      jc["positions"] = {{"deposits", c.positions->deposits()},
                         {"max_escaped_fraction", number_or_null(c.positions->max_escaped_fraction())},
                         {"last_mean_displacement", number_or_null(c.positions->last_mean_displacement())},
                         {"frozen", c.positions->is_frozen()}};
    chains.push_back(jc);
  }
  ja["chains"] = chains;
  if (s.chains.size() >= 2) replica_json(ja, s.production);
  ja["warnings"] = s.warnings;
  ja["statistics"] = stats;
}

// summary.json's view of a structure ensemble: per region the means over the configurations
// (with their standard errors and the number of configurations where the region had
// disks), the pooled counts and the coordination distribution; the distributions of
// local_phi are in structure/distributions.csv.
nlohmann::json structure_json(const analysis::Structure_ensemble& e) {
  nlohmann::json j;
  j["configurations"] = e.configurations;
  const auto g = analysis::finite_mean_sem(e.psi6_global);
  j["psi6_global"] = number_or_null(g.mean);
  j["psi6_global_sem"] = number_or_null(g.sem);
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
      jr[name] = number_or_null(m.mean);
      jr[std::string(name) + "_sem"] = number_or_null(m.sem);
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

// The segregation index of the radii (docs/density.md) before and after the discharge, on the
// cells of the rings map (else the first map by name); null without maps.
nlohmann::json segregation_json(const Amplitude_results::Aperture_results& r) {
  if (r.density.empty()) return nullptr;
  const auto it = r.density.count("rings") ? r.density.find("rings") : r.density.begin();
  nlohmann::json j;
  j["cells"] = it->first;
  for (const auto& [name, map] : {std::pair{"before", &it->second.before}, std::pair{"after", &it->second.after}}) {
    j[name] = number_or_null(map->segregation);
    j[std::string(name) + "_sem"] = number_or_null(map->segregation_sem);
    j[std::string(name) + "_configurations"] = map->segregation_configs;
  }
  return j;
}

// discharge.mode = "sequence": the avalanches of an aperture's sequences, pooled over its
// deposits (docs/formats.md, docs/clogging.md).
nlohmann::json sequences_json(const Amplitude_results::Aperture_results::Sequences& q) {
  const analysis::Sequence_statistics& s = q.statistics;
  std::size_t avalanches = 0, clogs = 0, removed = 0;
  for (const auto& rows : q.rows)
    for (const auto& row : rows) {
      ++avalanches;
      clogs += row.avalanche.clogged ? 1 : 0;
      removed += row.avalanche.size;
    }
  nlohmann::json j;
  j["sequences"] = q.rows.size();
  j["avalanches"] = s.clogs;
  j["mean_size"] = number_or_null(s.mean_size);
  j["sem"] = number_or_null(s.sem);
  j["exp_rate"] = number_or_null(s.exp_rate);
  j["ks_p"] = number_or_null(s.ks_p);
  j["clog_probability_per_disk"] = number_or_null(s.clog_probability_per_disk);
  j["statistics"] = study::statistics_json(s);
  j["arches"] = arches_json(q.arches);
  j["all_avalanches"] = avalanches;
  j["clogs"] = clogs;
  j["removed"] = removed;
  return j;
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
    const auto b = analysis::finite_mean_sem(a.phi_bulk), g = analysis::finite_mean_sem(a.phi_global), fa = analysis::finite_mean_sem(arch_fractions(a.arches_before));
    nlohmann::json ja;
    ja["amplitude"] = a.amplitude > 0 ? nlohmann::json(a.amplitude) : nlohmann::json(nullptr);
    ja["deposits"] = a.deposit_files.size();
    ja["packing_fraction_mean"] = number_or_null(b.mean);
    ja["packing_fraction_sem"] = number_or_null(b.sem);
    ja["packing_fraction_global_mean"] = number_or_null(g.mean);
    ja["packing_fraction_global_sem"] = number_or_null(g.sem);
    ja["fraction_in_arches"] = number_or_null(fa.mean);
    statistics_json(ja, a);
    if (sc.structure) ja["structure"] = structure_json_or_null(a.structure);
    nlohmann::json jd = nlohmann::json::array();
    for (std::size_t ai = 0; ai < a.apertures.size(); ++ai) {
      const auto& r = a.apertures[ai];
      if (r.outcomes.empty()) continue;
      const auto fafter = analysis::finite_mean_sem(arch_fractions(r.arches_after));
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
      e["clogging_fraction"] = number_or_null(r.stats.clogging_fraction);
      e["mean_avalanche"] = number_or_null(r.stats.all.mean);
      e["avalanche_sem"] = number_or_null(r.stats.all.sem);
      e["mean_avalanche_clogged"] = number_or_null(r.stats.clogged_runs.mean);
      e["packing_fraction_mean"] = ja["packing_fraction_mean"];
      e["packing_fraction_sem"] = ja["packing_fraction_sem"];
      e["fraction_in_arches"] = ja["fraction_in_arches"];
      e["fraction_in_arches_after"] = number_or_null(fafter.mean);
      e["blocking_arch_mean_size"] = number_or_null(analysis::finite_mean_sem(blocking).mean);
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
      if (sc.particles.distribution != Size_distribution::mono) e["segregation"] = segregation_json(r);
      if (sc.structure) {
        e["structure_before"] = structure_json_or_null(r.structure_before);
        e["structure_after"] = structure_json_or_null(r.structure_after);
      }
      if (r.sequences) e["sequence"] = sequences_json(*r.sequences);
      jd.push_back(e);
      results.push_back(e);
    }
    ja["apertures"] = jd;
    if (a.clogging_fit) ja["clogging_fit"] = clogging_fit_json(*a.clogging_fit);
    if (a.clogging_fit_censored) ja["clogging_fit_censored"] = clogging_fit_json(*a.clogging_fit_censored);
    amplitudes.push_back(ja);
  }
  j["amplitudes"] = amplitudes;
  j["results"] = results;
  j["figures"] = st.figures;
  io::write_file_atomically(st.out / "summary.json", j.dump(2) + "\n");
}

}  // namespace silo::study
