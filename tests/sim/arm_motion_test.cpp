#include "rameno/sim/arm_motion.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "rameno/math/angle.hpp"

namespace rameno::sim {
namespace {

using math::deg_to_rad;
using math::rad_to_deg;

constexpr Motion kAll[] = {Motion::abduction, Motion::flexion, Motion::external_rotation, Motion::internal_rotation,
                           Motion::scaption};

TEST(ArmMotion, CodesRoundTrip) {
  for (Motion m : kAll) EXPECT_EQ(parse_motion(motion_code(m)), m);
  EXPECT_EQ(parse_motion("abd"), Motion::abduction);
  EXPECT_FALSE(parse_motion("ABDX").has_value());
  EXPECT_FALSE(parse_motion("").has_value());
}

TEST(ArmMotion, EveryMotionStartsAndEndsAtRestAndMovesSmoothly) {
  const int n = 1400;
  for (Motion m : kAll) {
    EXPECT_NEAR(builtin_arm_motion(m, 0.0).elevation, 0.0, 1e-12) << motion_code(m);
    EXPECT_NEAR(builtin_arm_motion(m, 1.0).elevation, 0.0, 1e-12) << motion_code(m);
    EXPECT_NEAR(builtin_arm_motion(m, 1.0).twist, 0.0, 1e-12) << motion_code(m);
    double max_step = 0.0, max_accel = 0.0, max_elev = 0.0;
    ArmPosture prev = builtin_arm_motion(m, 0.0), prev2 = prev;
    for (int i = 1; i <= n; ++i) {
      const ArmPosture a = builtin_arm_motion(m, static_cast<double>(i) / n);
      // Elevation and twist per frame: a 7 s motion at 200 Hz moves well under 1° a frame.
      max_step = std::max({max_step, std::abs(a.elevation - prev.elevation), std::abs(a.twist - prev.twist)});
      if (i >= 2)
        max_accel = std::max(max_accel, std::abs(a.elevation - 2 * prev.elevation + prev2.elevation));
      max_elev = std::max(max_elev, a.elevation);
      prev2 = prev;
      prev = a;
    }
    EXPECT_LT(rad_to_deg(max_step), 1.0) << motion_code(m);
    // Continuous velocity: the change of the per-frame step is tiny (a kink would show as a step).
    EXPECT_LT(rad_to_deg(max_accel), 0.01) << motion_code(m);
    EXPECT_GT(rad_to_deg(max_elev), 139.0) << motion_code(m);
  }
}

TEST(ArmMotion, AbductionAndFlexionReachFullElevationInTheirPlanes) {
  const ArmPosture abd = builtin_arm_motion(Motion::abduction, 0.5);
  EXPECT_NEAR(rad_to_deg(abd.elevation), 165.0, 1e-9);
  EXPECT_NEAR(abd.plane_of_elevation, 0.0, 1e-12);
  EXPECT_LT(abd.twist, 0.0);  // external rotation to clear the acromion
  const ArmPosture flx = builtin_arm_motion(Motion::flexion, 0.5);
  EXPECT_NEAR(rad_to_deg(flx.elevation), 165.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(flx.plane_of_elevation), 90.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(builtin_arm_motion(Motion::scaption, 0.5).plane_of_elevation), 40.0, 1e-9);
  // The elbow and wrist move a little.
  EXPECT_GT(abd.elbow_flexion, builtin_arm_motion(Motion::abduction, 0.0).elbow_flexion);
  EXPECT_LT(rad_to_deg(abd.elbow_flexion), 30.0);
}

TEST(ArmMotion, RotationsPassThroughExtensionAndAdductionTurningOppositeWays) {
  for (Motion m : {Motion::external_rotation, Motion::internal_rotation}) {
    bool extension = false, adduction = false, high = false;
    double min_twist = 0.0, max_twist = 0.0;
    for (int i = 0; i <= 1000; ++i) {
      const ArmPosture a = builtin_arm_motion(m, i / 1000.0);
      const double plane = rad_to_deg(a.plane_of_elevation), elev = rad_to_deg(a.elevation);
      extension = extension || (plane < -80 && elev > 45);
      adduction = adduction || (plane > 125 && elev > 70);
      high = high || elev > 135;
      min_twist = std::min(min_twist, rad_to_deg(a.twist));
      max_twist = std::max(max_twist, rad_to_deg(a.twist));
    }
    EXPECT_TRUE(extension && adduction && high) << motion_code(m);
    if (m == Motion::external_rotation) {
      EXPECT_LT(min_twist, -60.0);
      EXPECT_GT(max_twist, -1.0);
    } else {
      EXPECT_GT(max_twist, 60.0);
      EXPECT_LT(min_twist, 1.0);
    }
  }
  // The two circuits go round in opposite directions: the plane rises in EX and falls in IN.
  EXPECT_LT(builtin_arm_motion(Motion::external_rotation, 0.3).plane_of_elevation,
            builtin_arm_motion(Motion::external_rotation, 0.7).plane_of_elevation);
  EXPECT_GT(builtin_arm_motion(Motion::internal_rotation, 0.3).plane_of_elevation,
            builtin_arm_motion(Motion::internal_rotation, 0.7).plane_of_elevation);
}

TEST(MotionCurves, InterpolatesLinearlyAndHoldsTheEnds) {
  MotionCurves c;
  ArmPosture a, b;
  a.elevation = 0.2;
  b.elevation = 1.0;
  b.trunk_flexion = 0.1;
  c.time_s = {1.0, 3.0};
  c.postures = {a, b};
  EXPECT_NEAR(c.at(2.0).elevation, 0.6, 1e-12);
  EXPECT_NEAR(c.at(2.5).trunk_flexion, 0.075, 1e-12);
  EXPECT_NEAR(c.at(0.0).elevation, 0.2, 1e-12);
  EXPECT_NEAR(c.at(9.0).elevation, 1.0, 1e-12);
  MotionCurves bad;
  EXPECT_THROW((void)bad.at(0.0), std::invalid_argument);
  EXPECT_FALSE(c.invalid_reason().has_value());
  EXPECT_TRUE(bad.invalid_reason().has_value());
  c.time_s = {1.0, 1.0};
  EXPECT_TRUE(c.invalid_reason().has_value());
  c.time_s = {1.0, std::nan("")};
  EXPECT_TRUE(c.invalid_reason().has_value());
}

}  // namespace
}  // namespace rameno::sim
