// Packing fraction windows and the ensemble chain runner: exact fraction of a
// hexagonal patch, identical results for every thread count, exact resumption.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <mutex>

#include "analysis/packing_fraction.h"
#include "core/io/packing_io.h"
#include "study/ensemble.h"

namespace silo::study {
namespace {

TEST(PackingFraction, HexagonalPatchInAnInteriorWindow) {
  Packing p;
  p.container.width = 30;
  const double h = std::sqrt(3.0) / 2;
  for (int row = 0; row < 30; ++row)
    for (int col = 0; col < 29; ++col) p.add_disk(0.5 + col + 0.5 * (row % 2), 0.5 + row * h, 0.5);
  // A window of whole periods (1 x sqrt 3) of the lattice, at an arbitrary offset.
  const Window w{3.3, 3.3 + 6, 2.1, 2.1 + 3 * std::sqrt(3.0)};
  EXPECT_NEAR(packing_fraction_in(p, w), M_PI / (2 * std::sqrt(3.0)), 1e-12);
  const Window w2{10.0, 17.0, 7.77, 7.77 + 2 * std::sqrt(3.0)};
  EXPECT_NEAR(packing_fraction_in(p, w2), M_PI / (2 * std::sqrt(3.0)), 1e-12);
}

Ensemble_protocol small_protocol() {
  Ensemble_protocol pr;
  pr.equilibration_taps = 3;
  pr.production_taps = 4;
  pr.save_every = 2;
  pr.seed = 17;
  pr.mc_sweeps = 5;
  return pr;
}

Chain_start small_start() {
  Chain_start s;
  s.n = 100;
  s.container.width = 7;
  return s;
}

struct Collected {
  std::mutex m;
  std::map<std::pair<std::size_t, std::int64_t>, std::string> stored;
  std::map<std::size_t, std::vector<Tap_record>> history;
};

Chain_callbacks collecting(Collected& c) {
  Chain_callbacks cb;
  cb.deposit_stored = [&c](const Chain_id& id, const Packing& p, const Tap_record& r) {
    std::lock_guard lock(c.m);
    c.stored[{id.index, r.tap}] = io::format_packing(p);
  };
  cb.checkpoint = [&c](const Chain_id& id, const Chain_state& s) {
    std::lock_guard lock(c.m);
    c.history[id.index] = s.history;
  };
  return cb;
}

TEST(Ensemble, StoredTapsAreEverySaveEveryOfProduction) {
  const Ensemble_protocol pr = small_protocol();
  std::vector<std::int64_t> stored;
  for (std::int64_t t = 0; t <= 10; ++t)
    if (pr.is_stored_tap(t)) stored.push_back(t);
  EXPECT_EQ(stored, (std::vector<std::int64_t>{5, 7}));
}

TEST(Ensemble, OneThreadEqualsTwoThreads) {
  const auto chains = ensemble_chains({1.2, 1.8}, 2);
  ASSERT_EQ(chains.size(), 4u);
  Collected one, two;
  run_ensemble(chains, small_protocol(), small_start(), nullptr, collecting(one), 1);
  run_ensemble(chains, small_protocol(), small_start(), nullptr, collecting(two), 2);
  ASSERT_EQ(one.stored.size(), 8u);
  EXPECT_EQ(one.stored, two.stored);
  for (std::size_t k = 0; k < 4; ++k) {
    ASSERT_EQ(one.history[k].size(), 8u);
    for (std::size_t t = 0; t < 8; ++t) {
      EXPECT_EQ(one.history[k][t].phi_global, two.history[k][t].phi_global);
      EXPECT_EQ(one.history[k][t].tap, static_cast<std::int64_t>(t));
    }
  }
  // Different chains differ.
  const std::pair<std::size_t, std::int64_t> chain0{0, 5}, chain1{1, 5};
  EXPECT_NE(one.stored.at(chain0), one.stored.at(chain1));
}

TEST(Ensemble, ResumedChainEqualsUninterrupted) {
  const Chain_id chain{1.5, 0, 0};
  const Ensemble_protocol pr = small_protocol();
  Collected whole;
  Chain_state s = initial_chain_state(chain, pr, small_start());
  EXPECT_EQ(run_chain(chain, s, pr, collecting(whole)), Chain_status::finished);

  Collected parts;
  Chain_state first = initial_chain_state(chain, pr, small_start());
  std::optional<Chain_state> saved;
  Chain_callbacks cb = collecting(parts);
  cb.checkpoint = [&](const Chain_id&, const Chain_state& st) { saved = st; };
  EXPECT_EQ(run_chain(chain, first, pr, cb, 4), Chain_status::stopped);
  ASSERT_TRUE(saved);
  EXPECT_EQ(saved->taps_done, 4);
  Chain_state resumed = *saved;  // what a checkpoint file gives back
  EXPECT_EQ(run_chain(chain, resumed, pr, cb), Chain_status::finished);
  EXPECT_EQ(whole.stored, parts.stored);
  EXPECT_EQ(io::format_packing(s.packing), io::format_packing(resumed.packing));
  EXPECT_EQ(s.rng, resumed.rng);
}

}  // namespace
}  // namespace silo::study
