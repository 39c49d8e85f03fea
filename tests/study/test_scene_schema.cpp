// The scene schema (study/scene_schema.h): the key table of docs/run.md is the
// schema's, every key is read, written and read back through its one declaration,
// and every key that applies is written into scene.toml.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "study/scene_io.h"
#include "study/scene_schema.h"
#include "support/test_util.h"

namespace silo::study {
namespace {

TEST(SceneSchema, TheDocsKeyTableIsTheSchemas) {
  const std::string docs = test::slurp(std::filesystem::path(SILO_SOURCE_DIR) / "docs" / "run.md");
  const std::string begin = "<!-- scene keys: begin (silo run --list-keys) -->\n", end = "<!-- scene keys: end -->";
  const auto from = docs.find(begin), to = docs.find(end);
  ASSERT_NE(from, std::string::npos);
  ASSERT_NE(to, std::string::npos);
  EXPECT_EQ(docs.substr(from + begin.size(), to - from - begin.size()), scene_keys_markdown())
      << "regenerate the table of docs/run.md with `silo run --list-keys`";
}

TEST(SceneSchema, EveryKeyIsDeclaredOnceInADeclaredTable) {
  std::set<std::string> seen, tables;
  for (const Scene_section& s : scene_sections()) tables.insert(std::string(s.name));
  for (const Scene_key& k : scene_keys()) {
    EXPECT_TRUE(seen.insert(k.dotted()).second) << k.dotted() << " declared twice";
    EXPECT_TRUE(tables.count(std::string(k.section))) << k.dotted();
    EXPECT_FALSE(k.help.empty()) << k.dotted();
    EXPECT_EQ(find_scene_key(k.section, k.name), &k);
    if (k.type == Key_type::choice) {
      EXPECT_GE(k.choices.size(), 2u) << k.dotted();
    }
  }
  EXPECT_EQ(find_scene_key("tapping", "amplitude"), nullptr);
}

// A scene with both optional tables written out has a line for every key that
// applies to it (aliases and absent optional values aside), in schema order.
TEST(SceneSchema, SceneTomlWritesEveryKeyThatApplies) {
  Scene s = parse_scene("[container]\nwidth = 10.0\naperture = 2.5\nwall_angle = 30.0\nhopper_outlet = 3.0\n"
                        "aperture_x = 5.0\nobstacles = [{x = 5.0, y = 6.0, radius = 0.5}]\n"
                        "[discharge]\nmode = \"sequence\"\nunclog = \"local\"\nunclog_radius = 3.0\n[particles]\ncount = 50\n"
                        "[tapping]\namplitudes = [1.5]\ntarget_sem = 1e-3\n"
                        "[analysis]\nheight = 20.0\n[structure]\n[run]\nname = \"x\"\n",
                        "s.toml");
  const std::string text = scene_to_toml(s);
  std::size_t at = 0;
  for (const Scene_key& k : scene_keys()) {
    if (!k.alias_of.empty() || (k.not_used && !k.not_used(s).empty())) continue;
    const auto line = text.find("\n" + std::string(k.name) + " = ", at);
    ASSERT_NE(line, std::string::npos) << k.dotted() << " missing or out of order in\n" << text;
    at = line + 1;
  }
  EXPECT_EQ(parse_scene(text, "back.toml"), s);
}

// Values set through the schema are read back by get, for every type.
TEST(SceneSchema, SetAndGetAgree) {
  Scene s;
  s.analysis.emplace();
  s.structure.emplace();
  const Scene_key& amplitudes = *find_scene_key("tapping", "amplitudes");
  amplitudes.set(s, std::vector<double>{1.25, 2.5});
  EXPECT_EQ(s.tapping.amplitudes, (std::vector<double>{1.25, 2.5}));
  EXPECT_EQ(std::get<std::vector<double>>(amplitudes.get(s)), s.tapping.amplitudes);
  const Scene_key& numeric = *find_scene_key("deposition", "numeric");
  numeric.set(s, std::int64_t{1});
  EXPECT_EQ(s.deposition.numeric, geo::Numeric_mode::plain_double);
  EXPECT_EQ(numeric.choices.at(std::get<std::int64_t>(numeric.get(s))), "double");
  const Scene_key& aperture = *find_scene_key("container", "aperture");
  aperture.set(s, 0.0);  // one number 0: no discharge
  EXPECT_TRUE(s.container.apertures.empty());
  aperture.set(s, 2.5);
  EXPECT_EQ(s.container.apertures, std::vector<double>{2.5});
  find_scene_key("analysis", "dtheta")->set(s, 6.0);
  EXPECT_EQ(s.analysis->dtheta, std::vector<double>{6.0});
  find_scene_key("structure", "psi6")->set(s, std::int64_t{2});
  EXPECT_EQ(s.structure->psi6, analysis::Psi6_weighting::contacts);
}

}  // namespace
}  // namespace silo::study
