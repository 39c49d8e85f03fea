#include "study/chain_statistics.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/format.h"
#include "study/labels.h"

namespace silo::study {

namespace {

std::vector<double> finite(const std::vector<double>& v) {
  std::vector<double> out;
  for (const double x : v)
    if (std::isfinite(x)) out.push_back(x);
  return out;
}

}  // namespace

Observable_statistics observable_statistics(const std::string& name, const std::vector<std::vector<double>>& values,
                                            const std::vector<bool>& frozen) {
  Observable_statistics o;
  o.name = name;
  std::vector<std::vector<double>> kept;
  for (const auto& v : values) kept.push_back(finite(v));
  o.analysed = !kept.empty() && std::all_of(kept.begin(), kept.end(), [](const auto& v) { return v.size() >= 2; });
  if (!o.analysed) return o;
  std::vector<analysis::Series_options> options(1);
  options[0].region_start = 0;  // stored values are all production: no equilibration to cut
  std::vector<std::span<const double>> spans(kept.begin(), kept.end());
  o.stats = analysis::analyse_replicas(spans, options);
  bool any_frozen = false;
  double n_eff = 0;
  for (std::size_t r = 0; r < o.stats.replicas.size(); ++r) {
    auto& rep = o.stats.replicas[r];
    if (r < frozen.size() && frozen[r]) {
      any_frozen = true;
      rep.verdict = analysis::Verdict::frozen;
      rep.region.n_eff = 1;
      rep.region.g = static_cast<double>(rep.region.n);
      rep.region.sem_corrected = NAN;
    }
    n_eff += rep.region.n_eff;
  }
  if (any_frozen) {
    o.stats.verdict = analysis::Verdict::frozen;
    o.stats.n_eff = n_eff;
    o.stats.g = static_cast<double>(o.stats.n) / n_eff;
    o.stats.sem_corrected = o.stats.replicas.size() >= 2 ? o.stats.sem_between : NAN;
  }
  return o;
}

Amplitude_statistics amplitude_statistics(const Amplitude_input& in) {
  Amplitude_statistics s;
  s.computed = true;
  const std::string label = amplitude_name(in.amplitude);

  // Per-tap production regions: the verdict and the warnings.
  std::vector<std::vector<double>> values(in.chains.size()), taps(in.chains.size());
  std::vector<std::span<const double>> v_spans, t_spans;
  std::vector<analysis::Series_options> options;
  std::vector<const analysis::Cage_tracker*> positions;
  std::vector<std::size_t> analysed_chains;
  s.chains.resize(in.chains.size());
  for (std::size_t k = 0; k < in.chains.size(); ++k) {
    const Chain_input& c = in.chains[k];
    Chain_statistics& cs = s.chains[k];
    cs.replica = c.replica;
    cs.production_start = c.production_start;
    if (c.taps.size() != c.phi_bulk.size()) throw Error(label + ": tap and phi_bulk histories differ in length");
    std::size_t start = 0;
    for (std::size_t i = 0; i < c.taps.size(); ++i) {
      if (!std::isfinite(c.phi_bulk[i])) continue;
      if (c.taps[i] < static_cast<double>(c.production_start)) ++start;
      values[k].push_back(c.phi_bulk[i]);
      taps[k].push_back(c.taps[i]);
    }
    if (c.positions.deposits() >= 2) cs.positions = c.positions;
    if (values[k].size() < start + 2) continue;
    cs.analysed = true;
    analysed_chains.push_back(k);
    v_spans.emplace_back(values[k]);
    t_spans.emplace_back(taps[k]);
    analysis::Series_options o;
    o.region_start = start;
    options.push_back(o);
    positions.push_back(cs.positions ? &*cs.positions : nullptr);
  }
  if (!analysed_chains.empty()) {
    s.production = analysis::analyse_replicas(v_spans, options, positions);
    s.g_per_tap = s.production.g;
    for (std::size_t j = 0; j < analysed_chains.size(); ++j) {
      Chain_statistics& cs = s.chains[analysed_chains[j]];
      cs.production = s.production.replicas[j];
      cs.t0_tap = t_spans[j][cs.production.equilibration.t0];
      cs.verdict = analysis::combined_verdict(cs.production, positions[j]);
      for (const auto& ch : cs.production.changes) cs.change_taps.push_back(t_spans[j][ch.index]);
    }
    s.verdict = s.production.verdict;
    s.warnings = analysis::replica_warnings(s.production, label, "phi", t_spans, positions);
  }
  s.analysed = !analysed_chains.empty() && analysed_chains.size() == in.chains.size();
  if (!s.analysed)
    s.warnings.push_back(label + ": " +
                         (analysed_chains.empty() ? std::string("no chain has")
                                                  : std::to_string(in.chains.size() - analysed_chains.size()) + " of " +
                                                        std::to_string(in.chains.size()) + " chains have") +
                         " 2 or more finite production values of phi; its stationarity cannot be assessed");

  // Stored deposits: the error bars of every mean of the study.
  if (in.stored.size() != in.names.size()) throw Error(label + ": observable names and values differ in number");
  std::vector<bool> frozen_beds;
  for (const auto& c : s.chains) frozen_beds.push_back(c.positions && c.positions->is_frozen());
  for (std::size_t o = 0; o < in.names.size(); ++o)
    s.observables.push_back(observable_statistics(in.names[o], in.stored[o], frozen_beds));
  for (const auto& per_replica : in.avalanches)
    s.avalanches.push_back(observable_statistics("avalanche", per_replica, frozen_beds));
  return s;
}

}  // namespace silo::study
