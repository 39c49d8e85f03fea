// Faults of the runner of units (study/job_runner.h) at its edges: a Ctrl-C during the final
// step, and the standard library's resource failures in a unit, reported as what ran out.
#include <gtest/gtest.h>

#include <atomic>
#include <new>
#include <string>
#include <system_error>

#include "core/error.h"
#include "study/job_runner.h"
#include "study/work_job.h"

namespace silo::study {
namespace {

Work_job one_unit_job(std::function<void()> unit) {
  Work_job job;
  job.units = {"unit"};
  job.needs = {{}};
  job.threads = 1;
  job.prepare = [] {};
  job.run_unit = [unit](std::size_t, const Run_control&) { unit(); };
  return job;
}

// The stop flag set while the final step (the summary, the page) runs: the run used to exit 0
// although the user pressed Ctrl-C; it ends as a stop (130), after the final step completed.
TEST(JobFaults, AStopDuringTheFinalStepEndsTheRunAsAStop) {
  std::atomic<bool> stop{false};
  bool finished = false;
  Work_job job = one_unit_job([] {});
  job.finish = [&](const Run_control&) {
    stop = true;  // Ctrl-C while the report is written
    finished = true;
  };
  Run_control control;
  control.stop = &stop;
  try {
    run_job(job, control);
    FAIL() << "the run ended as if not interrupted";
  } catch (const Stopped& e) {
    EXPECT_EQ(e.status(), 130);
    EXPECT_NE(std::string(e.what()).find("run the same command again"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(finished);
}

// A loop that polls the process's stop flag (the density maps, core/stop.h) throws Interrupted
// inside a unit: the run ends as a stop (130), not as a failure (exit 1).
TEST(JobFaults, AnInterruptedUnitEndsTheRunAsAStop) {
  Work_job job = one_unit_job([] { throw Interrupted(); });
  bool finished = false;
  job.finish = [&](const Run_control&) { finished = true; };
  try {
    run_job(job, Run_control{});
    FAIL() << "the interrupted unit went unnoticed";
  } catch (const Stopped& e) {
    EXPECT_EQ(e.status(), 130);
  } catch (const Error& e) {
    FAIL() << "reported as a failure: " << e.what();
  }
  EXPECT_FALSE(finished);
}

// std::bad_alloc says "std::bad_alloc", a thread that cannot start "Resource temporarily
// unavailable": the unit's failure names the unit and what ran out.
TEST(JobFaults, ResourceFailuresInAUnitSayWhatRanOut) {
  Work_job job = one_unit_job([] { throw std::bad_alloc(); });
  job.finish = [](const Run_control&) {};
  try {
    run_job(job, Run_control{});
    FAIL() << "a failing unit went unnoticed";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "unit: out of memory (the input asks for more than this machine, or its limit ulimit -v, allows)");
  }
  job = one_unit_job([] { throw std::system_error(std::make_error_code(std::errc::resource_unavailable_try_again)); });
  job.finish = [](const Run_control&) {};
  try {
    run_job(job, Run_control{});
    FAIL() << "a failing unit went unnoticed";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("unit: cannot start a thread: Resource temporarily unavailable (", 0), 0u)
        << e.what();
  }
}

}  // namespace
}  // namespace silo::study
