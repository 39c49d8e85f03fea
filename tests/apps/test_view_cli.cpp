// silo view end to end: one self-contained page for any packing files, disks matched across a
// discharge through the removed_ids that `silo discharge` writes, density overlays of the first
// and last files, per-disk fields from CSV; bad input gives one line naming the file and
// leaves no page (an existing page is kept as it was).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "core/io/packing_io.h"
#include "support/test_util.h"

namespace silo {
namespace {

using nlohmann::json;

json page_data(const std::filesystem::path& page) {
  const std::string html = test::slurp(page);
  const std::string open = "class=\"silo-viewer-data\">";
  const auto start = html.find(open, html.find("<body>"));
  EXPECT_NE(start, std::string::npos);
  const auto end = html.find("</script>", start);
  return json::parse(html.substr(start + open.size(), end - start - open.size()));
}

class View_cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = test::temp_dir("view");
    deposit = (dir / "deposit.packing").string();
    discharged = (dir / "discharged.packing").string();
    ASSERT_EQ(test::run_silo("deposit --n 160 --width 8 --seed 11 --quiet --out " + deposit).exit_code, 0);
    const auto r = test::run_silo("discharge --in " + deposit + " --aperture 2.2 --quiet --out " + discharged);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    outcome = json::parse(r.out);
  }
  void TearDown() override { std::filesystem::remove_all(dir); }
  std::filesystem::path dir;
  std::string deposit, discharged;
  json outcome;
};

TEST_F(View_cli, DepositAndDischargeInOnePage) {
  const auto page = dir / "v.html";
  const auto r = test::run_silo("view " + deposit + " " + discharged + " --out " + page.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "");
  const json j = page_data(page);
  EXPECT_EQ(j["title"], "deposit.packing \u2026 discharged.packing");
  const json& snaps = j["groups"][0]["snapshots"];
  ASSERT_EQ(snaps.size(), 2u);
  EXPECT_EQ(snaps[0]["label"], "deposit.packing");
  EXPECT_EQ(snaps[1]["label"], "discharged.packing");
  const Packing before = io::read_packing(deposit), after = io::read_packing(discharged);
  EXPECT_EQ(snaps[0]["x"].size(), before.size());
  EXPECT_EQ(snaps[1]["x"].size(), after.size());
  // The discharge's removed disks are the ones the correspondence leaves out.
  ASSERT_FALSE(snaps[1]["previous"].is_null());
  const auto previous = snaps[1]["previous"].get<std::vector<int>>();
  EXPECT_EQ(before.size() - previous.size(), outcome["removed"].get<std::size_t>());
  for (std::size_t i = 0; i < previous.size(); ++i) EXPECT_EQ(after.r[i], before.r[previous[i]]);
  // Density overlays of the five families (the column from the discharge's aperture), first and last file.
  const json& dens = j["groups"][0]["density"];
  ASSERT_EQ(dens.size(), 5u);
  EXPECT_EQ(dens[4]["name"], "column (D = 2.2, rho = 1)");
  for (const auto& d : dens) {
    EXPECT_EQ(d["before_label"], "deposit.packing");
    EXPECT_EQ(d["after_label"], "discharged.packing");
    EXPECT_EQ(d["after"].size(), d["before"].size());
  }
}

