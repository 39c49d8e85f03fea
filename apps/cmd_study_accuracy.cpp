// silo study-accuracy: speed against accuracy (docs/protocol.md section 8). Runs the same
// small ensemble under every engine setting of study/accuracy_study.h and
// writes a Markdown report and a CSV. Existing files are never replaced unless
// --update is given (which keeps the report's hand-written "## Conclusion").
#include <chrono>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "apps/commands.h"
#include "apps/progress.h"
#include "core/error.h"
#include "core/format.h"
#include "core/io/atomic_file.h"
#include "study/accuracy_study.h"

namespace silo::app {
namespace {

using study::Accuracy_row;

struct Study_args {
  study::Accuracy_study_options study;
  std::string out;
  std::string csv;
  bool update = false;
  bool quiet = false;
};

std::string command_line(const Study_args& a) {
  const auto& s = a.study;
  std::ostringstream c;
  c << "silo study-accuracy --n " << s.n << " --width " << format_double(s.width) << " --deposits " << s.chains
    << " --taps " << s.taps << " --skip-taps " << s.skip_taps << " --amplitude " << format_double(s.amplitude)
    << " --aperture " << format_double(s.aperture) << " --seed " << s.seed << " --threads " << s.threads << " --out "
    << a.out;
  if (!a.csv.empty()) c << " --csv " << a.csv;
  if (a.update) c << " --update";
  return c.str();
}

void run_study_accuracy(const Study_args& a) {
  a.study.validate();
  // Refused before the (long) study runs, so a typo costs nothing.
  for (const std::string& file : {a.out, a.csv})
    if (!file.empty() && !a.update && std::filesystem::exists(std::filesystem::symlink_status(file)))
      throw Error(file + ": exists; give --update to replace it (a \"## Conclusion\" section is kept) or another path");
  const auto settings = study::default_accuracy_settings();
  Progress bar("study-accuracy", "settings", static_cast<double>(settings.size()), a.quiet);
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t done = 0;
  const auto rows = study::run_accuracy_study(settings, a.study, settings.size() - 1, [&](const Accuracy_row& r) {
    bar.update(static_cast<double>(++done),
               study::setting_label(r.setting.engine) + " " + std::to_string(r.wall_seconds) + " s");
  });
  bar.finish();
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string csv = study::format_accuracy_csv(rows);
  if (!a.csv.empty()) io::write_file_atomically(a.csv, csv);
  // A hand-written conclusion (from a line "## Conclusion" on) survives a rerun.
  std::string report = study::format_accuracy_markdown(a.study, rows, command_line(a), a.csv, secs);
  if (std::filesystem::exists(a.out)) {
    const std::string old = io::read_file(a.out);
    io::forget_input(a.out);  // --update rewrites it
    const auto at = old.find("\n## Conclusion");
    if (at != std::string::npos) report += old.substr(at);
  }
  io::write_file_atomically(a.out, report);
  std::cout << csv;
}

void setup(CLI::App& cmd) {
  auto a = std::make_shared<Study_args>();
  auto& s = a->study;
  cmd.add_option("--n", s.n, "disks per packing")->capture_default_str();
  cmd.add_option("--width", s.width, "container width, in diameters")->capture_default_str();
  cmd.add_option("--deposits", s.chains, "independent chains K per setting")->capture_default_str();
  cmd.add_option("--taps", s.taps, "taps T per chain")->capture_default_str();
  cmd.add_option("--skip-taps", s.skip_taps, "first taps not recorded")->capture_default_str();
  cmd.add_option("--amplitude", s.amplitude, "tap amplitude A")->capture_default_str();
  cmd.add_option("--aperture", s.aperture, "aperture D of the final discharge")->capture_default_str();
  cmd.add_option("--seed", s.seed, "random seed")->capture_default_str();
  cmd.add_option("--threads", s.threads, "threads (0 = all cores)")->capture_default_str();
  cmd.add_option("--out", a->out, "Markdown report to write (e.g. docs/speed-accuracy.md)")->required();
  cmd.add_option("--csv", a->csv, "CSV of the results to write");
  cmd.add_flag("--update", a->update, "replace existing --out and --csv files (keeps the report's ## Conclusion)");
  cmd.add_flag("--quiet", a->quiet, "no progress on stderr");
  cmd.callback([a] { run_study_accuracy(*a); });
}

Command_registration reg{"study-accuracy",
                         "Speed against accuracy: one small ensemble under every engine setting; Markdown + CSV", 60,
                         setup};

}  // namespace
}  // namespace silo::app
