// The "scaling" section and the calibration keys ("segment", "place") of marker-set files.
#include <gtest/gtest.h>

#include "rameno/io/marker_set.hpp"

namespace rameno::io {
namespace {

constexpr const char* kSet = R"({
  "markers": [
    { "name": "A", "landmark": true },
    { "name": "B", "aliases": ["B2"] },
    { "name": "C1", "site": "cluster_1", "segment": "r_upperarm", "place": true }
  ],
  "scaling": [
    { "name": "arm", "joints": ["r_shoulder"], "pairs": [["A", "B2"], ["joint:r_shoulder", "A"]] },
    { "name": "rest", "joints": ["*"], "pairs": [["A", "B"]], "description": "everything else" }
  ]
})";

TEST(MarkerSetScaling, ReadsRulesAndCalibrationKeysAndWritesThemBack) {
  std::vector<Warning> w;
  auto set = parse_marker_set(kSet, "s.json", &w);
  ASSERT_TRUE(set.ok()) << set.error().to_string();
  EXPECT_TRUE(w.empty());
  ASSERT_EQ(set->scaling.size(), 2u);
  EXPECT_EQ(set->scaling[0].name, "arm");
  EXPECT_EQ(set->scaling[0].joints, std::vector<std::string>{"r_shoulder"});
  ASSERT_EQ(set->scaling[0].pairs.size(), 2u);
  EXPECT_EQ(set->scaling[0].pairs[0].b, "B2");
  EXPECT_EQ(mocap::scaling_joint(set->scaling[0].pairs[1].a), std::optional<std::string_view>("r_shoulder"));
  EXPECT_FALSE(mocap::scaling_joint("A"));
  EXPECT_EQ(set->markers[2].segment, std::optional<std::string>("r_upperarm"));
  EXPECT_EQ(set->markers[2].place, std::optional<bool>(true));
  EXPECT_FALSE(set->markers[0].place);
  auto again = parse_marker_set(format_marker_set(*set), "again.json");
  ASSERT_TRUE(again.ok()) << again.error().to_string();
  EXPECT_EQ(*again, *set);
}

TEST(MarkerSetScaling, AxesAreReadByLetterOrAnatomicalNameAndWrittenBack) {
  constexpr const char* text = R"({
    "markers": [{ "name": "A" }, { "name": "B" }],
    "scaling": [
      { "name": "all", "joints": ["*"], "pairs": [["A", "B"]] },
      { "name": "depth", "joints": ["*"], "axes": "depth", "pairs": [["A", "B"]] },
      { "name": "front", "joints": ["*"], "axes": ["height", "width"], "pairs": [["A", "B"]] },
      { "name": "zx", "joints": ["*"], "axes": "zx", "pairs": [["A", "B"]] }
    ]
  })";
  auto set = parse_marker_set(text, "axes.json");
  ASSERT_TRUE(set.ok()) << set.error().to_string();
  ASSERT_EQ(set->scaling.size(), 4u);
  EXPECT_EQ(set->scaling[0].axes, "xyz");
  EXPECT_EQ(set->scaling[1].axes, "z");
  EXPECT_EQ(set->scaling[2].axes, "xy");
  EXPECT_EQ(set->scaling[3].axes, "xz");
  auto again = parse_marker_set(format_marker_set(*set), "again.json");
  ASSERT_TRUE(again.ok()) << again.error().to_string();
  EXPECT_EQ(*again, *set);
  for (const char* bad : {"\"w\"", "\"xx\"", "\"\"", "[]", "3", "[\"depth\", 1]", "\"breadth\""}) {
    const std::string json = std::string("{\"markers\":[{\"name\":\"A\"},{\"name\":\"B\"}],\n\"scaling\":[{\"joints\":[\"*\"],\n\"axes\": ") +
                             bad + ", \"pairs\":[[\"A\",\"B\"]]}]}";
    auto r = parse_marker_set(json, "bad.json");
    ASSERT_FALSE(r.ok()) << bad;
    EXPECT_NE(r.error().message.find("\"axes\" must be"), std::string::npos) << r.error().to_string();
    EXPECT_EQ(r.error().line, 3u) << bad;
  }
}

TEST(MarkerSetScaling, MalformedRulesAreErrorsWithTheirLine) {
  struct Case {
    const char* json;
    const char* message;
    std::size_t line;
  };
  const Case cases[] = {
      {"{\"markers\":[{\"name\":\"A\"},{\"name\":\"B\"}],\n\"scaling\": {}}", "must be an array", 2},
      {"{\"markers\":[{\"name\":\"A\"},{\"name\":\"B\"}],\n\"scaling\":[\n{\"pairs\":[[\"A\",\"B\"]]}]}", "\"joints\"", 3},
      {"{\"markers\":[{\"name\":\"A\"},{\"name\":\"B\"}],\n\"scaling\":[{\"joints\":[\"x\"],\n\"pairs\":[[\"A\"]]}]}", "two strings", 3},
      {"{\"markers\":[{\"name\":\"A\"},{\"name\":\"B\"}],\n\"scaling\":[{\"joints\":[\"x\"],\n\"pairs\":[[\"A\",\"Z\"]]}]}",
       "\"Z\" is neither a marker", 3},
      {"{\"markers\":[{\"name\":\"A\"},{\"name\":\"B\"}],\n\"scaling\":[{\"joints\":[\"x\"],\n\"pairs\":[[\"A\",\"A\"]]}]}", "to itself", 3},
      {"{\"markers\":[{\"name\":\"A\",\n\"place\": 1}]}", "\"place\" must be true or false", 2},
      {"{\"markers\":[{\"name\":\"A\",\n\"segment\": \"\"}]}", "\"segment\" must not be empty", 2},
  };
  for (const Case& c : cases) {
    auto set = parse_marker_set(c.json, "bad.json");
    ASSERT_FALSE(set.ok()) << c.json;
    EXPECT_NE(set.error().message.find(c.message), std::string::npos) << set.error().to_string();
    EXPECT_EQ(set.error().line, c.line) << set.error().to_string();
  }
}

TEST(MarkerSetScaling, BundledSetsHaveScalingRules) {
  for (const char* name : {"thesis", "thesis-scapula", "isb", "ktk-wheelchair"}) {
    auto set = load_marker_set(std::string(RAMENO_DATA_DIR) + "/markersets/" + name + ".json");
    ASSERT_TRUE(set.ok()) << set.error().to_string();
    EXPECT_FALSE(set->scaling.empty()) << name;
  }
}

}  // namespace
}  // namespace rameno::io
