// Sweeps (study/sweep.h): the product of [[sweep]] tables, each point's scene loaded and
// validated as a scene of its own, errors that name the key and the point.
#include <gtest/gtest.h>

#include <string>

#include "core/error.h"
#include "study/scene_io.h"
#include "support/error_message.h"

namespace silo::study {
namespace {

const std::string base = R"(
[container]
width = 6.0
aperture = 2.5
[particles]
count = 40
[tapping]
amplitudes = [1.5]
equilibration_taps = 2
production_taps = 4
save_every = 2
[run]
name = "base"
)";

std::string message_of(const std::string& text) {
  return test::error_message([&] { parse_sweep(text, "s.toml", "s"); });
}

TEST(Sweep, PointsAreTheProductFirstTableOutermost) {
  const auto sw = parse_sweep(base + R"(
[[sweep]]
key = "particles.count"
values = [40, 48, 60]
[[sweep]]
key = "deposition.index"
values = ["grid", "delaunay"]
)",
                              "s.toml", "s");
  ASSERT_TRUE(sw);
  EXPECT_EQ(sw->name, "base");
  ASSERT_EQ(sw->axes.size(), 2u);
  EXPECT_TRUE(sw->axes[0].numeric());
  EXPECT_FALSE(sw->axes[1].numeric());
  ASSERT_EQ(sw->points.size(), 6u);
  const std::int64_t counts[] = {40, 40, 48, 48, 60, 60};
  for (std::size_t p = 0; p < 6; ++p) {
    const Sweep_point& pt = sw->points[p];
    EXPECT_EQ(pt.scene.particles.count, counts[p]);
    EXPECT_EQ(pt.scene.deposition.index, p % 2 ? geo::Index_kind::delaunay : geo::Index_kind::grid);
    EXPECT_EQ(pt.scene.run.name, pt.label);
    EXPECT_EQ(pt.scene.container.width, 6.0);  // the base scene's other keys
  }
  EXPECT_EQ(sw->points[3].label, "count=48_index=delaunay");
  EXPECT_EQ(sweep_point_folder("out", sw->points[3]), std::filesystem::path("out/points/count=48_index=delaunay"));
  // A key the base scene leaves out, and a section it does not have.
  const auto sections = parse_sweep(base + "[[sweep]]\nkey = \"analysis.rho\"\nvalues = [0.5, 1.0]\n", "s.toml", "s");
  ASSERT_TRUE(sections);
  ASSERT_TRUE(sections->points[0].scene.analysis);
  EXPECT_EQ(sections->points[0].scene.analysis->rho, 0.5);
  EXPECT_EQ(sections->points[1].scene.analysis->rho, 1.0);
}

TEST(Sweep, PlainScenesAreNoSweepsAndSweepsAreNoPlainScenes) {
  EXPECT_FALSE(parse_sweep(base, "s.toml", "s"));
  const std::string sweep = base + "[[sweep]]\nkey = \"particles.count\"\nvalues = [40]\n";
  EXPECT_TRUE(parse_sweep(sweep, "s.toml", "s"));
  try {
    parse_scene(sweep, "s.toml");
    FAIL() << "a sweep loaded as one scene";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("s.toml: [[sweep]] tables make a sweep"), std::string::npos) << e.what();
  }
}

