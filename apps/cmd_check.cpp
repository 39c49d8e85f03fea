// silo check: validate a packing with robust predicates; JSON on stdout.
#include <iostream>
#include <nlohmann/json.hpp>

#include "apps/commands.h"
#include "core/check.h"
#include "core/error.h"
#include "core/format.h"
#include "core/io/packing_io.h"
#include "core/validate.h"
#include "study/command_json.h"

namespace silo::app {
namespace {

void run_check(const std::string& in, double tolerance) {
  require_check_tolerance(tolerance, "--tolerance");
  const Packing p = io::read_packing(in);
  const Check_report rep = check_packing(p, tolerance);
  nlohmann::json j = study::check_json(p, rep);
  j["file"] = in;
  std::cout << j.dump() << "\n";
  if (!rep.valid()) {
    // Amounts in shortest round-trip form (8.9e-16 stays 8.9e-16, 1e308 stays short), with the disks named.
    std::string why;
    if (rep.nested_inner >= 0) {
      why = "the center of disk " + std::to_string(rep.nested_inner) + " lies inside disk " +
            std::to_string(rep.nested_outer) + " (radii " + format_double(p.r[rep.nested_inner]) + " and " +
            format_double(p.r[rep.nested_outer]) + ")";
    } else if (rep.max_overlap > tolerance) {
      why = "overlap " + format_double(rep.max_overlap) + " ";
      if (rep.worst_overlap_a < 0)
        why += "of the container";
      else if (rep.worst_overlap_b < 0)
        why += "of disk " + std::to_string(rep.worst_overlap_a) + " with the container";
      else
        why += "between disks " + std::to_string(rep.worst_overlap_a) + " and " + std::to_string(rep.worst_overlap_b);
    } else if (rep.max_support_gap > tolerance) {
      why = "support gap " + format_double(rep.max_support_gap) + " at disk " + std::to_string(rep.worst_gap_disk);
    } else {
      why = std::to_string(rep.unstable.size()) + " unstable disk(s), first " + std::to_string(rep.unstable[0]);
    }
    throw Error(in + ": invalid packing: " + why + " (tolerance " + format_double(tolerance) + ")");
  }
}

void setup(CLI::App& cmd) {
  auto in = std::make_shared<std::string>();
  auto tol = std::make_shared<double>(1e-9);
  cmd.add_option("--in", *in, "packing file")->required();
  cmd.add_option("--tolerance", *tol, "largest overlap or support gap accepted, in diameters")->capture_default_str();
  cmd.callback([in, tol] { run_check(*in, *tol); });
}

Command_registration reg{"check", "Validate a packing: overlaps, support contacts, stability (JSON on stdout)", 40,
                         setup};

}  // namespace
}  // namespace silo::app
