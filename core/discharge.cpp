#include "core/discharge.h"

#include <cmath>
#include <string>

#include "core/container_checks.h"
#include "core/error.h"
#include "core/parallel.h"
#include "core/random.h"
#include "core/validate.h"

namespace silo {

void validate_aperture(double aperture, double width) { require_aperture(aperture, width, "aperture"); }

std::vector<int> disks_over_aperture(const Packing& p) {
  std::vector<int> ids;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.container.is_over_aperture(p.x[i])) ids.push_back(static_cast<int>(i));
  return ids;
}

Discharge_result discharge(Packing& packing, double aperture, const Deposition_options& options) {
  validate_aperture(aperture, packing.container.width);
  if (!packing.container.is_box()) {  // the outlet within the base and the hopper's bottom
    Container open = packing.container;
    open.aperture = aperture;
    if (const std::string problem = container_problem(open); !problem.empty()) throw Error(problem);
  }
  Discharge_result result;
  result.aperture = aperture;
  result.initial = packing.size();
  packing.container.aperture = aperture;
  // docs/protocol.md section 4: the base exists wherever the aperture is not, so a disk on
  // the base over the opening holds nothing. Its dependents keep it as a support
  // until it moves (docs/protocol.md section 2: supports are lost after a move).
  for (std::size_t i = 0; i < packing.size(); ++i) {
    if (packing.s1[i] == support_base && packing.container.is_over_aperture(packing.x[i])) {
      packing.s1[i] = support_none;
      packing.s2[i] = support_none;
    }
  }
  Deposition_result run = deposit(packing, options);
  result.stats = run.stats;
  result.removed = std::move(run.removed);
  result.over_aperture = disks_over_aperture(packing);
  result.clogged = !result.over_aperture.empty();
  return result;
}

std::uint64_t discharge_seed(std::uint64_t seed, std::size_t index) {
  Rng rng(seed, 0xd15c0000ull + index);
  return rng.next();
}

Deposition_options ensemble_discharge_options(const Deposition_options& options, std::uint64_t seed,
                                              std::size_t index) {
  Deposition_options o = options;
  o.progress = nullptr;
  o.seed = discharge_seed(seed, index);
  return o;
}

std::vector<Discharge_result> discharge_all(std::vector<Packing>& deposits, double aperture,
                                            const Deposition_options& options, std::uint64_t seed, int threads) {
  std::vector<Discharge_result> results(deposits.size());
  run_jobs_in_parallel(deposits.size(), threads, [&](std::size_t k) {
    results[k] = discharge(deposits[k], aperture, ensemble_discharge_options(options, seed, k));
  });
  return results;
}

}  // namespace silo