TEST(Sweep, EveryPointIsValidatedAndItsErrorNamesTheKeyAndThePoint) {
  const std::string bad_point = message_of(base + "[[sweep]]\nkey = \"particles.count\"\nvalues = [40, -3]\n");
  EXPECT_NE(bad_point.find("s.toml (sweep point particles.count = -3): particles.count = -3"), std::string::npos)
      << bad_point;
  EXPECT_EQ(bad_point.find('\n'), std::string::npos);
  const std::string wrong_type = message_of(base + "[[sweep]]\nkey = \"particles.count\"\nvalues = [40, \"many\"]\n");
  EXPECT_NE(wrong_type.find("(sweep point particles.count = many)"), std::string::npos) << wrong_type;
  EXPECT_NE(wrong_type.find("particles.count"), std::string::npos) << wrong_type;
  const struct {
    const char* tables;
    const char* expected;
  } cases[] = {
      {"[[sweep]]\nkey = \"particles.colour\"\nvalues = [1]\n", "s.toml: sweep[0].key = \"particles.colour\" is not a scene key"},
      {"[[sweep]]\nkey = \"run.name\"\nvalues = [\"a\"]\n", "s.toml: sweep[0].key = \"run.name\" cannot be swept"},
      {"[[sweep]]\nkey = \"particles.count\"\nvalues = []\n", "s.toml: sweep[0].values must be a non-empty array"},
      {"[[sweep]]\nkey = \"particles.count\"\nvalues = [40, 40]\n", "s.toml: sweep[0].values[1] = 40 is listed twice"},
      {"[[sweep]]\nkey = \"particles.count\"\n", "s.toml: missing key 'sweep[0].values'"},
      {"[[sweep]]\nkey = \"particles.count\"\nvalues = [40]\nstep = 2\n", "s.toml: unknown key 'sweep[0].step'"},
      {"[[sweep]]\nkey = \"particles.count\"\nvalues = [40]\n[[sweep]]\nkey = \"particles.count\"\nvalues = [41]\n",
       "s.toml: sweep[1].key = \"particles.count\" is swept twice"},
      {"sweep = 3\n", "s.toml: sweep must be [[sweep]] tables"},
  };
  for (const auto& c : cases) {
    // The tables go before the base's tables would swallow them: put them at the top.
    const std::string m = message_of(std::string(c.tables) + base);
    EXPECT_NE(m.find(c.expected), std::string::npos) << c.tables << " -> " << m;
  }
}

TEST(Sweep, PointsTablesSetSeveralKeysAtOnce) {
  const std::string gaussian = R"(
[particles]
count = 40
distribution = "gaussian"
mean = 0.5
sigma = 0.05
radius_min = 0.3
radius_max = 0.7
[tapping]
amplitudes = [1.5]
equilibration_taps = 2
production_taps = 4
save_every = 2
[[sweep]]
points = [
  { "particles.sigma" = 0.1 },
  { particles.sigma = 0.2, label = "wide" },
  { particles = { distribution = "bidisperse", radius = 0.4, radius2 = 0.6, fraction2 = 0.5 } },
  { "particles.distribution" = "mono", label = "sigma=0" },
]
[[sweep]]
key = "container.aperture"
values = [2.0, 2.5]
[container]
width = 6.0
)";
  const auto sw = parse_sweep(gaussian, "s.toml", "s");
  ASSERT_TRUE(sw);
  ASSERT_EQ(sw->axes.size(), 2u);
  const Sweep_axis& a = sw->axes[0];
  EXPECT_TRUE(a.points_table());
  EXPECT_FALSE(a.numeric());  // one point sets several keys
  EXPECT_EQ(a.values, (std::vector<std::string>{"sigma=0.1", "wide", "distribution=bidisperse_radius=0.4_radius2=0.6_fraction2=0.5",
                                                "sigma=0"}));
  EXPECT_EQ(a.keys(), (std::vector<std::string>{"particles.sigma", "particles.distribution", "particles.radius",
                                                "particles.radius2", "particles.fraction2"}));
  EXPECT_EQ(a.title(), "particles.sigma, particles.distribution, particles.radius, particles.radius2, particles.fraction2");
  ASSERT_EQ(a.settings[2].size(), 4u);
  EXPECT_EQ(a.settings[2][3].key, "particles.fraction2");
  EXPECT_EQ(a.settings[2][3].number, 0.5);
  ASSERT_EQ(sw->points.size(), 8u);
  EXPECT_EQ(sw->points[0].label, "sigma=0.1_aperture=2");
  EXPECT_EQ(sw->points[3].label, "wide_aperture=2.5");
  EXPECT_EQ(sw->points[7].label, "sigma=0_aperture=2.5");
  EXPECT_EQ(sw->points[1].scene.particles.sigma, 0.1);
  EXPECT_EQ(sw->points[1].scene.container.apertures, std::vector<double>{2.5});
  EXPECT_EQ(sw->points[2].scene.particles.sigma, 0.2);
  EXPECT_EQ(sw->points[2].scene.particles.distribution, Size_distribution::gaussian);
  EXPECT_EQ(sw->points[2].scene.particles.radius_min, 0.3);  // the base's other keys
  // The bidisperse point: the base's gaussian keys, unused there, are dropped.
  const Scene& bi = sw->points[4].scene;
  EXPECT_EQ(bi.particles.distribution, Size_distribution::bidisperse);
  EXPECT_EQ(bi.particles.radius, 0.4);
  EXPECT_EQ(bi.particles.radius2, 0.6);
  EXPECT_EQ(bi.particles.fraction2, 0.5);
  EXPECT_EQ(scene_to_toml(bi).find("sigma"), std::string::npos);
  EXPECT_EQ(sw->points[6].scene.particles.distribution, Size_distribution::mono);
  EXPECT_EQ(sw->points[6].scene.particles.radius, 0.5);
  // One key per point, the same key, numbers: a numeric table, as a key table.
  const auto numeric = parse_sweep(base + "[[sweep]]\npoints = [{\"particles.count\" = 40}, {particles.count = 48}]\n",
                                   "s.toml", "s");
  ASSERT_TRUE(numeric);
  EXPECT_TRUE(numeric->axes[0].numeric());
  EXPECT_EQ(numeric->axes[0].numbers, (std::vector<double>{40, 48}));
  EXPECT_EQ(numeric->points[1].label, "count=48");
}

