// Runs independent jobs 0..n-1 on an OpenMP team (dynamic schedule, one job at a
// time per thread). A job that throws does not stop the others; once all ran,
// the error of the lowest-numbered failed job is rethrown. Results must not
// depend on the schedule: give each job its own state (e.g. its own Rng stream).
#pragma once
#include <omp.h>

#include <cstddef>
#include <exception>
#include <vector>

namespace silo {

// `threads` <= 0: the OpenMP default team size.
template <class Job>
void run_jobs_in_parallel(std::size_t n, int threads, Job&& job) {
  std::vector<std::exception_ptr> errors(n);
  const int team = threads > 0 ? threads : omp_get_max_threads();
  const auto count = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(dynamic, 1) num_threads(team)
  for (std::ptrdiff_t k = 0; k < count; ++k) {
    try {
      job(static_cast<std::size_t>(k));
    } catch (...) {
      errors[static_cast<std::size_t>(k)] = std::current_exception();
    }
  }
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace silo
