#include "rameno/io/bvh.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "rameno/math/rotation.hpp"

namespace rameno::io {
namespace {

TEST(Bvh, FormatAndParseRoundTripExactly) {
  Bvh b;
  b.joints.push_back({"hips", std::nullopt, {1, 2, 3},
                      {BvhChannel::x_position, BvhChannel::y_position, BvhChannel::z_position, BvhChannel::y_rotation,
                       BvhChannel::x_rotation, BvhChannel::z_rotation},
                      std::nullopt, 0});
  b.joints.push_back({"left leg", 0u, {0.5, -4, 0}, {BvhChannel::x_rotation, BvhChannel::z_rotation}, Eigen::Vector3d(0, -3, 0.25), 6});
  b.joints.push_back({"right", 0u, {-0.5, -4, 0}, {}, Eigen::Vector3d(0, -3, 0), 8});
  b.frame_count = 2;
  b.frame_time_s = 0.04;
  b.values = {1, 2, 3, 10, 20, 30, 40, 50, -1.5, 2.25, 3, -10, -20, -30, 0.125, 0};
  auto back = parse_bvh(format_bvh(b), "x.bvh");
  ASSERT_TRUE(back.ok()) << back.error().to_string();
  EXPECT_EQ(*back, b);  // names with spaces, zero channels, End Sites, the channel order
}

TEST(Bvh, ReadsACmuFile) {
  const std::filesystem::path path = std::filesystem::path(RAMENO_SHARED_DATA_DIR) / "imusim-qtm-tsv-cmu-bvh" / "16_15.bvh";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "shared data not present: " << path;
  std::vector<Warning> w;
  auto b = read_bvh(path.string(), {}, &w);
  ASSERT_TRUE(b.ok()) << b.error().to_string();
  EXPECT_TRUE(w.empty());
  // Counted in the file itself: 29 ROOT/JOINT lines, 7 End Sites, CHANNELS adding up to 90
  // (6 + 28 × 3), "Frames: 471", "Frame Time: 0.00833333" (120 Hz).
  EXPECT_EQ(b->joints.size(), 29u);
  EXPECT_EQ(std::count_if(b->joints.begin(), b->joints.end(), [](const BvhJoint& j) { return j.end_site.has_value(); }), 7);
  EXPECT_EQ(b->channel_count(), 90u);
  EXPECT_EQ(b->frame_count, 471u);
  EXPECT_DOUBLE_EQ(b->frame_time_s, 0.00833333);
  EXPECT_EQ(b->joints[0].name, "root");
  EXPECT_EQ(b->joints[1].name, "lowerback");
  EXPECT_EQ(b->joints.back().name, "ltoes");
  EXPECT_EQ(b->joints[0].offset, Eigen::Vector3d(6.939, 97.422, -151.953));
  EXPECT_DOUBLE_EQ(b->values[0], 6.939);     // first frame, Xposition
  EXPECT_DOUBLE_EQ(b->values[3], -3.83555);  // first frame, root Zrotation
  // Its motion on its own skeleton: the figure stands (the head stays above the root).
  const model::Skeleton s = skeleton_from_bvh(*b, 0.01);
  const model::Motion m = motion_from_bvh(*b, s, 0.01);
  const auto p = model::joint_positions(s, m);
  const auto head = static_cast<std::size_t>(s.joint_id("head").value);
  for (std::size_t f = 0; f < m.frame_count(); f += 50)
    EXPECT_GT(p[f * s.joint_count() + head].y(), p[f * s.joint_count()].y()) << f;
  // Re-written and read again, the values agree to the 6 decimals written.
  auto again = parse_bvh(format_bvh(*b), "again.bvh");
  ASSERT_TRUE(again.ok());
  ASSERT_EQ(again->values.size(), b->values.size());
  for (std::size_t i = 0; i < b->values.size(); ++i) ASSERT_NEAR(again->values[i], b->values[i], 5e-7 + 1e-12);  // CMU writes up to 7 decimals
}

struct Bad {
  std::string text;
  std::size_t line, column;
  const char* words;
};

TEST(Bvh, MalformedFilesGiveTheirPlace) {
  const std::string head = "HIERARCHY\nROOT a\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Xrotation Yrotation Zrotation\n";
  const std::vector<Bad> cases = {
      {"", 0, 0, "empty"},
      {"HIERARCHIE\n", 1, 1, "HIERARCHY"},
      {"HIERARCHY\nROOT a\n{\n  OFFSET 0 x 0\n", 4, 12, "number"},
      {"HIERARCHY\nROOT a\n{\n  OFFSET 0 0 0\n  CHANNELS 2 Xrotation\n}\n", 6, 1, "channel name"},
      {"HIERARCHY\nROOT a\n{\n  OFFSET 0 0 0\n  CHANNELS 2 Xrotation Xrotation\n", 5, 24, "twice"},
      {"HIERARCHY\nROOT a\n{\n  OFFSET 0 0 0\n  CHANNELS 7 Xrotation\n", 5, 12, "channel count"},
      {"HIERARCHY\nROOT a\n{\n  OFFSET 0 0 0\n  CHANNELS 0\n  JOINT b\n  {\n    OFFSET 0 0 0\n", 0, 0, "ends inside joint b"},
      {head + "}\nMOTION\nFrames: 2\nFrame Time: 0.1\n1 2 3\n4 5\n", 11, 1, "has 2 values"},
      {head + "}\nMOTION\nFrames: 2\nFrame Time: 0.1\n1 2 3\n      \n", 0, 0, "after 1 frames"},
      {head + "}\nMOTION\nFrames: 2\nFrame Time: 0.1\n1 2 3\n", 0, 0, "more than the rest"},
      {head + "}\nMOTION\nFrames: 2\nFrame Time: 0.1\n1 2 3\n4 five 6\n", 11, 3, "number"},
      {head + "}\nMOTION\nFrames: 2\nFrame Time: 0\n", 9, 13, "positive"},
      {head + "}\nMOTION\nFrames: 99999999999\nFrame Time: 0.1\n1 2 3\n", 0, 0, "more than the rest"},
  };
  for (const auto& c : cases) {
    const auto r = parse_bvh(c.text, "bad.bvh");
    ASSERT_FALSE(r.ok()) << c.text;
    EXPECT_EQ(r.error().file, "bad.bvh");
    if (c.line) {
      EXPECT_EQ(r.error().line, c.line) << r.error().to_string();
      EXPECT_EQ(r.error().column, c.column) << r.error().to_string();
    }
    EXPECT_NE(r.error().message.find(c.words), std::string::npos) << r.error().to_string();
  }
  // Deep nesting is refused, not recursed into without bound.
  std::string deep = "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 0\n";
  for (int i = 0; i < 300; ++i) deep += "JOINT j" + std::to_string(i) + "\n{\nOFFSET 0 0 0\nCHANNELS 0\n";
  const auto r = parse_bvh(deep, "deep.bvh");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("deeper"), std::string::npos) << r.error().to_string();
  // Extra frame lines are a warning, not an error.
  std::vector<Warning> w;
  const auto extra = parse_bvh(head + "}\nMOTION\nFrames: 1\nFrame Time: 0.1\n1 2 3\n4 5 6\n", "extra.bvh", {}, &w);
  ASSERT_TRUE(extra.ok());
  EXPECT_EQ(extra->frame_count, 1u);
  EXPECT_EQ(w.size(), 1u);
}

}  // namespace
}  // namespace rameno::io
