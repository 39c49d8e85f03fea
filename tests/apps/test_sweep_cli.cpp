// End to end: a sweep of the tiny scene through `silo run` (study/sweep.h): the point folders,
// sweep.json, the comparison figures and the page; the same files for 1 and 2 threads and on a
// rerun; a bad point refused at load, before anything is written.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/test_util.h"

namespace silo {
namespace {

namespace fs = std::filesystem;

std::string tiny_text() { return test::slurp(std::string(SILO_SOURCE_DIR) + "/data/scenes/tiny.toml"); }

void write(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
}

// Every file under `a` and `b`, byte for byte.
void expect_same_tree(const fs::path& a, const fs::path& b) {
  std::size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(a)) {
    if (!e.is_regular_file()) continue;
    ++files;
    const fs::path rel = fs::relative(e.path(), a);
    ASSERT_TRUE(fs::exists(b / rel)) << rel;
    EXPECT_EQ(test::slurp(e.path()), test::slurp(b / rel)) << rel;
  }
  std::size_t other = 0;
  for (const auto& e : fs::recursive_directory_iterator(b)) other += e.is_regular_file();
  EXPECT_EQ(files, other);
  EXPECT_GT(files, 20u);
}

TEST(SweepCli, TwoPointsGiveTheirStudiesTheComparisonAndThePage) {
  const auto dir = test::temp_dir("sweep");
  const fs::path scene = dir / "sweep.toml";
  write(scene, tiny_text() + "\n[[sweep]]\nkey = \"container.aperture\"\nvalues = [2.0, 2.5]\n");
  auto r = test::run_silo("run " + scene.string() + " --out " + (dir / "one").string() + " --threads 1 --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path out = dir / "one";
  const auto sweep = nlohmann::json::parse(test::slurp(out / "sweep.json"));
  ASSERT_EQ(sweep["points"].size(), 2u);
  EXPECT_EQ(sweep["axes"][0]["key"], "container.aperture");
  const std::string page = test::slurp(out / "index.html");
  for (std::size_t p = 0; p < 2; ++p) {
    const auto& pt = sweep["points"][p];
    const double aperture = p == 0 ? 2.0 : 2.5;
    EXPECT_EQ(pt["values"]["container.aperture"].get<double>(), aperture);
    const fs::path folder = out / pt["folder"].get<std::string>();
    ASSERT_TRUE(fs::exists(folder / "summary.json")) << folder;
    // The point's results are its own summary's.
    const auto summary = nlohmann::json::parse(test::slurp(folder / "summary.json"));
    const auto& a = summary["amplitudes"][0];
    ASSERT_EQ(pt["results"].size(), 1u);
    EXPECT_EQ(pt["results"][0]["aperture"].get<double>(), aperture);
    EXPECT_EQ(pt["results"][0]["phi_bulk"]["mean"], a["statistics"]["phi_bulk"]["mean"]);
    EXPECT_EQ(pt["results"][0]["mean_avalanche"]["mean"], a["apertures"][0]["mean_avalanche"]);
    const double depth = pt["results"][0]["rarefied_depth"]["mean"].get<double>();
    EXPECT_GT(depth, 0.0);  // the outlet's vault is emptier than the bulk
    EXPECT_LE(depth, a["statistics"]["phi_bulk"]["mean"].get<double>());
    EXPECT_NE(page.find("href=\"points/" + pt["label"].get<std::string>() + "/index.html\""), std::string::npos);
  }
  for (const char* f : {"sweep_phi_bulk", "sweep_mean_avalanche", "sweep_fraction_in_arches", "sweep_rarefied_depth",
                        "sweep_rarefied_extent"}) {
    EXPECT_GT(fs::file_size(out / "figures" / (std::string(f) + ".png")), 1000u) << f;
    EXPECT_NE(page.find(std::string("figures/") + f + ".png"), std::string::npos) << f;
  }
  // Two threads, and a rerun on the finished folder: the same files.
  r = test::run_silo("run " + scene.string() + " --out " + (dir / "two").string() + " --threads 2 --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_same_tree(out, dir / "two");
  r = test::run_silo("run " + scene.string() + " --out " + (dir / "two").string() + " --threads 2 --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_same_tree(out, dir / "two");
  fs::remove_all(dir);
}

TEST(SweepCli, PointsSettingSeveralKeysGoToSweepJsonAndACategoricalAxis) {
  const auto dir = test::temp_dir("sweep-points");
  const fs::path scene = dir / "points.toml";
  // The tiny scene as a gaussian bed; one point mono, one bidisperse (the base's gaussian keys
  // dropped there), one gaussian with another sigma.
  std::string text = tiny_text();
  text.replace(text.find("count = 40"), 10,
               "count = 40\ndistribution = \"gaussian\"\nmean = 0.5\nsigma = 0.05\nradius_min = 0.4\nradius_max = 0.6");
  write(scene, text + "\n[[sweep]]\npoints = [{\"particles.distribution\" = \"mono\", label = \"sigma=0\"},\n"
                      "  {\"particles.sigma\" = 0.1},\n"
                      "  {particles = {distribution = \"bidisperse\", radius = 0.45, radius2 = 0.55, fraction2 = 0.5}, "
                      "label = \"bidisperse\"}]\n");
  const fs::path out = dir / "out";
  const auto r = test::run_silo("run " + scene.string() + " --out " + out.string() + " --threads 2 --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto sweep = nlohmann::json::parse(test::slurp(out / "sweep.json"));
  const auto& axis = sweep["axes"][0];
  EXPECT_FALSE(axis.contains("key"));
  EXPECT_EQ(axis["keys"], nlohmann::json::parse(R"(["particles.distribution", "particles.sigma", "particles.radius",
                                                   "particles.radius2", "particles.fraction2"])"));
  EXPECT_EQ(axis["values"], nlohmann::json::parse(R"(["sigma=0", "sigma=0.1", "bidisperse"])"));
  EXPECT_EQ(axis["points"][2]["particles.radius2"].get<double>(), 0.55);
  ASSERT_EQ(sweep["points"].size(), 3u);
  const auto& bi = sweep["points"][2];
  EXPECT_EQ(bi["label"], "bidisperse");
  EXPECT_EQ(bi["values"]["particles.distribution"], "bidisperse");
  EXPECT_EQ(bi["values"]["particles.fraction2"].get<double>(), 0.5);
  EXPECT_EQ(sweep["points"][1]["values"], nlohmann::json::parse(R"({"particles.sigma": 0.1})"));
  // Each point's effective scene is its own: the bidisperse point has no gaussian key left.
  const std::string bi_scene = test::slurp(out / "points" / "bidisperse" / "scene.toml");
  EXPECT_NE(bi_scene.find("distribution = \"bidisperse\""), std::string::npos) << bi_scene;
  EXPECT_EQ(bi_scene.find("sigma"), std::string::npos) << bi_scene;
  EXPECT_NE(test::slurp(out / "points" / "sigma=0.1" / "scene.toml").find("sigma = 0.1"), std::string::npos);
  // The figures against the points' labels (a categorical axis), one tick label each.
  const std::string svg = test::slurp(out / "figures" / "sweep_phi_bulk.svg");
  EXPECT_GT(svg.size(), 1000u);
  EXPECT_NE(test::slurp(out / "index.html").find("<td>bidisperse</td>"), std::string::npos);
  fs::remove_all(dir);
}

TEST(SweepCli, ABadPointIsRefusedBeforeAnyOutput) {
  const auto dir = test::temp_dir("sweep-bad");
  const fs::path scene = dir / "bad.toml";
  write(scene, tiny_text() + "\n[[sweep]]\nkey = \"particles.count\"\nvalues = [40, 0]\n");
  const auto r = test::run_silo("run " + scene.string() + " --out " + (dir / "out").string() + " --quiet");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("bad.toml (sweep point particles.count = 0): particles.count = 0"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace silo
