#include "analysis/structure_ensemble.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "core/parallel.h"

namespace silo::analysis {

std::size_t Histogram::total() const {
  std::size_t n = below + above;
  for (std::size_t c : counts) n += c;
  return n;
}

void Histogram::add(double v) {
  if (std::isnan(v) || counts.empty()) return;
  if (v < lo) {
    ++below;
    return;
  }
  if (v > hi) {
    ++above;
    return;
  }
  auto k = static_cast<std::size_t>((v - lo) / (hi - lo) * static_cast<double>(counts.size()));
  if (k >= counts.size()) k = counts.size() - 1;  // v == hi, or rounding just below it
  ++counts[k];
}

Mean_sem finite_mean_sem(std::span<const double> values) {
  std::vector<double> finite;
  finite.reserve(values.size());
  for (double v : values)
    if (std::isfinite(v)) finite.push_back(v);
  return mean_sem(finite);
}

Structure_ensemble empty_structure_ensemble(const Structure_ensemble_options& o) {
  if (!(o.phi_hi > o.phi_lo) || o.phi_bins == 0)
    throw Error("structure: the local_phi histogram needs phi_lo < phi_hi and at least one bin");
  Structure_ensemble e;
  for (auto& r : e.regions) {
    r.local_phi.lo = o.phi_lo;
    r.local_phi.hi = o.phi_hi;
    r.local_phi.counts.assign(o.phi_bins, 0);
  }
  return e;
}

void add_configuration(Structure_ensemble& e, const Packing& p, const Packing_structure& s) {
  ++e.configurations;
  e.psi6_global.push_back(s.psi6_global);
  for (Structure_region r : structure_regions) {
    Structure_region_statistics& st = e.regions[static_cast<int>(r)];
    const Region_summary& sum = s.summary(r);
    const auto bit = static_cast<std::uint8_t>(1u << static_cast<int>(r));
    st.disks += sum.disks;
    st.contacts += sum.fabric.contacts;
    st.mean_coordination.push_back(sum.mean_coordination);
    st.psi6_mean.push_back(sum.psi6_mean);
    st.mean_local_phi.push_back(sum.mean_local_phi);
    st.phi.push_back(sum.phi);
    st.anisotropy.push_back(sum.fabric.anisotropy);
    st.fabric_major.push_back(sum.fabric.major);
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!(s.region_mask[i] & bit)) continue;
      const auto z = static_cast<std::size_t>(s.coordination[i]);
      if (st.coordination_counts.size() <= z) st.coordination_counts.resize(z + 1, 0);
      ++st.coordination_counts[z];
      if (!s.free_surface[i]) st.local_phi.add(s.local_phi[i]);
    }
  }
}

namespace {

// Configurations held at once: 32 per thread, so the memory follows the threads that
// analyse them (a study's units each run on one thread, several at a time).
std::size_t structure_block(int threads) {
  return 32 * static_cast<std::size_t>(threads > 0 ? threads : omp_get_max_threads());
}

Packing_structure analyse_configuration(std::size_t c, const std::function<Packing_structure()>& analyse) {
  try {
    return analyse();
  } catch (const Error& err) {
    throw Error("configuration " + std::to_string(c) + ": " + err.what());
  }
}

}  // namespace

void for_each_structure(std::span<const Packing> packings, const Structure_options& options,
                        std::span<const Arch_report> arches, int threads,
                        const std::function<void(std::size_t, const Packing_structure&)>& use) {
  if (!arches.empty() && arches.size() != packings.size())
    throw Error("structure: " + std::to_string(arches.size()) + " arch reports for " + std::to_string(packings.size()) +
                " packings");
  std::vector<Packing_structure> done(std::min(structure_block(threads), packings.size()));
  run_in_ordered_blocks(
      packings.size(), threads, structure_block(threads),
      [&](std::size_t c, std::size_t k) {
        done[k] = analyse_configuration(c, [&] {
          return arches.empty() ? analyse_structure(packings[c], options)
                                : analyse_structure(packings[c], arches[c], options);
        });
      },
      [&](std::size_t c, std::size_t k) { use(c, done[k]); });
}

void for_each_structure(std::size_t count, const std::function<Packing(std::size_t)>& load,
                        const Structure_options& options, int threads,
                        const std::function<void(std::size_t, const Packing&, const Packing_structure&)>& use) {
  std::vector<Packing> held(std::min(structure_block(threads), count));
  std::vector<Packing_structure> done(held.size());
  run_in_ordered_blocks(
      count, threads, structure_block(threads),
      [&](std::size_t c, std::size_t k) {
        held[k] = load(c);
        done[k] = analyse_configuration(c, [&] { return analyse_structure(held[k], options); });
      },
      [&](std::size_t c, std::size_t k) { use(c, held[k], done[k]); });
}

Structure_ensemble structure_ensemble(std::span<const Packing> packings, const Structure_ensemble_options& o,
                                      std::span<const Arch_report> arches, int threads) {
  Structure_ensemble e = empty_structure_ensemble(o);
  for_each_structure(packings, o.structure, arches, threads,
                     [&](std::size_t k, const Packing_structure& s) { add_configuration(e, packings[k], s); });
  return e;
}

}  // namespace silo::analysis
