// The data element of the viewer page holds any text (labels, titles, field names from files)
// without the HTML parser seeing a comment or a tag in it: "<!--<script>" in a label made the
// parser skip the element's own "</script>", and the page failed (docs/reliability.md).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/deposits.h"
#include "viewer/viewer_page.h"

namespace silo {
namespace {

using nlohmann::json;

TEST(Viewer_escapes, NoCommentOrTagOpensInsideTheDataAndTheTextReadsBack) {
  const Packing p = test::deposit_of(30, 5, 2);
  const std::vector<std::string> hostile = {"<!--<script>", "<SCRIPT>x</SCRIPT>", "<!-- a", "<s", "a<", "<<!--<<sS"};
  viewer::Group g;
  g.label = hostile[0];
  for (const auto& text : hostile)
    g.snapshots.push_back({text, p, {{text + " field", std::vector<double>(p.size(), 1.0)}}, std::nullopt});
  const viewer::Viewer_data data{"title <!--<script>", {g}};
  const std::string element = viewer::viewer_element(data);
  const std::string open = "class=\"silo-viewer-data\">";
  const auto start = element.find(open) + open.size();
  const auto end = element.find("</script>", start);
  ASSERT_NE(end, std::string::npos);
  EXPECT_EQ(end, element.rfind("</script>"));  // the element's own end is the first
  const std::string inside = element.substr(start, end - start);
  for (const char* opener : {"<!", "<s", "<S", "</"}) EXPECT_EQ(inside.find(opener), std::string::npos) << opener;
  const json j = json::parse(inside);
  EXPECT_EQ(j["title"], "title <!--<script>");
  EXPECT_EQ(j["groups"][0]["label"], hostile[0]);
  for (std::size_t k = 0; k < hostile.size(); ++k) {
    EXPECT_EQ(j["groups"][0]["snapshots"][k]["label"], hostile[k]);
    EXPECT_NE(j["groups"][0]["snapshots"][k]["fields"].dump().find(json(hostile[k] + " field").dump()),
              std::string::npos);
  }
  // The escapes change no string: the document is the one the unescaped text holds.
  EXPECT_EQ(j, json::parse(viewer::viewer_json(data)));
}

}  // namespace
}  // namespace silo
