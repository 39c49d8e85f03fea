#include "study/command_json.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace silo::study {

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json check_json(const Packing& p, const Check_report& rep) {
  nlohmann::json j;
  j["valid"] = rep.valid();
  j["disks"] = p.size();
  j["tolerance"] = rep.tolerance;
  j["max_overlap"] = rep.max_overlap;
  j["max_support_gap"] = rep.max_support_gap;
  j["unstable"] = rep.unstable.size();
  std::vector<int> first(rep.unstable.begin(), rep.unstable.begin() + std::min<std::size_t>(rep.unstable.size(), 20));
  j["unstable_disks"] = first;
  if (rep.worst_overlap_a >= 0) j["worst_overlap"] = {rep.worst_overlap_a, rep.worst_overlap_b};
  if (rep.nested_inner >= 0) j["nested"] = {rep.nested_inner, rep.nested_outer};
  j["packing_fraction"] = global_packing_fraction(p);
  return j;
}

nlohmann::json arches_json(const Packing& packing, const analysis::Arch_report& report) {
  nlohmann::json arches = nlohmann::json::array(), sizes = nlohmann::json::array(), spans = nlohmann::json::array(),
                 heights = nlohmann::json::array(), lowest = nlohmann::json::array();
  for (const auto& arch : report.arches) {
    arches.push_back(arch.disks);
    sizes.push_back(arch.size());
    spans.push_back(arch.span());
    heights.push_back(arch.height());
    lowest.push_back(arch.y_min);
  }
  nlohmann::json out;
  out["n_disks"] = packing.size();
  out["n_arches"] = report.arches.size();
  out["arches"] = std::move(arches);
  out["fraction_in_arches"] = report.fraction_in_arches;
  out["sizes"] = std::move(sizes);
  out["spans"] = std::move(spans);
  out["heights"] = std::move(heights);
  out["lowest_centers"] = std::move(lowest);
  out["aperture"] = packing.container.aperture;
  out["blocking_arch"] = report.blocking ? nlohmann::json(*report.blocking) : nlohmann::json(nullptr);
  return out;
}

nlohmann::json discharge_json(const Discharge_result& res, double seconds) {
  nlohmann::json j;
  j["aperture"] = res.aperture;
  j["initial"] = res.initial;
  j["removed"] = res.avalanche();
  j["clogged"] = res.clogged;
  j["remaining"] = res.remaining();
  j["over_aperture"] = res.over_aperture;
  j["sweeps"] = res.stats.sweeps;
  j["moves"] = res.stats.total_moves();
  j["seconds"] = seconds;
  return j;
}

}  // namespace silo::study
