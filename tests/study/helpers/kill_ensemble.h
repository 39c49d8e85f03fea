// The tapping ensemble of the kill-and-resume test (tests/study/test_kill_resume_exact.cpp)
// and of its helper program (kill_after_taps.cpp): 4 chains of 9 taps on 100 disks.
#pragma once
#include <filesystem>

#include "study/ensemble_folder.h"

namespace silo::test {

inline study::Ensemble_folder_options kill_test_ensemble(const std::filesystem::path& out) {
  study::Ensemble_folder_options o;
  o.out = out;
  o.amplitudes = {1.2, 1.8};
  o.replicas = 2;
  o.protocol.mc_sweeps = 5;
  o.protocol.deposition.seed = 9;
  o.protocol.equilibration_taps = 3;
  o.protocol.production_taps = 6;
  o.protocol.save_every = 2;
  o.protocol.seed = 9;
  o.start.n = 100;
  o.start.container.width = 7;
  o.start_description = "random filling";
  return o;
}

}  // namespace silo::test
