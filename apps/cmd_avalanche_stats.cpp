// silo avalanche-stats: the statistics of avalanche sequences (folders of
// `silo avalanches`) per aperture, and the fits of the mean avalanche against
// the aperture (docs/clogging.md). JSON on stdout.
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "apps/commands.h"
#include "core/error.h"
#include "core/validate.h"
#include "study/avalanche_files.h"

namespace silo::app {
namespace {

struct Stats_args {
  std::vector<std::string> in;
  std::int64_t bootstrap = 999;
  std::uint64_t seed = 1;
};

void run_stats(const Stats_args& a) {
  require_non_negative_count(a.bootstrap, "--bootstrap");
  std::vector<std::filesystem::path> folders;
  for (const auto& f : a.in) {
    if (!std::filesystem::is_directory(f)) throw Error("--in " + f + " is not a folder");
    folders.emplace_back(f);
  }
  const nlohmann::json j = study::avalanche_statistics_json(folders, static_cast<std::size_t>(a.bootstrap), a.seed);
  std::cout << j.dump() << std::endl;
}

void setup(CLI::App& cmd) {
  auto a = std::make_shared<Stats_args>();
  cmd.add_option("--in", a->in, "folders of silo avalanches (pooled per aperture)")->required();
  cmd.add_option("--bootstrap", a->bootstrap, "parametric bootstrap samples of the KS p-value")->capture_default_str();
  cmd.add_option("--seed", a->seed, "seed of the bootstrap")->capture_default_str();
  cmd.callback([a] { run_stats(*a); });
}

Command_registration reg{"avalanche-stats",
                         "Statistics of avalanche sequences per aperture and the fits against the aperture; JSON",
                         33, setup};

}  // namespace
}  // namespace silo::app
