// The protocol options of a tapping chain (docs/statistics.md): equilibration
// "auto" starts production once the history from its detected t0 is stationary;
// store "decorrelated" spaces the stored deposits by the measured g; target_sem
// stops production once the corrected error is reached; a folder run stopped in
// the middle and resumed ends with the files of an uninterrupted run.
#include <gtest/gtest.h>

#include <filesystem>

#include "analysis/statistics.h"
#include "core/error.h"
#include "core/io/packing_io.h"
#include "study/ensemble.h"
#include "study/ensemble_folder.h"
#include "support/test_util.h"

namespace silo::study {
namespace {

namespace fs = std::filesystem;

Ensemble_protocol options_protocol() {
  Ensemble_protocol pr;
  pr.equilibration = Ensemble_protocol::Equilibration::automatic;
  pr.store = Ensemble_protocol::Store::decorrelated;
  pr.equilibration_taps = 150;  // the cap of the detection
  pr.production_taps = 120;
  pr.save_every = 2;
  pr.seed = 5;
  pr.mc_sweeps = 2;
  return pr;
}

Chain_start small_start() {
  Chain_start s;
  s.n = 60;
  s.container.width = 6;
  return s;
}

std::vector<double> phi_of(const Chain_state& s, std::int64_t from, std::int64_t to) {
  std::vector<double> v;
  for (const auto& r : s.history)
    if (r.tap >= from && r.tap <= to && std::isfinite(r.phi_bulk)) v.push_back(r.phi_bulk);
  return v;
}

TEST(ProtocolOptions, AutoEquilibrationAndDecorrelatedStorage) {
  const Chain_id chain{2.0, 0, 0};
  const Ensemble_protocol pr = options_protocol();
  Chain_state s = initial_chain_state(chain, pr, small_start());
  std::vector<std::int64_t> stored_by_callback;
  Chain_callbacks cb;
  cb.deposit_stored = [&](const Chain_id&, const Packing&, const Tap_record& r) {
    stored_by_callback.push_back(r.tap);
  };
  ASSERT_EQ(run_chain(chain, s, pr, cb), Chain_status::finished);
  // Production started at the first check (every save_every taps) where the history was
  // equilibrated, or at the cap.
  ASSERT_GT(s.production_start, 20);
  ASSERT_LE(s.production_start, pr.equilibration_taps + 1);
  const std::int64_t decided = s.production_start - 1;
  if (decided < pr.equilibration_taps) {
    EXPECT_EQ(decided % pr.save_every, 0);
    EXPECT_TRUE(analysis::check_equilibration(phi_of(s, 0, decided)).equilibrated);
    for (std::int64_t t = 20; t < decided; t += pr.save_every)
      EXPECT_FALSE(analysis::check_equilibration(phi_of(s, 0, t)).equilibrated) << "tap " << t;
  }
  EXPECT_EQ(s.taps_done, decided + pr.production_taps);
  // Every stored deposit is max(save_every, ceil g) taps after the previous one, g measured
  // on the equilibrated history up to it.
  EXPECT_EQ(stored_by_callback, s.stored);
  ASSERT_GE(s.stored.size(), 3u);
  std::int64_t previous = decided;
  for (const std::int64_t t : s.stored) {
    EXPECT_EQ(t - previous, analysis::decorrelated_spacing(phi_of(s, s.stats_start, previous), pr.save_every))
        << "stored tap " << t;
    previous = t;
  }
}

TEST(ProtocolOptions, TargetSemStopsProductionEarly) {
  const Chain_id chain{2.0, 0, 0};
  Ensemble_protocol pr;
  pr.equilibration_taps = 10;
  pr.production_taps = 400;
  pr.save_every = 1;
  pr.seed = 5;
  pr.mc_sweeps = 2;
  pr.target_sem = 1.0;  // any corrected error reaches it: stop once 20 effective samples are stored
  Chain_state s = initial_chain_state(chain, pr, small_start());
  ASSERT_EQ(run_chain(chain, s, pr, {}), Chain_status::finished);
  EXPECT_TRUE(s.ended);
  EXPECT_LT(s.taps_done, pr.total_taps());
  std::vector<double> stored;
  for (const auto t : s.stored) stored.push_back(s.history[static_cast<std::size_t>(t)].phi_bulk);
  EXPECT_TRUE(analysis::is_target_sem_reached(stored, pr.target_sem, target_sem_n_eff));
  stored.pop_back();
  EXPECT_FALSE(analysis::is_target_sem_reached(stored, pr.target_sem, target_sem_n_eff));
  // An unreachable target runs to the cap.
  pr.target_sem = 1e-12;
  Chain_state capped = initial_chain_state(chain, pr, small_start());
  run_chain(chain, capped, pr, {});
  EXPECT_EQ(capped.taps_done, pr.total_taps());
}

TEST(ProtocolOptions, StoppedAndResumedFolderEqualsUninterrupted) {
  const fs::path dir = test::temp_dir("protocol_options");
  Ensemble_folder_options o;
  o.amplitudes = {2.0};
  o.replicas = 2;
  o.protocol = options_protocol();
  o.protocol.production_taps = 60;
  o.protocol.target_sem = 2e-3;
  o.start = small_start();
  o.start_description = "random filling";
  o.out = dir / "whole";
  ASSERT_TRUE(run_ensemble_folder(o).complete);
  o.out = dir / "parts";
  for (const std::int64_t stop : {25, 40, 40, 40}) {  // stops in equilibration, then in production
    o.stop_after_taps = stop;
    if (run_ensemble_folder(o).complete) break;
  }
  o.stop_after_taps = -1;
  ASSERT_TRUE(run_ensemble_folder(o).complete);
  EXPECT_EQ(test::folder_files(dir / "whole"), test::folder_files(dir / "parts"));
  EXPECT_TRUE(fs::exists(dir / "whole" / "chains.csv"));
  // Another option on the same folder is refused, naming the key.
  o.protocol.store = Ensemble_protocol::Store::every;
  try {
    run_ensemble_folder(o);
    FAIL() << "resume with another store option was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'store'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace silo::study
