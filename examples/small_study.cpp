// A small study run through silo's library, the way `silo run` does it but
// without the command line: a scene built in code (or read from a TOML file),
// the stages of study/pipeline.h with a progress callback, then a look at the
// results in memory.
//   small_study OUT_DIR [SCENE.toml]
#include <cstdio>
#include <filesystem>
#include <string>

#include "silo/core/error.h"
#include "silo/study/pipeline.h"
#include "silo/study/scene_io.h"

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: small_study OUT_DIR [SCENE.toml]\n");
    return 2;
  }
  try {
    silo::study::Study study;
    if (argc == 3) {
      study.scene = silo::study::load_scene(argv[2]);
    } else {
      // 60 disks in a box 7 diameters wide, two amplitudes, one aperture.
      silo::study::Scene& s = study.scene;
      s.container.width = 7;
      s.container.apertures = {2.5};
      s.particles.count = 60;
      s.deposition.delta = 0.01;
      s.tapping.amplitudes = {1.5, 2.0};
      s.tapping.mc_sweeps = 5;
      s.tapping.equilibration_taps = 2;
      s.tapping.production_taps = 6;
      s.tapping.save_every = 2;
      s.analysis.emplace();
      s.analysis->families = {"rings", "column"};
      s.figures.enabled = false;
      s.run.seed = 3;
      s.run.name = "small";
    }
    study.out = argv[1];

    silo::study::Run_control control;
    control.threads = 2;
    control.progress = [](const silo::study::Progress_event& e) {
      if (e.kind == silo::study::Progress_event::Kind::finish)
        std::fprintf(stderr, "%s: %.0f %s %s\n", e.task.c_str(), e.done, e.unit.c_str(), e.note.c_str());
    };
    silo::study::run_study(study, control);

    for (const auto& a : study.amplitudes)
      for (const auto& r : a.apertures)
        std::printf("A %g D %g: %zu deposits, %zu clogged, mean avalanche %.2f\n", a.amplitude, r.aperture,
                    a.deposit_files.size(), r.stats.clogged, r.stats.all.mean);
    std::printf("summary: %s\n", (study.out / "summary.json").c_str());
  } catch (const silo::Error& e) {
    std::fprintf(stderr, "small_study: %s\n", e.what());
    return 1;
  }
  return 0;
}
