// Test helper: runs the ensemble of kill_ensemble.h into OUT on THREADS threads and
// ends the process with _Exit(137), as a SIGKILL would, right after the TAPS-th tap of
// this run (before that tap's files are written). The crash hook lives here, in a
// test program: the library only reports the tap through its progress callback.
//   kill_after_taps OUT THREADS TAPS
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/error.h"
#include "kill_ensemble.h"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: kill_after_taps OUT THREADS TAPS\n");
    return 2;
  }
  const double taps = std::stod(argv[3]);
  silo::study::Run_control control;
  control.threads = std::stoi(argv[2]);
  control.progress = [taps](const silo::study::Progress_event& e) {
    if (e.task == "ensemble" && e.kind == silo::study::Progress_event::Kind::advance && e.done >= taps)
      std::_Exit(137);
  };
  try {
    silo::study::run_ensemble_folder(silo::test::kill_test_ensemble(argv[1]), control);
  } catch (const silo::Error& e) {
    std::fprintf(stderr, "kill_after_taps: %s\n", e.what());
    return 1;
  }
  return 0;  // the ensemble ended before TAPS taps
}
