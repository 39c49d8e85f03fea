// Exports (docs/viewers.md): the LAMMPS dump and the VTK file hold every disk with its exact
// position and radius, its supports and its arch; the dump local labels the contacts BONDS with
// the column names OVITO maps by itself; every pair of disks joined by a support is one bond,
// typed by whether it is a mutually stable pair (of the blocking arch or another).
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <sstream>

#include "analysis/arches.h"
#include "analysis/export.h"
#include "core/deposition.h"
#include "core/format.h"
#include "core/io/packing_io.h"
#include "core/size_distributions.h"
#include "support/containers.h"
#include "support/test_util.h"

namespace silo {
namespace {

Packing small_deposit() {
  Filling_spec spec;
  spec.n = 120;
  spec.width = 8;
  spec.seed = 5;
  Packing p = make_filling(spec);
  deposit(p, {});
  return p;
}

// Two disks leaning on each other between the walls (an arch of two over an aperture), and a
// third one resting on them.
Packing two_disk_arch() {
  Packing p;
  p.container.width = 1.8;
  p.container.aperture = 0.5;
  p.add_disk(0.5, 1.0, 0.5, support_left, 1);   // left support: the wall; right support: disk 1
  p.add_disk(1.3, 1.6, 0.5, 0, support_right);  // left support: disk 0; right support: the wall
  p.add_disk(0.7, 1.98, 0.5, 0, 1);
  return p;
}

// The lines of `text` after the line starting with `header`, up to the next ITEM or the end.
std::vector<std::string> section(const std::string& text, const std::string& header) {
  std::istringstream in(text);
  std::string line;
  std::vector<std::string> rows;
  bool inside = false;
  while (std::getline(in, line)) {
    if (inside && line.rfind("ITEM:", 0) == 0) break;
    if (inside) rows.push_back(line);
    if (line.rfind(header, 0) == 0) inside = true;
  }
  return rows;
}

std::string dump_support(Support s) { return std::to_string(is_disk(s) ? s + 1 : s); }

TEST(Export, LammpsDumpHoldsEveryDiskWithSupportsAndArch) {
  const Packing p = small_deposit();
  const std::string dump = analysis::format_lammps_dump(p);
  ASSERT_EQ(section(dump, "ITEM: NUMBER OF ATOMS"), std::vector<std::string>{std::to_string(p.size())});
  EXPECT_NE(dump.find("\nITEM: ATOMS id type radius x y z s1 s2 arch\n"), std::string::npos);
  const auto rows = section(dump, "ITEM: ATOMS");
  ASSERT_EQ(rows.size(), p.size());
  const auto report = analysis::analyse_arches(p);
  ASSERT_FALSE(report.arches.empty());
  std::vector<int> arch(p.size(), -1);
  for (std::size_t k = 0; k < report.arches.size(); ++k)
    for (auto i : report.arches[k].disks) arch[i] = static_cast<int>(k);
  for (std::size_t i = 0; i < p.size(); ++i) {
    std::istringstream in(rows[i]);
    int id, type, a;
    double r, x, y, z;
    std::string s1, s2;
    in >> id >> type >> r >> x >> y >> z >> s1 >> s2 >> a;
    ASSERT_FALSE(in.fail()) << rows[i];
    EXPECT_EQ(id, static_cast<int>(i + 1));
    EXPECT_EQ(r, p.r[i]);
    EXPECT_EQ(x, p.x[i]);
    EXPECT_EQ(y, p.y[i]);
    EXPECT_EQ(s1, dump_support(p.s1[i]));
    EXPECT_EQ(s2, dump_support(p.s2[i]));
    EXPECT_EQ(a, arch[i]);
  }
}

TEST(Export, ContactsAreBondsOvitoMapsByItself) {
  const Packing p = small_deposit();
  const std::string text = analysis::format_lammps_contacts(p);
  EXPECT_EQ(text.find("ENTRIES"), std::string::npos);
  EXPECT_NE(text.find("\nITEM: BONDS index ParticleIdentifiers.A ParticleIdentifiers.B BondType\n"), std::string::npos);
  // Every pair of disks joined by a recorded support, once.
  std::set<std::pair<int, int>> pairs;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (const Support s : {p.s1[i], p.s2[i]})
      if (is_disk(s)) pairs.insert({std::min<int>(static_cast<int>(i), s), std::max<int>(static_cast<int>(i), s)});
  ASSERT_EQ(section(text, "ITEM: NUMBER OF BONDS"), std::vector<std::string>{std::to_string(pairs.size())});
  const auto rows = section(text, "ITEM: BONDS");
  ASSERT_EQ(rows.size(), pairs.size());
  std::set<std::pair<int, int>> written;
  std::size_t arch_bonds = 0;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    std::istringstream in(rows[k]);
    int index, a, b, type;
    in >> index >> a >> b >> type;
    EXPECT_EQ(index, static_cast<int>(k + 1));
    EXPECT_TRUE(type == 1 || type == 2) << rows[k];  // no aperture: no blocking arch
    const bool mutual = analysis::are_mutually_stable(p, a - 1, b - 1);
    EXPECT_EQ(type == 2, mutual) << rows[k];
    arch_bonds += mutual;
    written.insert({std::min(a, b) - 1, std::max(a, b) - 1});
  }
  EXPECT_EQ(written, pairs);
  std::size_t expected_arch_bonds = 0;
  for (const auto& arch : analysis::analyse_arches(p).arches) expected_arch_bonds += arch.size() - 1;
  EXPECT_EQ(arch_bonds, expected_arch_bonds);
  EXPECT_GT(arch_bonds, 0u);
}

TEST(Export, BlockingArchBondsAndWallSupportsByHand) {
  const Packing p = two_disk_arch();
  const auto report = analysis::analyse_arches(p);
  ASSERT_EQ(report.arches.size(), 1u);
  ASSERT_TRUE(report.blocking.has_value());
  EXPECT_EQ(section(analysis::format_lammps_contacts(p), "ITEM: BONDS"),
            (std::vector<std::string>{"1 1 2 3", "2 3 1 1", "3 3 2 1"}));
  EXPECT_EQ(
      section(analysis::format_lammps_dump(p), "ITEM: ATOMS"),
      (std::vector<std::string>{"1 1 0.5 0.5 1 0 -3 2 0", "2 1 0.5 1.3 1.6 0 1 -4 0", "3 1 0.5 0.7 1.98 0 1 2 -1"}));
  const std::string vtp = analysis::format_vtp(p);
  EXPECT_NE(vtp.find("Name=\"s1\" format=\"ascii\">\n-3\n0\n0\n"), std::string::npos);
  EXPECT_NE(vtp.find("Name=\"s2\" format=\"ascii\">\n1\n-4\n1\n"), std::string::npos);
  EXPECT_NE(vtp.find("Name=\"arch\" format=\"ascii\">\n0\n0\n-1\n"), std::string::npos);
  // Cell data: the three vertices, then the three lines.
  EXPECT_NE(vtp.find("Name=\"BondType\" format=\"ascii\">\n0\n0\n0\n3\n1\n1\n"), std::string::npos);
}

TEST(Export, VtpHoldsEveryDiskAndContact) {
  const Packing p = small_deposit();
  const std::string vtp = analysis::format_vtp(p);
  const auto contacts = analysis::support_bonds(p);
  EXPECT_NE(vtp.find("NumberOfPoints=\"" + std::to_string(p.size()) + "\""), std::string::npos);
  EXPECT_NE(vtp.find("NumberOfLines=\"" + std::to_string(contacts.size()) + "\""), std::string::npos);
  std::istringstream in(vtp.substr(vtp.find("format=\"ascii\">\n") + 16));
  for (std::size_t i = 0; i < p.size(); ++i) {
    double x, y, z;
    in >> x >> y >> z;
    EXPECT_EQ(x, p.x[i]);
    EXPECT_EQ(y, p.y[i]);
    EXPECT_EQ(z, 0.0);
  }
  const auto array = [&](const std::string& name) {
    const std::string marker = "Name=\"" + name + "\" format=\"ascii\">\n";
    const auto at = vtp.find(marker);
    EXPECT_NE(at, std::string::npos) << name;
    return vtp.substr(at + marker.size());
  };
  std::istringstream radii(array("radius")), s1(array("s1")), s2(array("s2")), arch(array("arch"));
  const auto arch_of = analysis::arch_of_disks(p);
  for (std::size_t i = 0; i < p.size(); ++i) {
    double r;
    int a, b, k;
    radii >> r;
    s1 >> a;
    s2 >> b;
    arch >> k;
    EXPECT_EQ(r, p.r[i]);
    EXPECT_EQ(a, p.s1[i]);  // the .vtp numbers disks from 0, like the packing
    EXPECT_EQ(b, p.s2[i]);
    EXPECT_EQ(k, arch_of[i]);
  }
}

TEST(Export, ObstaclesAndHopperWallsAreExported) {
  Packing p;
  p.container = test::hopper_with_obstacle();
  p.add_disk(5, 4, 0.5, obstacle_support(0));
  p.add_disk(6, 4, 0.5, support_none);
  // The dump: the disks, then the obstacle as atom 3 of type 2; disk 1 (atom 1) rests on it.
  const std::string dump = analysis::format_lammps_dump(p);
  EXPECT_NE(dump.find("ITEM: NUMBER OF ATOMS\n3\n"), std::string::npos) << dump;
  EXPECT_NE(dump.find("\n1 1 0.5 5 4 0 3 -1 -1\n"), std::string::npos) << dump;
  EXPECT_NE(dump.find("\n3 2 0.5 5 3 0 -1 -1 -1\n"), std::string::npos) << dump;
  const auto bonds = analysis::support_bonds(p);
  ASSERT_EQ(bonds.size(), 1u);
  EXPECT_EQ(bonds[0].b, 2);  // the obstacle's id, n + 0
  // The .vtp: 2 disks + 1 obstacle + 4 wall ends; the walls are two lines of BondType 4.
  const std::string vtp = analysis::format_vtp(p);
  EXPECT_NE(vtp.find("NumberOfPoints=\"7\" NumberOfVerts=\"3\" NumberOfLines=\"3\""), std::string::npos);
  EXPECT_NE(vtp.find("Name=\"kind\" format=\"ascii\">\n1\n1\n2\n3\n3\n3\n3\n"), std::string::npos);
  // The walls' ends (0, 4)-(4, 0) and (10, 4)-(6, 0); 4 = 4 tan 45 degrees, rounded.
  const std::string top = format_double(4 * std::tan(45 * (M_PI / 180)));
  EXPECT_NE(vtp.find("5 3 0\n0 " + top + " 0\n4 0 0\n10 " + top + " 0\n6 0 0\n"), std::string::npos) << vtp;
  EXPECT_NE(vtp.find("0 2\n3 4\n5 6\n"), std::string::npos);
  EXPECT_NE(vtp.find("0\n0\n0\n1\n4\n4\n</DataArray>\n</CellData>"), std::string::npos);
  // A box has no kind array.
  EXPECT_EQ(analysis::format_vtp(small_deposit()).find("kind"), std::string::npos);
}

TEST(Export, CommandWritesTheThreeFiles) {
  const auto dir = test::temp_dir("export");
  io::write_packing(dir / "p.csv", small_deposit());
  const auto r = test::run_silo("export --in " + (dir / "p.csv").string() + " --out " + (dir / "p").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* ext : {".dump", ".contacts.dump", ".vtp"})
    EXPECT_TRUE(std::filesystem::exists(dir / (std::string("p") + ext)));
  EXPECT_NE(test::slurp(dir / "p.contacts.dump").find("ITEM: NUMBER OF BONDS"), std::string::npos);
  const auto bad = test::run_silo("export --in " + (dir / "none.csv").string() + " --out " + (dir / "q").string());
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.err.find("none.csv"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir / "q.vtp"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace silo
