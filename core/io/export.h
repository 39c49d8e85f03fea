// Exports of a packing for other viewers: a LAMMPS "dump custom" file (id type
// radius x y z, ids from 1) with the contacts as a "dump local" file, and a VTK
// XML PolyData file (.vtp) for ParaView with the disks as vertices (radius and id
// as point data) and the contacts as lines. Numbers are written in shortest
// round-trip form, so positions and radii read back exactly.
#pragma once
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "core/packing.h"

namespace silo::io {

// Disk-disk contacts recorded as supports: pairs (i, j), i the supported disk.
std::vector<std::pair<int, int>> support_contacts(const Packing& p);

std::string format_lammps_dump(const Packing& p);
std::string format_lammps_contacts(const Packing& p);
std::string format_vtp(const Packing& p);

// Writes PREFIX.dump, PREFIX.contacts.dump and PREFIX.vtp (atomically).
void export_packing(const Packing& p, const std::filesystem::path& prefix);

}  // namespace silo::io
