// anatomy::wrap_angles_to_ranges: the angles a solve reports stay within one turn around each
// DOF's physical range, and are the same rotations.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "rameno/anatomy/defaults.hpp"
#include "rameno/anatomy/dof_angles.hpp"
#include "rameno/anatomy/dof_model.hpp"
#include "support/test_humanoid.hpp"

namespace rameno::anatomy {
namespace {

constexpr double kPi = std::numbers::pi;
double deg(double d) { return d * kPi / 180.0; }

TEST(WrapAngles, WoundUpAnglesComeBackWithinOneTurnOfTheRangeAsTheSameRotation) {
  const model::Skeleton s = testing::test_humanoid();
  const DofModel dm = default_dof_model(s);
  ASSERT_GE(dm.size(), 3u);
  // Three DOFs of one joint without a flip: one unlimited, one with [0°, 150°], one with [−170°, −10°].
  std::optional<model::JointId> joint;
  for (std::size_t j = 0; j < dm.joint_count() && !joint; ++j) {
    const JointDofs& jd = dm.joint(model::JointId{static_cast<std::int32_t>(j)});
    if (jd.count == 3 && !dm.flip_controller(DofIndex{jd.first + 2})) joint = model::JointId{static_cast<std::int32_t>(j)};
  }
  ASSERT_TRUE(joint);
  const auto first = static_cast<std::size_t>(dm.joint(*joint).first);
  std::vector<Range> ranges(dm.size());
  ranges[first + 1] = Range{0.0, deg(150)};
  ranges[first + 2] = Range{deg(-170), deg(-10)};
  // Two frames: the first wound up by whole turns, the second within the windows already.
  std::vector<double> q(2 * dm.size(), 0.0);
  q[first] = deg(2105);          // unlimited: window (−180°, 180°] -> −55°
  q[first + 1] = deg(75 + 730);  // window [−105°, 255°] around 75° -> 85°
  q[first + 2] = deg(-200 - 1080);  // window [−270°, 90°] around −90° -> −200°
  const std::size_t n = dm.size();
  q[n + first] = deg(179);
  q[n + first + 1] = deg(100);
  q[n + first + 2] = deg(-250);
  const std::vector<double> before = q;
  wrap_angles_to_ranges(dm, ranges, q);
  EXPECT_NEAR(q[first], deg(-55), 1e-9);
  EXPECT_NEAR(q[first + 1], deg(85), 1e-9);
  EXPECT_NEAR(q[first + 2], deg(-200), 1e-9);
  // Within the window: exactly as it was.
  EXPECT_EQ(q[n + first], before[n + first]);
  EXPECT_EQ(q[n + first + 1], before[n + first + 1]);
  EXPECT_EQ(q[n + first + 2], before[n + first + 2]);
  // The same rotation of the joint.
  const Eigen::Quaterniond r0 = dm.joint_rotation(*joint, std::span<const double>(before.data(), n));
  const Eigen::Quaterniond r1 = dm.joint_rotation(*joint, std::span<const double>(q.data(), n));
  EXPECT_GT(std::abs(r0.dot(r1)), 1.0 - 1e-12);
  for (const double v : q) {
    EXPECT_GE(v, -2 * kPi);
    EXPECT_LE(v, 2 * kPi);
  }
}

TEST(WrapAngles, TheSecondSwingFlipShiftsTheWindowByHalfATurn) {
  const model::Skeleton s = testing::test_humanoid();
  // A three-DOF joint whose third DOF has the second-swing rule, controlled by its second.
  DofModelBuilder b(s, {}, true, "xyz");
  std::optional<DofIndex> flipped;
  for (std::size_t j = 0; j < b.current().joint_count() && !flipped; ++j) {
    const JointDofs& jd = b.current().joint(model::JointId{static_cast<std::int32_t>(j)});
    if (jd.count == 3) {
      flipped = DofIndex{jd.first + 2};
      b.set_flip(*flipped, DofIndex{jd.first + 1});
    }
  }
  ASSERT_TRUE(flipped);
  const DofModel dm = std::move(b).build();
  const auto d = static_cast<std::size_t>(flipped->value);
  const auto c = static_cast<std::size_t>(dm.flip_controller(*flipped)->value);
  std::vector<Range> ranges(dm.size());
  ranges[d] = Range{deg(-60), deg(60)};
  std::vector<double> q(dm.size(), 0.0);
  q[d] = deg(200);
  wrap_angles_to_ranges(dm, ranges, q);
  EXPECT_NEAR(q[d], deg(-160), 1e-9) << "controller at 0: window [−180°, 180°]";
  q[c] = deg(120);  // beyond 90°: the range is judged shifted by 180° (§8.1.1)
  q[d] = deg(200);
  wrap_angles_to_ranges(dm, ranges, q);
  EXPECT_EQ(q[d], deg(200)) << "within the flipped window [0°, 360°]: as solved";
  q[d] = deg(-170);
  wrap_angles_to_ranges(dm, ranges, q);
  EXPECT_EQ(q[d], deg(-170)) << "within half a turn of the range's middle: as solved, no step where the flip starts";
  q[d] = deg(200 + 720);
  wrap_angles_to_ranges(dm, ranges, q);
  EXPECT_NEAR(q[d], deg(200), 1e-9) << "wound up: into the flipped window";
  EXPECT_NEAR(report_window_centre(dm, *flipped, ranges[d], q), kPi, 1e-12);
}

}  // namespace
}  // namespace rameno::anatomy
