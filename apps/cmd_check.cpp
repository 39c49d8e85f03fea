// silo check: validate a packing with robust predicates; JSON on stdout.
#include <iostream>
#include <nlohmann/json.hpp>

#include "apps/commands.h"
#include "core/check.h"
#include "core/error.h"
#include "core/io/packing_io.h"
#include "study/reports.h"

namespace silo::app {
namespace {

void run_check(const std::string& in, double tolerance) {
  const Packing p = io::read_packing(in);
  const Check_report rep = check_packing(p, tolerance);
  nlohmann::json j = study::check_json(p, rep);
  j["file"] = in;
  std::cout << j.dump() << "\n";
  if (!rep.valid()) {
    std::string why;
    if (rep.max_overlap > tolerance)
      why = "overlap " + std::to_string(rep.max_overlap);
    else if (rep.max_support_gap > tolerance)
      why = "support gap " + std::to_string(rep.max_support_gap);
    else
      why = std::to_string(rep.unstable.size()) + " unstable disk(s), first " + std::to_string(rep.unstable[0]);
    throw Error(in + ": invalid packing: " + why);
  }
}

void setup(CLI::App& cmd) {
  auto in = std::make_shared<std::string>();
  auto tol = std::make_shared<double>(1e-9);
  cmd.add_option("--in", *in, "packing file")->required();
  cmd.add_option("--tolerance", *tol, "largest overlap or support gap accepted, in diameters")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e-3));
  cmd.callback([in, tol] { run_check(*in, *tol); });
}

Command_registration reg{"check", "Validate a packing: overlaps, support contacts, stability (JSON on stdout)", 40,
                         setup};

}  // namespace
}  // namespace silo::app
