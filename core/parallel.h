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

// Jobs 0..count-1 a block at a time: `work(i, k)` runs in parallel for the block's jobs
// (i the job, k its slot in the block, below `block`), then `use(i, k)` consumes them one
// by one, in order, on the calling thread. Streams many inputs through `block` slots of
// memory with a result independent of the team (e.g. packings read and analysed in
// parallel, added to an accumulator in order).
template <class Work, class Use>
void run_in_ordered_blocks(std::size_t count, int threads, std::size_t block, Work&& work, Use&& use) {
  for (std::size_t first = 0; first < count; first += block) {
    const std::size_t n = count - first < block ? count - first : block;
    run_jobs_in_parallel(n, threads, [&](std::size_t k) { work(first + k, k); });
    for (std::size_t k = 0; k < n; ++k) use(first + k, k);
  }
}

}  // namespace silo