TEST(Sweep, PointsTablesAreCheckedAtLoad) {
  // A key the point sets but its own values leave unused is an error naming the point.
  const std::string unused = message_of(base + "[[sweep]]\npoints = [{\"particles.sigma\" = 0.1}]\n");
  EXPECT_NE(unused.find("s.toml (sweep point particles.sigma = 0.1): key 'particles.sigma' is not used by"),
            std::string::npos)
      << unused;
  const std::string missing =
      message_of(base + "[[sweep]]\npoints = [{\"particles.distribution\" = \"bidisperse\", \"particles.radius2\" = 0.6}]\n");
  EXPECT_NE(missing.find("(sweep point particles.distribution = bidisperse, particles.radius2 = 0.6): missing key "
                         "'particles.fraction2'"),
            std::string::npos)
      << missing;
  const std::string bound = message_of(base + "[[sweep]]\npoints = [{particles.count = 40, particles.radius = -1}]\n");
  EXPECT_NE(bound.find("(sweep point particles.count = 40, particles.radius = -1): particles.radius = -1 must be"),
            std::string::npos)
      << bound;
  const struct {
    const char* tables;
    const char* expected;
  } cases[] = {
      {"[[sweep]]\npoints = [{\"particles.colour\" = 1}]\n", "s.toml: sweep[0].points[0]: \"particles.colour\" is not a scene key"},
      {"[[sweep]]\npoints = [{count = 1}]\n", "s.toml: sweep[0].points[0]: \"count\" is not a scene key"},
      {"[[sweep]]\npoints = [{\"run.name\" = \"x\"}]\n", "s.toml: sweep[0].points[0]: \"run.name\" cannot be swept"},
      {"[[sweep]]\npoints = []\n", "s.toml: sweep[0].points must be a non-empty array of inline tables"},
      {"[[sweep]]\npoints = [1, 2]\n", "s.toml: sweep[0].points must be a non-empty array of inline tables"},
      {"[[sweep]]\npoints = [{label = \"x\"}]\n", "s.toml: sweep[0].points[0] sets no key"},
      {"[[sweep]]\npoints = [{label = 3, \"particles.count\" = 40}]\n", "key 'sweep[0].points[0].label' must be a string"},
      {"[[sweep]]\npoints = [{\"particles.count\" = 40, particles = {count = 41}}]\n",
       "s.toml: sweep[0].points[0]: \"particles.count\" is set twice"},
      {"[[sweep]]\npoints = [{\"particles.count\" = 40, \"deposition.index\" = \"grid\"}, {\"deposition.index\" = \"grid\", "
       "\"particles.count\" = 40}]\n",
       "s.toml: sweep[0].points[1] sets the same values as another point"},
      {"[[sweep]]\npoints = [{\"particles.count\" = 40, label = \"a\"}, {\"particles.count\" = 48, label = \"a\"}]\n",
       "s.toml: sweep[0].points[1]: label a is that of another point"},
      {"[[sweep]]\npoints = [{\"particles.count\" = 40}]\nkey = \"particles.count\"\nvalues = [1]\n",
       "s.toml: sweep[0] has points = [...] and key/values: give one of the two"},
      {"[[sweep]]\npoints = [{\"particles.count\" = 40}]\n[[sweep]]\nkey = \"particles.count\"\nvalues = [41]\n",
       "s.toml: sweep[1].key = \"particles.count\" is swept twice"},
      {"[[sweep]]\nkey = \"particles.count\"\nvalues = [41]\n[[sweep]]\npoints = [{\"particles.count\" = 40}]\n",
       "s.toml: sweep[1]: \"particles.count\" is swept twice"},
      {"[[sweep]]\nkey = \"particles.count\"\nvalues = [40, 41, 42, 43, 44, 45, 46, 47, 48, 49, 50]\n"
       "[[sweep]]\nkey = \"run.seed\"\nvalues = [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]\n"
       "[[sweep]]\nkey = \"tapping.mc_sweeps\"\nvalues = [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]\n"
       "[[sweep]]\nkey = \"deposition.delta\"\nvalues = [0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.07, 0.08, 0.09, 0.1]\n",
       "s.toml: the [[sweep]] tables give 11000 points; at most 10000"},
  };
  for (const auto& c : cases) {
    const std::string m = message_of(std::string(c.tables) + base);
    EXPECT_NE(m.find(c.expected), std::string::npos) << c.tables << " -> " << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
}

TEST(Sweep, ThePolydispersitySceneIsTheReferenceProtocolAtFiveDistributions) {
  // data/scenes/polydispersity.toml (docs/polydispersity.md): loaded and every point validated.
  const auto sw = load_sweep(std::filesystem::path(SILO_SOURCE_DIR) / "data" / "scenes" / "polydispersity.toml");
  ASSERT_TRUE(sw);
  EXPECT_EQ(sw->name, "polydispersity");
  ASSERT_EQ(sw->points.size(), 5u);
  const char* labels[] = {"sigma=0", "sigma=0.05", "sigma=0.1", "sigma=0.2", "bidisperse"};
  for (std::size_t p = 0; p < 5; ++p) {
    SCOPED_TRACE(labels[p]);
    const Scene& s = sw->points[p].scene;
    EXPECT_EQ(sw->points[p].label, labels[p]);
    EXPECT_EQ(s.particles.count, 1500);
    EXPECT_EQ(s.container.width, 24.78);
    EXPECT_EQ(s.container.apertures, std::vector<double>{2.5});
    EXPECT_EQ(s.deposition.delta, 0.0062);
    EXPECT_EQ(s.tapping.amplitudes, (std::vector<double>{1.1, 1.5, 2.0}));
    EXPECT_EQ(s.tapping.mc_sweeps, 20);
    ASSERT_TRUE(s.analysis);
    EXPECT_EQ(s.analysis->families.size(), 5u);
    EXPECT_EQ(parse_scene(scene_to_toml(s), "roundtrip"), s);
  }
  EXPECT_EQ(sw->points[0].scene.particles.distribution, Size_distribution::mono);
  EXPECT_EQ(sw->points[0].scene.particles.radius, 0.5);
  const double sigmas[] = {0.05, 0.1, 0.2};
  for (std::size_t p = 1; p <= 3; ++p) {
    const auto& particles = sw->points[p].scene.particles;
    EXPECT_EQ(particles.distribution, Size_distribution::gaussian);
    EXPECT_EQ(particles.mean, 0.5);
    EXPECT_EQ(particles.sigma, sigmas[p - 1]);
  }
  const auto& bi = sw->points[4].scene.particles;
  EXPECT_EQ(bi.distribution, Size_distribution::bidisperse);
  EXPECT_EQ(0.5 * (bi.radius + bi.radius2), 0.5);  // the same mean radius, 50:50
  EXPECT_EQ(bi.fraction2, 0.5);
}

}  // namespace
}  // namespace silo::study
