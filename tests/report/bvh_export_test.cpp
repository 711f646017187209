// BVH written from a solved motion (report/export.hpp writes motion.bvh this way): the hierarchy of
// the model, and the motion read back equal.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "rameno/ik/motion.hpp"
#include "rameno/io/bvh.hpp"
#include "rameno/math/rotation.hpp"
#include "rameno/model/animation.hpp"
#include "support/synthetic_solve.hpp"

namespace rameno::report {
namespace {

using namespace rameno::io;  // the format under test
using ik::motion_from_solution;

constexpr double kDeg = std::numbers::pi / 180.0;

const testing::SyntheticSolve& solve() {
  static const testing::SyntheticSolve s;
  return s;
}

TEST(Bvh, HierarchyHasTheModelsJointsOffsetsAndChannels) {
  const auto& sy = solve();
  const model::Motion m = motion_from_solution(sy.skeleton, sy.dofs, sy.solution);
  const Bvh b = bvh_from_motion(sy.skeleton, m);
  ASSERT_EQ(b.joints.size(), sy.skeleton.joint_count());
  EXPECT_EQ(b.frame_count, m.frame_count());
  EXPECT_NEAR(b.frame_time_s, 1.0 / 50.0, 1e-12);
  EXPECT_EQ(b.channel_count(), 6 + 3 * (sy.skeleton.joint_count() - 1));
  const auto& joints = sy.skeleton.joints();
  for (std::size_t j = 0; j < joints.size(); ++j) {
    EXPECT_EQ(b.joints[j].name, joints[j].name);
    // Centimetres, from the parent's centre.
    const Eigen::Vector3d expected = 100.0 * (joints[j].parent ? joints[j].center - sy.skeleton.joint(*joints[j].parent).center
                                                               : joints[j].center);
    EXPECT_LT((b.joints[j].offset - expected).norm(), 1e-9) << joints[j].name;
    EXPECT_EQ(b.joints[j].end_site.has_value(), joints[j].children.empty()) << joints[j].name;
  }
  EXPECT_EQ(b.joints[0].channels.size(), 6u);
  EXPECT_EQ(b.joints[0].channels[0], BvhChannel::x_position);
  EXPECT_EQ(b.joints[1].channels,
            (std::vector<BvhChannel>{BvhChannel::z_rotation, BvhChannel::x_rotation, BvhChannel::y_rotation}));
}

TEST(Bvh, WrittenAndReadBackGivesTheSameMotion) {
  const auto& sy = solve();
  const model::Motion m = motion_from_solution(sy.skeleton, sy.dofs, sy.solution);
  for (const bool auto_order : {false, true}) {
    BvhWriteOptions o;
    o.auto_order = auto_order;
    const std::string text = format_bvh(bvh_from_motion(sy.skeleton, m, o));
    auto back = parse_bvh(text, "motion.bvh");
    ASSERT_TRUE(back.ok()) << back.error().to_string();
    const model::Skeleton s2 = skeleton_from_bvh(*back, 0.01);
    ASSERT_EQ(s2.joint_count(), sy.skeleton.joint_count());
    for (std::size_t j = 0; j < s2.joint_count(); ++j)
      EXPECT_LT((s2.joints()[j].center - sy.skeleton.joints()[j].center).norm(), 1e-8);
    const model::Motion m2 = motion_from_bvh(*back, s2, 0.01);
    ASSERT_EQ(m2.frame_count(), m.frame_count());
    // The same motion: every joint centre at the same place in every frame (6 decimals of cm and
    // of degrees in the file: 1e-8 m and 2e-8 rad per value).
    const auto p1 = model::joint_positions(sy.skeleton, m);
    const auto p2 = model::joint_positions(s2, m2);
    ASSERT_EQ(p1.size(), p2.size());
    double worst = 0.0;
    for (std::size_t i = 0; i < p1.size(); ++i) worst = std::max(worst, (p1[i] - p2[i]).norm());
    EXPECT_LT(worst, 1e-6) << "auto order " << auto_order;
    // And every non-root joint turns the same way.
    for (std::size_t f = 0; f < m.frame_count(); ++f)
      for (std::size_t j = 1; j < m.joint_count; ++j) {
        const model::JointId id{static_cast<std::int32_t>(j)};
        EXPECT_LT(math::angle_between(m.rotation(f, id), m2.rotation(f, id)), 1e-6);
      }
    EXPECT_NEAR(m2.times.back(), m.duration(), 1e-9);
  }
}

TEST(Bvh, AutoOrderKeepsAwayFromGimbalLock) {
  // A joint turned 90° about X throughout: in ZXY order the middle angle X = 90° is gimbal lock;
  // the automatic order must pick one whose middle axis is not X.
  const auto& sy = solve();
  model::Motion m(3, sy.skeleton.joint_count(), 10.0);
  const model::JointId sh = sy.skeleton.joint_id("r_shoulder");
  for (std::size_t f = 0; f < 3; ++f)
    m.rotation(f, sh) = Eigen::AngleAxisd(0.5 * std::numbers::pi, Eigen::Vector3d::UnitX()) *
                        Eigen::AngleAxisd(0.1 * static_cast<double>(f), Eigen::Vector3d::UnitY());
  BvhWriteOptions o;
  o.auto_order = true;
  const Bvh b = bvh_from_motion(sy.skeleton, m, o);
  const auto& ch = b.joints[static_cast<std::size_t>(sh.value)].channels;
  ASSERT_EQ(ch.size(), 3u);
  EXPECT_NE(ch[1], BvhChannel::x_rotation);
  (void)kDeg;
}

}  // namespace
}  // namespace rameno::report
