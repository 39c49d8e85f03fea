// Export round trip: the LAMMPS dump and the VTK file hold every disk with its
// exact position and radius, and every recorded disk-disk support as a contact.
#include <gtest/gtest.h>

#include <sstream>

#include "core/deposition.h"
#include "core/io/export.h"
#include "core/io/packing_io.h"
#include "core/scenes.h"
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

TEST(Export, LammpsDumpHoldsEveryDiskExactly) {
  const Packing p = small_deposit();
  std::istringstream in(io::format_lammps_dump(p));
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line) && line != "ITEM: NUMBER OF ATOMS") {}
  in >> n;
  ASSERT_EQ(n, p.size());
  while (std::getline(in, line) && line.rfind("ITEM: ATOMS", 0) != 0) {}
  EXPECT_EQ(line, "ITEM: ATOMS id type radius x y z");
  for (std::size_t i = 0; i < n; ++i) {
    int id, type;
    double r, x, y, z;
    in >> id >> type >> r >> x >> y >> z;
    EXPECT_EQ(id, static_cast<int>(i + 1));
    EXPECT_EQ(r, p.r[i]);
    EXPECT_EQ(x, p.x[i]);
    EXPECT_EQ(y, p.y[i]);
  }
  std::istringstream c(io::format_lammps_contacts(p));
  std::size_t m = 0;
  while (std::getline(c, line) && line != "ITEM: NUMBER OF ENTRIES") {}
  c >> m;
  EXPECT_EQ(m, io::support_contacts(p).size());
  EXPECT_GT(m, p.size());  // most disks rest on two disks
}

TEST(Export, VtpHoldsEveryDiskAndContact) {
  const Packing p = small_deposit();
  const std::string vtp = io::format_vtp(p);
  EXPECT_NE(vtp.find("NumberOfPoints=\"" + std::to_string(p.size()) + "\""), std::string::npos);
  EXPECT_NE(vtp.find("NumberOfLines=\"" + std::to_string(io::support_contacts(p).size()) + "\""), std::string::npos);
  std::istringstream in(vtp.substr(vtp.find("format=\"ascii\">\n") + 16));
  for (std::size_t i = 0; i < p.size(); ++i) {
    double x, y, z;
    in >> x >> y >> z;
    EXPECT_EQ(x, p.x[i]);
    EXPECT_EQ(y, p.y[i]);
    EXPECT_EQ(z, 0.0);
  }
  std::istringstream radii(vtp.substr(vtp.find("Name=\"radius\" format=\"ascii\">\n") + 31));
  for (std::size_t i = 0; i < p.size(); ++i) {
    double r;
    radii >> r;
    EXPECT_EQ(r, p.r[i]);
  }
}

TEST(Export, CommandWritesTheThreeFiles) {
  const auto dir = test::temp_dir("export");
  io::write_packing(dir / "p.csv", small_deposit());
  const auto r = test::run_silo("export --in " + (dir / "p.csv").string() + " --out " + (dir / "p").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* ext : {".dump", ".contacts.dump", ".vtp"}) EXPECT_TRUE(std::filesystem::exists(dir / (std::string("p") + ext)));
  const auto bad = test::run_silo("export --in " + (dir / "none.csv").string() + " --out " + (dir / "q").string());
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_FALSE(std::filesystem::exists(dir / "q.vtp"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace silo
