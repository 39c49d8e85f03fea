// The structure stage of `silo run` (pipeline.h, docs/structure.md "In silo run"):
// every stored deposit is analysed once; its result goes into the amplitude's
// ensemble and, for every aperture whose discharge of it clogged, into that
// aperture's "before" ensemble; the clogged discharged states make the "after"
// ensembles. Files:
//   structure/configurations.csv  amplitude,aperture,stage,configuration,region,disks,contacts,
//                                 mean_coordination,psi6_mean,mean_local_phi,phi,anisotropy,
//                                 fabric_major,direction_deg,psi6_global
//   structure/distributions.csv   amplitude,aperture,stage,region,quantity,bin_lo,bin_hi,count,fraction
// stage: "deposit" (every stored deposit, aperture empty), "before" / "after" (the
// clogged runs of that aperture). Both files are rewritten from the packings on every
// run (a few milliseconds per configuration), so they always match the scene.
#include <filesystem>
#include <string>

#include "analysis/structure_ensemble.h"
#include "core/error.h"
#include "core/format.h"
#include "core/io/atomic_file.h"
#include "core/io/folder_lock.h"
#include "core/io/packing_io.h"
#include "study/labels.h"
#include "study/pipeline.h"

namespace silo::study {

namespace fs = std::filesystem;

namespace {

std::string amplitude_text(double a) { return a > 0 ? format_double(a) : ""; }
std::string label(double a) { return a > 0 ? " of " + amplitude_name(a) : ""; }

const char* const configuration_header =
    "amplitude,aperture,stage,configuration,region,disks,contacts,mean_coordination,psi6_mean,mean_local_phi,phi,"
    "anisotropy,fabric_major,direction_deg,psi6_global\n";

void append_configuration_rows(std::string& csv, const std::string& prefix, std::size_t configuration,
                               const analysis::Packing_structure& s) {
  for (analysis::Structure_region r : analysis::structure_regions) {
    const analysis::Region_summary& sum = s.summary(r);
    csv += prefix + std::to_string(configuration) + "," + std::string(analysis::region_name(r)) + "," +
           std::to_string(sum.disks) + "," + std::to_string(sum.fabric.contacts) + "," +
           format_double(sum.mean_coordination) + "," + format_double(sum.psi6_mean) + "," +
           format_double(sum.mean_local_phi) + "," + format_double(sum.phi) + "," +
           format_double(sum.fabric.anisotropy) + "," + format_double(sum.fabric.major) + "," +
           format_double(sum.fabric.direction_deg) + "," + format_double(s.psi6_global) + "\n";
  }
}

void append_distribution_rows(std::string& csv, const std::string& prefix, const analysis::Structure_ensemble& e) {
  for (analysis::Structure_region r : analysis::structure_regions) {
    const auto& st = e.region(r);
    const std::string head = prefix + std::string(analysis::region_name(r)) + ",";
    std::size_t disks = 0;
    for (std::size_t c : st.coordination_counts) disks += c;
    for (std::size_t z = 0; z < st.coordination_counts.size(); ++z)
      csv += head + "coordination," + std::to_string(z) + "," + std::to_string(z) + "," +
             std::to_string(st.coordination_counts[z]) + "," +
             format_double(static_cast<double>(st.coordination_counts[z]) / static_cast<double>(disks)) + "\n";
    const auto& h = st.local_phi;
    const double cells = static_cast<double>(h.total());
    for (std::size_t k = 0; k < h.counts.size(); ++k) {
      const double lo = h.lo + h.bin_width() * static_cast<double>(k);
      const double hi = k + 1 == h.counts.size() ? h.hi : h.lo + h.bin_width() * static_cast<double>(k + 1);
      csv += head + "local_phi," + format_double(lo) + "," + format_double(hi) + "," + std::to_string(h.counts[k]) +
             "," + format_double(static_cast<double>(h.counts[k]) / cells) + "\n";
    }
  }
}

}  // namespace

analysis::Structure_ensemble_options structure_ensemble_options(const Scene_structure& sc) {
  analysis::Structure_ensemble_options o;
  o.structure.psi6 = sc.psi6;
  o.structure.contact_tolerance = sc.contact_tolerance;
  o.structure.wall_band = sc.wall_band;
  o.structure.bulk_margin = sc.bulk_margin;
  o.phi_lo = 0.0;  // the power cell of a disk contains it: 0 < local_phi <= 1
  o.phi_hi = 1.0;
  o.phi_bins = static_cast<std::size_t>(sc.local_phi_bins);
  return o;
}

Structure_rows run_amplitude_structure(const Study& st, Amplitude_results& a, int threads) {
  Structure_rows rows;
  if (!st.scene.structure) return rows;
  const analysis::Structure_ensemble_options o = structure_ensemble_options(*st.scene.structure);
  std::string& configurations = rows.configurations;
  std::string& distributions = rows.distributions;
  const std::string amp = amplitude_text(a.amplitude) + ",";
  a.structure = analysis::empty_structure_ensemble(o);
  std::vector<Amplitude_results::Aperture_results*> discharged;  // apertures with discharges
  for (auto& r : a.apertures) {
    r.structure_before.reset();
    r.structure_after.reset();
    if (r.outcomes.empty()) continue;
    r.structure_before = analysis::empty_structure_ensemble(o);
    r.structure_after = analysis::empty_structure_ensemble(o);
    discharged.push_back(&r);
  }
  // The deposits stream from the folder a block at a time; their arches are analysed
  // again here (the study keeps only arch summaries).
  try {
    analysis::for_each_structure(
        a.deposit_files.size(), [&](std::size_t k) { return io::read_packing(a.deposit_files[k]); }, o.structure,
        threads,
        [&](std::size_t k, const Packing& p, const analysis::Packing_structure& s) {
          analysis::add_configuration(*a.structure, p, s);
          append_configuration_rows(configurations, amp + ",deposit,", k, s);
          for (auto* r : discharged)
            if (r->outcomes[k].clogged) analysis::add_configuration(*r->structure_before, p, s);
        });
  } catch (const Error& e) {
    throw Error("structure of the stored deposits" + label(a.amplitude) + ": " + e.what());
  }
  append_distribution_rows(distributions, amp + ",deposit,", *a.structure);
  for (auto* r : discharged) {
    std::vector<std::size_t> clogged;
    for (std::size_t k = 0; k < r->outcomes.size(); ++k)
      if (r->outcomes[k].clogged) clogged.push_back(k);
    const std::string prefix = amp + format_double(r->aperture) + ",after,";
    try {
      analysis::for_each_structure(
          clogged.size(), [&](std::size_t c) { return io::read_packing(r->discharged_files[clogged[c]]); }, o.structure,
          threads,
          [&](std::size_t c, const Packing& p, const analysis::Packing_structure& s) {
            analysis::add_configuration(*r->structure_after, p, s);
            append_configuration_rows(configurations, prefix, clogged[c], s);
          });
    } catch (const Error& e) {
      throw Error("structure of the clogged discharges" + label(a.amplitude) + " through D = " +
                  format_double(r->aperture) + " (configurations counted among the clogged runs): " + e.what());
    }
    append_distribution_rows(distributions, amp + format_double(r->aperture) + ",before,", *r->structure_before);
    append_distribution_rows(distributions, prefix, *r->structure_after);
  }
  return rows;
}

void write_structure_files(const Study& st, const std::vector<Structure_rows>& amplitudes) {
  if (!st.scene.structure) return;
  std::string configurations = configuration_header;
  std::string distributions = "amplitude,aperture,stage,region,quantity,bin_lo,bin_hi,count,fraction\n";
  for (const Structure_rows& r : amplitudes) {
    configurations += r.configurations;
    distributions += r.distributions;
  }
  const fs::path dir = st.out / "structure";
  io::create_folder(dir);
  io::write_file_atomically(dir / "configurations.csv", configurations);
  io::write_file_atomically(dir / "distributions.csv", distributions);
}

}  // namespace silo::study
