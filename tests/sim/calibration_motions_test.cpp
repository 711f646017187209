// The simulator's calibration motions (sim/arm_motion.hpp): STATIC stays near the anatomical
// position, CIRCUMDUCTION circles the humerus over a range of planes with the elbow still, ELBOWFLEX
// flexes the elbow with the arm still.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "rameno/math/angle.hpp"
#include "rameno/sim/arm_motion.hpp"

namespace rameno::sim {
namespace {

using math::rad_to_deg;

TEST(CalibrationMotions, CodesRoundTrip) {
  for (Motion m : {Motion::static_pose, Motion::circumduction, Motion::elbow_flexion}) EXPECT_EQ(parse_motion(motion_code(m)), m);
  EXPECT_EQ(parse_motion("elbowflex"), Motion::elbow_flexion);
  EXPECT_EQ(parse_motion("static"), Motion::static_pose);
  EXPECT_EQ(parse_motion("Circumduction"), Motion::circumduction);
}

TEST(CalibrationMotions, StaticStaysInTheAnatomicalPositionWithASmallSway) {
  double max_elev = 0.0, max_trunk = 0.0;
  bool moves = false;
  for (int i = 0; i <= 1000; ++i) {
    const ArmPosture a = builtin_arm_motion(Motion::static_pose, i / 1000.0);
    max_elev = std::max(max_elev, a.elevation);
    max_trunk = std::max({max_trunk, std::abs(a.trunk_flexion), std::abs(a.trunk_lateral_bending)});
    EXPECT_EQ(a.elbow_flexion, 0.0);
    EXPECT_GE(a.elevation, 0.0);
    moves = moves || a.elevation > 1e-3;
  }
  EXPECT_TRUE(moves);  // a sway, not a frozen pose: the static frames are not all alike
  EXPECT_LE(rad_to_deg(max_elev), 2.0 + 1e-9);
  EXPECT_LE(rad_to_deg(max_trunk), 0.5 + 1e-9);
}

TEST(CalibrationMotions, CircumductionCirclesInSeveralPlanesWithTheElbowStill) {
  const int n = 1400;
  double min_plane = 1e9, max_plane = -1e9, max_elev = 0.0, max_step = 0.0;
  ArmPosture prev = builtin_arm_motion(Motion::circumduction, 0.0);
  EXPECT_NEAR(prev.elevation, 0.0, 1e-12);
  EXPECT_NEAR(builtin_arm_motion(Motion::circumduction, 1.0).elevation, 0.0, 1e-12);
  int elevation_turns = 0;
  double last_sign = 0.0;
  for (int i = 1; i <= n; ++i) {
    const ArmPosture a = builtin_arm_motion(Motion::circumduction, static_cast<double>(i) / n);
    EXPECT_NEAR(rad_to_deg(a.elbow_flexion), 15.0, 1e-9);
    EXPECT_EQ(a.pronation, 0.0);
    if (a.elevation > math::deg_to_rad(10.0)) {
      min_plane = std::min(min_plane, a.plane_of_elevation);
      max_plane = std::max(max_plane, a.plane_of_elevation);
    }
    max_elev = std::max(max_elev, a.elevation);
    max_step = std::max({max_step, std::abs(a.elevation - prev.elevation), std::abs(a.plane_of_elevation - prev.plane_of_elevation)});
    const double d = a.elevation - prev.elevation;
    if (std::abs(d) > 1e-6) {
      if (last_sign != 0.0 && (d > 0) != (last_sign > 0)) ++elevation_turns;
      last_sign = d;
    }
    prev = a;
  }
  // Four circles: the elevation rises and falls at least four times; the planes span the frontal
  // to beyond the sagittal plane; the arm stays below 70° (no acromion slide to speak of).
  EXPECT_GE(elevation_turns, 7);
  EXPECT_LT(rad_to_deg(min_plane), 0.0);
  EXPECT_GT(rad_to_deg(max_plane), 90.0);
  EXPECT_LE(rad_to_deg(max_elev), 70.0 + 1e-9);
  EXPECT_GT(rad_to_deg(max_elev), 60.0);
  EXPECT_LT(rad_to_deg(max_step), 1.5);  // smooth at 200 Hz
}

TEST(CalibrationMotions, ElbowFlexionFlexesTheElbowTwiceWithTheArmStill) {
  const int n = 1400;
  double lo = 1e9, hi = -1e9, max_pro = 0.0, max_step = 0.0;
  ArmPosture prev = builtin_arm_motion(Motion::elbow_flexion, 0.0);
  EXPECT_NEAR(rad_to_deg(prev.elbow_flexion), 10.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(builtin_arm_motion(Motion::elbow_flexion, 1.0).elbow_flexion), 10.0, 1e-9);
  int peaks = 0;
  for (int i = 1; i <= n; ++i) {
    const ArmPosture a = builtin_arm_motion(Motion::elbow_flexion, static_cast<double>(i) / n);
    EXPECT_EQ(a.elevation, 0.0);
    EXPECT_EQ(a.twist, 0.0);
    EXPECT_EQ(a.wrist_flexion, 0.0);
    lo = std::min(lo, a.elbow_flexion);
    hi = std::max(hi, a.elbow_flexion);
    max_pro = std::max(max_pro, a.pronation);
    max_step = std::max(max_step, std::abs(a.elbow_flexion - prev.elbow_flexion));
    if (rad_to_deg(a.elbow_flexion) > 129.99 && rad_to_deg(prev.elbow_flexion) <= 129.99) ++peaks;
    prev = a;
  }
  EXPECT_NEAR(rad_to_deg(lo), 10.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(hi), 130.0, 1e-6);
  EXPECT_NEAR(rad_to_deg(max_pro), 30.0, 1e-6);
  EXPECT_EQ(peaks, 2);
  EXPECT_LT(rad_to_deg(max_step), 1.5);  // smooth at 200 Hz
}

}  // namespace
}  // namespace rameno::sim
