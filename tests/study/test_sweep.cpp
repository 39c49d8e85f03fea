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

}  // namespace
}  // namespace silo::study
