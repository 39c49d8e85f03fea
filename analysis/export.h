// Exports of a packing for the viewers people already use (docs/viewers.md):
//  - a LAMMPS "dump custom" file, `id type radius x y z s1 s2 arch` (ids from 1), which OVITO
//    reads as particles with their radii;
//  - the contacts as a LAMMPS "dump local" file labelled BONDS (`ITEM: NUMBER OF BONDS`,
//    `ITEM: BONDS index ParticleIdentifiers.A ParticleIdentifiers.B BondType`), whose column
//    names OVITO maps to its bond properties by itself;
//  - a VTK XML PolyData file (.vtp) for ParaView: disks as vertices with point data radius, id,
//    s1, s2, arch; contacts as lines with cell data BondType.
// Per-disk columns: s1, s2 = the supporting disk's id as the file numbers disks (from 1 in the
// dump, from 0 in the .vtp), or -1 none, -2 base, -3 left wall, -4 right wall; arch = index of
// the disk's arch (analysis::analyse_arches, lowest first) or -1.
// Contacts: every pair of disks joined by a recorded support, once (ParticleIdentifiers.A the
// supported disk); BondType 1 = a support, 2 = a mutually stable pair (an arch), 3 = a pair of
// the blocking arch. Numbers are written in shortest round-trip form, so positions and radii
// read back exactly.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "core/packing.h"

namespace silo::analysis {

enum class Bond_type : int { support = 1, arch = 2, blocking_arch = 3 };

struct Support_bond {
  int a = 0, b = 0;  // disk ids (from 0): a is supported by b (or the pair is mutually stable)
  Bond_type type = Bond_type::support;
};

// Disk-disk contacts recorded as supports, each unordered pair once, ordered by (a, b); a
// mutually stable pair is typed arch (blocking_arch in the blocking arch). A support on
// obstacle K is a bond to id n + K (the obstacles follow the n disks in the exports: type-2
// atoms of the dump; in the .vtp points with "kind" 2, and the hopper walls as lines of
// BondType 4 between points of kind 3).
std::vector<Support_bond> support_bonds(const Packing& p);

// Index of each disk's arch (analyse_arches order), or -1.
std::vector<int> arch_of_disks(const Packing& p);

std::string format_lammps_dump(const Packing& p);
std::string format_lammps_contacts(const Packing& p);
std::string format_vtp(const Packing& p);

// Writes PREFIX.dump, PREFIX.contacts.dump and PREFIX.vtp (each atomically).
void export_packing(const Packing& p, const std::filesystem::path& prefix);

}  // namespace silo::analysis
