// The threaded runner of work jobs (study/job_runner.h), which is run_study():
// the folder of one thread whatever the thread count, a stop after
// some units that a rerun resumes without redoing them, a failing unit named
// in one message, and the progress tasks of the stages.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <atomic>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>

#include "core/error.h"
#include "core/io/atomic_file.h"
#include "core/io/background_writer.h"
#include "study/job_runner.h"
#include "study/pipeline.h"
#include "study/scene_io.h"
#include "study/work_job.h"
#include "support/test_util.h"

namespace silo::study {
namespace {

namespace fs = std::filesystem;

// The tiny scene with 2 amplitudes x 2 replicas, discharges that clog, structure.
Study small_study(const fs::path& out, bool figures) {
  std::string text = test::slurp(fs::path(SILO_SOURCE_DIR) / "data" / "scenes" / "tiny.toml");
  text.replace(text.find("aperture = 2.5"), 14, "aperture = 1.6");
  text.replace(text.find("amplitudes = [1.5]"), 18, "amplitudes = [1.5, 2.0]");
  text.replace(text.find("save_every = 2"), 14, "save_every = 2\nreplicas = 2");
  if (!figures) text.replace(text.find("enabled = true"), 14, "enabled = false");
  text += "\n[structure]\nlocal_phi_bins = 20\n";
  Study st;
  st.scene = parse_scene(text, "tiny.toml");
  st.out = out;
  return st;
}

// The whole study on one thread: the folder every other thread count must give.
void run_on_one_thread(Study& st) {
  Run_control one;
  one.threads = 1;
  run_study(st, one);
}

ino_t inode(const fs::path& p) {
  struct stat s {};
  if (::stat(p.c_str(), &s) != 0) return 0;
  return s.st_ino;
}

TEST(JobRunner, AnyThreadCountGivesTheFolderOfOneThread) {
  const fs::path dir = test::temp_dir("job_runner_threads");
  for (const bool figures : {false, true}) {  // the figures (slower) on 3 threads only
    const std::string stages = figures ? "stages_figures" : "stages";
    Study ref = small_study(dir / stages, figures);
    run_on_one_thread(ref);
    const auto expected = test::folder_files(dir / stages);
    ASSERT_TRUE(expected.count("summary.json") && expected.count("index.html"));
    EXPECT_EQ(expected.count("figures/phi_vs_tap.png"), figures ? 1u : 0u);
    for (const int threads : figures ? std::vector<int>{3} : std::vector<int>{2, 3}) {
      Study st = small_study(dir / (stages + std::to_string(threads)), figures);
      Run_control control;
      control.threads = threads;
      run_study(st, control);
      EXPECT_EQ(test::folder_files(st.out), expected) << threads << " threads";
      // The finished study is returned whatever the thread count.
      ASSERT_EQ(st.amplitudes.size(), ref.amplitudes.size());
      EXPECT_EQ(st.amplitudes[1].phi_bulk, ref.amplitudes[1].phi_bulk);
      EXPECT_EQ(st.figures, ref.figures);
    }
  }
}

TEST(JobRunner, AStopAfterSomeUnitsResumesWithoutRedoingThem) {
  const fs::path dir = test::temp_dir("job_runner_stop");
  Study ref = small_study(dir / "whole", false);
  run_on_one_thread(ref);

  Study st = small_study(dir / "parts", false);
  Work_job job = study_work_job(st);
  job.threads = 2;
  std::atomic<bool> stop{false};
  std::atomic<int> finished{0};
  std::mutex mutex;
  std::set<std::string> done;  // names of the units that finished
  const auto run_unit = job.run_unit;
  job.run_unit = [&](std::size_t u, const Run_control& c) {
    run_unit(u, c);
    std::lock_guard lock(mutex);
    done.insert(job.units[u]);
    if (++finished == 6) stop = true;  // 4 chains and 2 discharges, or so: mid-job
  };
  Run_control control;
  control.stop = &stop;
  try {
    run_job(job, control);
    FAIL() << "the stopped job returned";
  } catch (const Stopped& e) {
    EXPECT_EQ(e.status(), 130);
    EXPECT_NE(std::string(e.what()).find("finished work is kept in " + st.out.string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(st.out / "summary.json"));
  EXPECT_GE(done.size(), 6u);
  EXPECT_LT(done.size(), job.units.size());
  ASSERT_TRUE(done.count("chain A2_r0"));  // listed first: among the first to finish
  const fs::path kept = st.out / "ensembles" / "A2_r0" / "deposit_000004.csv";
  const ino_t before = inode(kept);
  ASSERT_NE(before, 0u);

  Study again = small_study(dir / "parts", false);
  run_study(again);
  EXPECT_EQ(inode(kept), before) << "a finished unit's file was written again";
  EXPECT_EQ(test::folder_files(dir / "parts"), test::folder_files(dir / "whole"));
}

TEST(JobRunner, AFailingUnitStopsTheJobWithOneMessageNamingIt) {
  const fs::path dir = test::temp_dir("job_runner_fail");
  Study st = small_study(dir / "out", false);
  Work_job job = study_work_job(st);
  job.threads = 2;
  std::atomic<bool> finish_ran{false};
  const auto run_unit = job.run_unit;
  job.run_unit = [&](std::size_t u, const Run_control& c) {
    if (job.units[u] == "discharge A2 D=1.6 #1") throw Error("deposit_000004.csv:1: not a silo packing file");
    run_unit(u, c);
  };
  job.finish = [&](const Run_control&) { finish_ran = true; };
  try {
    run_job(job, Run_control{});
    FAIL() << "the failing job returned";
  } catch (const Stopped&) {
    FAIL() << "a failure was reported as a stop";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "discharge A2 D=1.6 #1: deposit_000004.csv:1: not a silo packing file");
  }
  EXPECT_FALSE(finish_ran);
  // The lock is released: the folder can be run again (and finishes).
  Study again = small_study(dir / "out", false);
  EXPECT_NO_THROW(run_study(again));
  EXPECT_TRUE(fs::exists(dir / "out" / "summary.json"));
}

// A unit's queued files (Run_control::writer, a discharge's output) are in place
// before any unit that needs it starts, and before finish; a file that cannot be
// written fails the job with the waiting unit's name.
TEST(JobRunner, AUnitIsDoneOnceItsQueuedFilesAreInPlace) {
  const fs::path dir = test::temp_dir("job_runner_writer");
  for (const bool fail : {false, true}) {
    Work_job job;
    const std::size_t writers = 6;
    for (std::size_t u = 0; u < writers; ++u) {
      job.units.push_back("write " + std::to_string(u));
      job.needs.emplace_back();
    }
    job.units.push_back("read");
    job.needs.emplace_back();
    for (std::size_t u = 0; u < writers; ++u) job.needs.back().push_back(u);
    job.threads = 2;
    job.prepare = [] {};
    std::atomic<bool> had_writer{true}, all_there{false}, finish_saw{false};
    const std::string big(1 << 20, 'x');  // slow enough to be still queued when the unit returns
    job.run_unit = [&](std::size_t u, const Run_control& c) {
      if (u < writers) {
        if (!c.writer) {
          had_writer = false;
          return;
        }
        const fs::path file = fail && u == 3 ? dir / "no" / "such" / "file" : dir / ("f" + std::to_string(u));
        c.writer->write(file, big + std::to_string(u));
        return;
      }
      bool there = true;
      for (std::size_t k = 0; k < writers; ++k)
        there = there && fs::exists(dir / ("f" + std::to_string(k))) &&
                io::read_file(dir / ("f" + std::to_string(k))) == big + std::to_string(k);
      all_there = there;
    };
    job.finish = [&](const Run_control&) { finish_saw = true; };
    if (!fail) {
      run_job(job, Run_control{});
      EXPECT_TRUE(had_writer);
      EXPECT_TRUE(all_there);
      EXPECT_TRUE(finish_saw);
    } else {
      try {
        run_job(job, Run_control{});
        FAIL() << "a failed queued write went unnoticed";
      } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("file: cannot write"), std::string::npos) << e.what();
      }
      EXPECT_FALSE(finish_saw);
    }
    for (std::size_t k = 0; k < writers; ++k) fs::remove(dir / ("f" + std::to_string(k)));
  }
  fs::remove_all(dir);
}

TEST(JobRunner, ProgressShowsTheStagesTasksOnTheCallingThread) {
  const fs::path dir = test::temp_dir("job_runner_progress");
  Study st = small_study(dir / "out", false);
  const auto caller = std::this_thread::get_id();
  std::map<std::string, std::pair<int, double>> finished;  // task -> (finish events, last count)
  std::map<std::string, double> totals;
  bool other_thread = false;
  Run_control control;
  control.threads = 2;
  control.progress = [&](const Progress_event& e) {
    other_thread = other_thread || std::this_thread::get_id() != caller;
    if (e.kind == Progress_event::Kind::start) totals[e.task] = e.total;
    if (e.kind == Progress_event::Kind::finish) {
      ++finished[e.task].first;
      finished[e.task].second = e.done;
    }
  };
  run_study(st, control);
  EXPECT_FALSE(other_thread);
  // Every task once, complete: 4 chains of 6 taps, 4 discharges per amplitude, 2 analyses, 1 report.
  const std::map<std::string, double> expect{{"ensemble", 24},
                                             {"discharge A1.5 D=1.6", 4},
                                             {"discharge A2 D=1.6", 4},
                                             {"analysis", 2},
                                             {"report and figures", 1}};
  EXPECT_EQ(totals, expect);
  for (const auto& [task, total] : expect) {
    EXPECT_EQ(finished[task].first, 1) << task;
    EXPECT_EQ(finished[task].second, total) << task;
  }
}

}  // namespace
}  // namespace silo::study
