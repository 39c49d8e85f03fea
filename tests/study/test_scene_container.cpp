// The container keys of a scene (docs/containers.md): wall_angle, hopper_outlet
// (default: the largest aperture), aperture_x, obstacles = [{x, y, radius}, ...];
// read, written back, handed to the engine, and every bad value refused at load
// in one line naming the key.
#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include <filesystem>

#include "study/scene.h"
#include "study/scene_io.h"
#include "support/error_message.h"
#include "support/replaced.h"

namespace {

using silo::study::parse_scene;
using silo::study::Scene;
using silo::test::error_message;
using testing::HasSubstr;

const std::string base = R"(
[container]
width = 12.0
aperture = [2.0, 2.5]
wall_angle = 30.0
obstacles = [{x = 6.0, y = 4.0, radius = 1.0}, {x = 3, y = 9, radius = 0.5}]
[particles]
count = 50
[tapping]
amplitudes = [1.5]
production_taps = 20
)";

std::string with(const std::string& from, const std::string& to) { return silo::test::replaced(base, from, to); }

std::string refusal(const std::string& text) { return error_message([&] { parse_scene(text, "c.toml"); }); }

TEST(SceneContainer, KeysReachTheEngineAndRoundTrip) {
  const Scene s = parse_scene(base, "c.toml");
  EXPECT_EQ(s.container.wall_angle, 30);
  EXPECT_FALSE(s.container.hopper_outlet);
  EXPECT_EQ(s.container.bottom(), 2.5);  // the largest aperture
  ASSERT_EQ(s.container.obstacles.size(), 2u);
  EXPECT_EQ(s.container.obstacles[1], (silo::Obstacle{3, 9, 0.5}));
  const silo::Container c = silo::study::scene_container(s);
  EXPECT_EQ(c.hopper_outlet, 2.5);
  EXPECT_EQ(c.wall_angle, 30);
  EXPECT_EQ(c.obstacles.size(), 2u);
  EXPECT_TRUE(std::isnan(c.aperture_x));
  EXPECT_EQ(silo::study::chain_start(s).container.obstacles, c.obstacles);
  const std::string text = silo::study::scene_to_toml(s);
  EXPECT_THAT(text, HasSubstr("obstacles = [{x = 6.0, y = 4.0, radius = 1.0}, {x = 3.0, y = 9.0, radius = 0.5}]"));
  EXPECT_EQ(text.find("hopper_outlet"), std::string::npos);  // the default is not written
  EXPECT_EQ(parse_scene(text, "back.toml"), s);
  const Scene x = parse_scene(with("wall_angle = 30.0", "wall_angle = 30.0\nhopper_outlet = 3\naperture_x = 5"), "c");
  EXPECT_EQ(silo::study::scene_container(x).hopper_outlet, 3);
  EXPECT_EQ(silo::study::scene_container(x).aperture_x, 5);
  EXPECT_EQ(parse_scene(silo::study::scene_to_toml(x), "back.toml"), x);
}

TEST(SceneContainer, ABoxSceneWritesNoNewKey) {
  const Scene s = parse_scene(with("wall_angle = 30.0\nobstacles = [{x = 6.0, y = 4.0, radius = 1.0}, {x = 3, y = 9, "
                                   "radius = 0.5}]\n",
                                   ""),
                              "box.toml");
  EXPECT_TRUE(silo::study::scene_container(s).is_box());
  const std::string text = silo::study::scene_to_toml(s);
  for (const char* key : {"wall_angle", "hopper_outlet", "aperture_x", "obstacles"})
    EXPECT_EQ(text.find(key), std::string::npos) << key;
}

