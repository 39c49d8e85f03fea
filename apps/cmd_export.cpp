// silo export: LAMMPS dump (+ contacts as a dump local of BONDS) and VTK PolyData of a packing,
// with supports and arches as per-disk columns (docs/viewers.md).
#include "analysis/export.h"
#include "apps/commands.h"
#include "core/io/packing_checks.h"
#include "core/io/packing_io.h"

namespace silo::app {
namespace {

void setup(CLI::App& cmd) {
  auto in = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  cmd.add_option("--in", *in, "packing file")->required();
  cmd.add_option("--out", *out, "output prefix: writes PREFIX.dump, PREFIX.contacts.dump and PREFIX.vtp")->required();
  cmd.callback([in, out] { analysis::export_packing(io::read_analysable_packing(*in), *out); });
}

Command_registration reg{"export", "Export a packing as a LAMMPS dump (with contacts) and a VTK .vtp file", 70, setup};

}  // namespace
}  // namespace silo::app