TEST_F(View_cli, FieldsAndOptions) {
  const auto fields = dir / "fields.csv";
  {
    std::ofstream f(fields);
    f << "id,score\n0,1.5\n3,2.5\n";
  }
  const auto page = dir / "v.html";
  const auto r = test::run_silo("view " + deposit + " --fields " + fields.string() +
                                " --rho 2 --dtheta 30 --title Mine --out " + page.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = page_data(page);
  EXPECT_EQ(j["title"], "Mine");
  const json& s = j["groups"][0]["snapshots"][0];
  EXPECT_EQ(s["fields"]["score"][0].get<double>(), 1.5);
  EXPECT_TRUE(s["fields"]["score"][1].is_null());
  EXPECT_EQ(s["fields"]["score"][3].get<double>(), 2.5);
  const json& dens = j["groups"][0]["density"];
  ASSERT_EQ(dens.size(), 4u);  // a deposit has no aperture: no column
  EXPECT_EQ(dens[0]["name"], "rings (rho = 2)");
  EXPECT_EQ(dens[1]["cells"].size(), 6u);
  EXPECT_TRUE(dens[0]["after"].is_null());
  ASSERT_EQ(test::run_silo("view " + deposit + " --no-density --out " + page.string()).exit_code, 0);
  EXPECT_TRUE(page_data(page)["groups"][0]["density"].empty());
}

TEST_F(View_cli, StructureFieldsAreThoseOfSiloStructure) {
  const auto page = dir / "v.html", st = dir / "structure";
  ASSERT_EQ(test::run_silo("structure --in " + deposit + " --out " + st.string()).exit_code, 0);
  const auto r = test::run_silo("view " + deposit + " --structure --out " + page.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json fields = page_data(page)["groups"][0]["snapshots"][0]["fields"];
  std::vector<std::string> names;
  for (const auto& [name, values] : fields.items()) names.push_back(name);
  EXPECT_EQ(names, (std::vector<std::string>{"cell_area", "coordination", "local_phi", "psi6"}));
  // disks.csv: id,x,y,r,cell_area,local_phi,free_surface,coordination,wall_contacts,base_contacts,psi6,...
  std::istringstream csv(test::slurp(st / "disks.csv"));
  std::string line;
  std::getline(csv, line);
  std::size_t rows = 0, free_surface = 0;
  while (std::getline(csv, line)) {
    std::vector<std::string> f;
    std::istringstream in(line);
    for (std::string x; std::getline(in, x, ',');) f.push_back(x);
    const std::size_t id = std::stoul(f[0]);
    EXPECT_EQ(fields["cell_area"][id].get<double>(), std::stod(f[4]));
    if (f[6] == "1") {
      EXPECT_TRUE(fields["local_phi"][id].is_null());  // a free-surface cell: no local_phi
      ++free_surface;
    } else {
      EXPECT_EQ(fields["local_phi"][id].get<double>(), std::stod(f[5]));
    }
    EXPECT_EQ(fields["coordination"][id].get<double>(), std::stod(f[7]));
    EXPECT_EQ(fields["psi6"][id].get<double>(), std::stod(f[10]));
    ++rows;
  }
  EXPECT_EQ(rows, fields["psi6"].size());
  EXPECT_GT(free_surface, 0u);
  // The same names from a CSV and from --structure are refused, naming the field.
  const auto again =
      test::run_silo("view " + deposit + " --fields " + st.string() + " --structure --out " + page.string());
  EXPECT_NE(again.exit_code, 0);
  EXPECT_NE(again.err.find("given twice"), std::string::npos) << again.err;
}

TEST_F(View_cli, BadInputNamesTheFileAndWritesNothing) {
  const auto page = dir / "v.html";
  const auto expect_error = [&](const std::string& args, const std::string& what) {
    const auto r = test::run_silo(args + " --out " + page.string());
    EXPECT_NE(r.exit_code, 0) << args;
    EXPECT_EQ(test::count_lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(page)) << args;
  };
  const auto broken = dir / "broken.packing";
  {
    std::ofstream f(broken);
    f << "# silo-packing 1\n# width=8 aperture=0 periodic=0\nid,x,y,r,s1,s2\n0,1,0.5,0.5,base,\n1,2,zz,0.5,,\n";
  }
  expect_error("view " + deposit + " " + broken.string(), broken.string() + ":5:");
  expect_error("view " + (dir / "none.packing").string(), "none.packing");
  const auto fields = dir / "fields.csv";
  {
    std::ofstream f(fields);
    f << "id,score\n0,1\n999,2\n";
  }
  expect_error("view " + deposit + " --fields " + fields.string(), fields.string() + ":3:");
  expect_error("view " + deposit + " --fields " + fields.string() + " --fields " + fields.string(), "--fields");
  expect_error("view " + deposit + " --dtheta 7", "--dtheta");
  expect_error("view " + deposit + " --rho 0", "--rho");
  // An existing page is left as it was.
  { std::ofstream(page) << "old"; }
  EXPECT_NE(test::run_silo("view " + broken.string() + " --out " + page.string()).exit_code, 0);
  EXPECT_EQ(test::slurp(page), "old");
}

TEST_F(View_cli, DischargeRecordsTheRemovedIds) {
  const Packing after = io::read_packing(discharged);
  const std::string ids = after.meta("removed_ids", "none");
  ASSERT_NE(ids, "none");
  std::size_t count = ids.empty() ? 0 : 1;
  for (char c : ids) count += c == ',';
  EXPECT_EQ(count, outcome["removed"].get<std::size_t>());
}

}  // namespace
}  // namespace silo