TEST(SceneContainer, BadValuesNameTheKey) {
  EXPECT_EQ(refusal(with("wall_angle = 30.0", "wall_angle = 90")),
            "c.toml: container.wall_angle = 90 must be in [0, 90) degrees");
  EXPECT_THAT(refusal(with("wall_angle = 30.0", "wall_angle = -1")), HasSubstr("container.wall_angle = -1"));
  EXPECT_EQ(refusal(with("wall_angle = 30.0", "wall_angle = 30.0\nhopper_outlet = 2.2")),
            "c.toml: container.aperture[1] = 2.5 is wider than the hopper's bottom (container.hopper_outlet = 2.2)");
  EXPECT_THAT(refusal(with("wall_angle = 30.0", "wall_angle = 30.0\nhopper_outlet = 12")),
              HasSubstr("c.toml: container.hopper_outlet = 12 centred at 6 leaves no room for the walls"));
  EXPECT_THAT(refusal(with("wall_angle = 30.0", "wall_angle = 30.0\nhopper_outlet = -1")),
              HasSubstr("c.toml: container.hopper_outlet = -1 must be"));
  EXPECT_THAT(refusal(with("wall_angle = 30.0", "aperture_x = 0.5")),
              HasSubstr("c.toml: container.aperture_x = 0.5 puts the outlet (width 2) outside the base"));
  EXPECT_EQ(refusal(with("radius = 0.5}", "radius = -0.5}")),
            "c.toml: container.obstacles[1].radius = -0.5 must be > 0");
  EXPECT_THAT(refusal(with("{x = 3, y = 9, radius = 0.5}", "{x = 6.5, y = 5, radius = 0.5}")),
              HasSubstr("c.toml: container.obstacles[1] = {x = 6.5, y = 5, radius = 0.5} overlaps "
                        "container.obstacles[0] = {x = 6, y = 4, radius = 1}"));
  EXPECT_THAT(refusal(with("{x = 3, y = 9, radius = 0.5}", "{x = 11.8, y = 9, radius = 0.5}")),
              HasSubstr("container.obstacles[1] = {x = 11.8, y = 9, radius = 0.5} overlaps a wall or the base"));
  // (1, 1.5): below the 30-degree wall through (4.75, 0), whose height at x = 1 is 2.17.
  EXPECT_THAT(refusal(with("{x = 3, y = 9, radius = 0.5}", "{x = 1, y = 1.5, radius = 0.4}")),
              HasSubstr("container.obstacles[1] = {x = 1, y = 1.5, radius = 0.4} lies in the solid below the "
                        "hopper-left wall"));
  EXPECT_THAT(refusal(with("{x = 3, y = 9, radius = 0.5}", "{x = 3, y = 9}")),
              HasSubstr("missing key 'container.obstacles[1].radius'"));
  EXPECT_THAT(refusal(with("{x = 3, y = 9, radius = 0.5}", "{x = 3, y = 9, r = 1}")),
              HasSubstr("unknown key 'container.obstacles[1].r'"));
  EXPECT_THAT(refusal(with("obstacles = [", "obstacles = [1, ")), HasSubstr("container.obstacles[0]"));
  EXPECT_THAT(refusal(with("width = 12.0", "width = 12.0\nperiodic = true")), HasSubstr("periodic"));
  EXPECT_THAT(refusal(with("aperture = [2.0, 2.5]", "")),
              HasSubstr("container.wall_angle = 30 needs container.hopper_outlet"));
}

}  // namespace

namespace {

// The shipped scenes (docs/containers.md): every point loaded and validated, with its container.
TEST(SceneContainer, ShippedHopperAndObstacleScenesLoad) {
  const auto dir = std::filesystem::path(SILO_SOURCE_DIR) / "data" / "scenes";
  const auto hopper = silo::study::load_sweep(dir / "hopper.toml");
  ASSERT_TRUE(hopper);
  ASSERT_EQ(hopper->points.size(), 4u);
  const double angles[] = {0, 30, 45, 60};
  for (std::size_t k = 0; k < 4; ++k) {
    const silo::Container c = silo::study::scene_container(hopper->points[k].scene);
    EXPECT_EQ(c.wall_angle, angles[k]);
    EXPECT_EQ(c.has_hopper(), k > 0);
    EXPECT_EQ(c.hopper_outlet, k > 0 ? 2.5 : 0.0);
    EXPECT_EQ(hopper->points[k].scene.discharge.mode, silo::study::Scene_discharge::Mode::sequence);
  }
  const auto obstacle = silo::study::load_sweep(dir / "obstacle.toml");
  ASSERT_TRUE(obstacle);
  ASSERT_EQ(obstacle->points.size(), 4u);
  EXPECT_TRUE(obstacle->points[0].scene.container.obstacles.empty());
  const double heights[] = {2, 3, 4.5};
  for (std::size_t k = 1; k < 4; ++k) {
    ASSERT_EQ(obstacle->points[k].scene.container.obstacles.size(), 1u);
    EXPECT_EQ(obstacle->points[k].scene.container.obstacles[0], (silo::Obstacle{7.5, heights[k - 1], 1.0}));
    EXPECT_EQ(obstacle->points[k].scene.discharge.mode, silo::study::Scene_discharge::Mode::sequence);
  }
}

}  // namespace
