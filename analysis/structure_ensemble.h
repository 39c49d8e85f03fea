// Structure over an ensemble of packings (docs/structure.md): for the stored deposits of one
// amplitude, or their discharged states, per region (all, bulk, cone, walls) the
// distributions of local_phi and of the coordination number pooled over the disks of every
// configuration, and the means over configurations (with their standard errors) of the
// per-configuration values: mean Z, <|psi6|>, mean local_phi, the cell packing fraction,
// and the fabric's anisotropy and major eigenvalue (kept as series, one value per
// configuration; finite_mean_sem gives their mean and standard error).
//
// Guarantees: the result depends only on the packings and the options, never on the thread
// count (each configuration is analysed on its own, the sums are taken in configuration
// order). A configuration whose region is empty (NaN value) is left out of that mean, so
// each mean carries its own count. Read-only, no I/O.
#pragma once
#include <cstddef>
#include <functional>
#include <span>
#include <vector>

#include "analysis/statistics.h"
#include "analysis/structure.h"

namespace silo::analysis {

// Counts in `bins` equal bins over [lo, hi]; the last bin is closed, values outside are
// counted apart.
struct Histogram {
  double lo = 0, hi = 1;
  std::vector<std::size_t> counts;
  std::size_t below = 0, above = 0;
  std::size_t total() const;
  double bin_width() const { return counts.empty() ? 0.0 : (hi - lo) / static_cast<double>(counts.size()); }
  void add(double v);
};

struct Structure_region_statistics {
  std::size_t disks = 0;     // disks of the region, summed over configurations
  std::size_t contacts = 0;  // disk-disk contacts (by contact point), summed
  // One value per configuration, in order (NaN where the region was empty): the fields of
  // Region_summary, and the fabric's anisotropy and major eigenvalue.
  std::vector<double> mean_coordination, psi6_mean, mean_local_phi, phi, anisotropy, fabric_major;
  std::vector<std::size_t> coordination_counts;  // [z] = disks with z disk-disk contacts
  Histogram local_phi;                           // over the cells that do not reach the free surface
};

struct Structure_ensemble {
  std::size_t configurations = 0;
  Structure_region_statistics regions[std::size(structure_regions)];  // indexed by Structure_region
  std::vector<double> psi6_global;                                    // one per configuration
  const Structure_region_statistics& region(Structure_region r) const { return regions[static_cast<int>(r)]; }
};

// Mean and standard error of the finite values of a per-configuration series (n counts them).
Mean_sem finite_mean_sem(std::span<const double> values);

struct Structure_ensemble_options {
  Structure_options structure;
  double phi_lo = 0.0, phi_hi = 1.0;  // range of the local_phi histogram
  std::size_t phi_bins = 100;
};

// Adds one configuration's structure to the ensemble.
void add_configuration(Structure_ensemble& e, const Packing& packing, const Packing_structure& s);

// The structure of every packing (analysed in parallel on `threads`, <= 0: all cores) and its
// aggregate. `arches`, when not empty, holds analyse_arches of each packing (same order).
// Throws silo::Error naming the configuration (its index) if one cannot be analysed.
Structure_ensemble structure_ensemble(std::span<const Packing> packings, const Structure_ensemble_options& options = {},
                                      std::span<const Arch_report> arches = {}, int threads = 0);

// Analyses every packing (in parallel on `threads`, <= 0: all cores, a block of
// configurations at a time so that only a block's cells are held at once) and hands each
// result to `use(k, structure_of_packing_k)` on the calling thread, in configuration order.
// `arches` as for structure_ensemble. Throws silo::Error naming the configuration (its
// index) if one cannot be analysed.
void for_each_structure(std::span<const Packing> packings, const Structure_options& options,
                        std::span<const Arch_report> arches, int threads,
                        const std::function<void(std::size_t, const Packing_structure&)>& use);

// The same for packings read one block at a time: `load(k)` gives packing k (called in
// parallel, e.g. io::read_packing of a stored file) and `use(k, packing, structure)` sees
// each on the calling thread in order; only a block of packings is held at once. Errors of
// `load` pass through as they are; an analysis that fails names the configuration.
void for_each_structure(std::size_t count, const std::function<Packing(std::size_t)>& load,
                        const Structure_options& options, int threads,
                        const std::function<void(std::size_t, const Packing&, const Packing_structure&)>& use);

// An empty ensemble with the histogram bins of `options` (then add_configuration).
Structure_ensemble empty_structure_ensemble(const Structure_ensemble_options& options);

}  // namespace silo::analysis
