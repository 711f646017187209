#include "rameno/anatomy/dof_angles.hpp"
#include "rameno/ik/motion.hpp"
#include "rameno/model/animation.hpp"
#include "rameno/report/export.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <random>

#include "support/synthetic_solve.hpp"
#include "rameno/math/rotation.hpp"
#include "rameno/math/slerp.hpp"

namespace rameno::report {
namespace {

using namespace rameno::io;     // the formats under test
using namespace rameno::model;  // Motion and its curves
using anatomy::dof_angles_from_motion;
using ik::motion_from_solution;

constexpr double kDeg = std::numbers::pi / 180.0;

const testing::SyntheticSolve& solve() {
  static const testing::SyntheticSolve s;
  return s;
}

TEST(MotionFromSolution, EachFrameIsThePoseOfTheSolution) {
  const auto& sy = solve();
  const model::Motion m = motion_from_solve(sy.record());
  ASSERT_EQ(m.frame_count(), sy.solution.frames.size());
  ASSERT_EQ(m.joint_count, sy.skeleton.joint_count());
  model::Pose from_q(sy.skeleton), from_motion(sy.skeleton);
  model::KinematicsWorkspace a(sy.skeleton), b(sy.skeleton);
  for (std::size_t f = 0; f < m.frame_count(); ++f) {
    EXPECT_EQ(m.frame_numbers[f], sy.solution.frames[f].frame);
    EXPECT_DOUBLE_EQ(m.times[f], sy.solution.frames[f].time);
    sy.dofs.to_pose(sy.solution.q_of(f), from_q);
    from_q.root_translation = sy.solution.placement[f].translation;
    from_q.root_rotation = sy.solution.placement[f].rotation;
    m.pose(f, from_motion);
    model::forward_kinematics(sy.skeleton, from_q, a);
    model::forward_kinematics(sy.skeleton, from_motion, b);
    for (std::size_t i = 0; i < a.site_position.size(); ++i) EXPECT_LT((a.site_position[i] - b.site_position[i]).norm(), 1e-12);
    // The measured markers ride along, in plan order.
    for (std::size_t k = 0; k < m.marker_count(); ++k)
      EXPECT_EQ(m.marker(f, k), sy.trial.at(f, sy.plan.markers[k].marker));
  }
  // Sign-continuous curves.
  for (std::size_t j = 0; j < m.joint_count; ++j) {
    const auto c = m.joint_curve(model::JointId{static_cast<std::int32_t>(j)});
    for (std::size_t f = 1; f < c.size(); ++f) EXPECT_GE(c[f].coeffs().dot(c[f - 1].coeffs()), 0.0);
  }
}

// A one-joint motion with a known rotation curve, for the smoothing tests.
model::Motion curve_motion(std::size_t n, double rate, const std::function<Eigen::Quaterniond(double)>& q) {
  model::Motion m(n, 1, rate);
  for (std::size_t f = 0; f < n; ++f) {
    m.joint_rotations[f] = q(m.times[f]);
    m.root_translation[f] = Eigen::Vector3d(0.1 * m.times[f], 0.0, 0.0);
  }
  return m;
}

TEST(SmoothMotion, PassesSlowMotionAndRemovesFastNoise) {
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, 1.0, -0.2).normalized();
  const auto slow = [&](double t) { return Eigen::Quaterniond(Eigen::AngleAxisd(0.8 * std::sin(2 * std::numbers::pi * 0.5 * t), axis)); };
  // 0.5 Hz through a 6 Hz zero-lag 4th-order low-pass: gain 1 / (1 + (0.5/6)^4) ≈ 1 − 5e-5.
  model::Motion m = curve_motion(400, 200.0, slow);
  const model::Motion original = m;
  const SmoothingReport rep = smooth_motion(m, 6.0);
  EXPECT_TRUE(rep.applied);
  EXPECT_DOUBLE_EQ(rep.rate_hz, 200.0);
  for (std::size_t f = 0; f < m.frame_count(); ++f)
    EXPECT_LT(math::angle_between(m.joint_rotations[f], original.joint_rotations[f]), 0.8 * 2e-4) << f;
  // A straight root path (odd-reflection padding keeps a line a line).
  for (std::size_t f = 0; f < m.frame_count(); ++f) EXPECT_LT((m.root_translation[f] - original.root_translation[f]).norm(), 1e-9);

  // 40 Hz wobble of 2° on top: attenuated by 1 / (1 + (40/6)^4) ≈ 5e-4 → under 0.01°.
  std::mt19937 rng(7);
  model::Motion noisy = curve_motion(400, 200.0, [&](double t) {
    return Eigen::Quaterniond(Eigen::AngleAxisd(2 * kDeg * std::sin(2 * std::numbers::pi * 40 * t), Eigen::Vector3d::UnitX())) * slow(t);
  });
  // Random signs in the input: the same rotations, so the same result.
  for (std::size_t f = 0; f < noisy.frame_count(); ++f)
    if (rng() % 2) noisy.joint_rotations[f].coeffs() *= -1.0;
  smooth_motion(noisy, 6.0);
  // Odd reflection keeps the end samples as they are (filtfilt's usual padding), so the noise of the
  // last frame (1.9° there) fades out over about two periods of the cut-off: compare the middle.
  double worst = 0.0;
  for (std::size_t f = 70; f + 70 < noisy.frame_count(); ++f)
    worst = std::max(worst, math::angle_between(noisy.joint_rotations[f], original.joint_rotations[f]));
  EXPECT_LT(worst, 0.02 * kDeg);
  for (std::size_t f = 0; f < noisy.frame_count(); ++f) EXPECT_NEAR(noisy.joint_rotations[f].norm(), 1.0, 1e-12);
}

TEST(SmoothMotion, RefusesUnevenFramesAndCutOffsAboveNyquist) {
  model::Motion m = curve_motion(50, 20.0, [](double) { return Eigen::Quaterniond::Identity(); });
  EXPECT_THROW(smooth_motion(m, 10.0), std::invalid_argument);  // Nyquist of 20 Hz frames
  EXPECT_THROW(smooth_motion(m, 0.0), std::invalid_argument);
  EXPECT_NO_THROW(smooth_motion(m, 6.0));
  m.times[10] += 0.02;  // 40 % of a step off
  EXPECT_THROW(smooth_motion(m, 6.0), std::invalid_argument);
  model::Motion tiny = curve_motion(3, 20.0, [](double) { return Eigen::Quaterniond::Identity(); });
  EXPECT_FALSE(smooth_motion(tiny, 6.0).applied);
}

TEST(DofAnglesFromMotion, RecoversTheAnglesOfAnUnsmoothedMotion) {
  const auto& sy = solve();
  const model::Motion m = motion_from_solution(sy.skeleton, sy.dofs, sy.solution);
  const std::size_t nd = sy.dofs.size();
  // From the solution itself nothing moves.
  const std::vector<double> same = dof_angles_from_motion(sy.skeleton, sy.dofs, m, sy.solution.q);
  for (std::size_t i = 0; i < same.size(); ++i) EXPECT_NEAR(same[i], sy.solution.q[i], 1e-12);
  // From 0.05 rad away on every DOF: every joint rotation is reproduced exactly, and the angles
  // are the solution's wherever the joint is not near gimbal lock (there a whole family of angle
  // triples gives nearly the same rotation, and another exact one may be found).
  std::vector<double> start = sy.solution.q;
  for (double& v : start) v += 0.05;
  const std::vector<double> q = dof_angles_from_motion(sy.skeleton, sy.dofs, m, start);
  ASSERT_EQ(q.size(), sy.solution.q.size());
  std::size_t compared = 0;
  for (std::size_t f = 0; f < m.frame_count(); ++f) {
    const std::span<const double> qf(q.data() + f * nd, nd);
    for (std::size_t j = 0; j < sy.skeleton.joint_count(); ++j) {
      const model::JointId id{static_cast<std::int32_t>(j)};
      EXPECT_LT(math::angle_between(sy.dofs.joint_rotation(id, qf), m.rotation(f, id)), 1e-9);
      const auto& jd = sy.dofs.joint(id);
      if (jd.count != 3) continue;
      const double middle = sy.solution.q[f * nd + static_cast<std::size_t>(jd.first + 1)];
      if (std::numbers::pi / 2 - std::abs(std::remainder(middle, std::numbers::pi)) < 20 * kDeg) continue;
      ++compared;
      for (int k = 0; k < 3; ++k) {
        const std::size_t i = f * nd + static_cast<std::size_t>(jd.first + k);
        EXPECT_NEAR(q[i], sy.solution.q[i], 1e-9) << sy.skeleton.joints()[j].name << " frame " << f;
      }
    }
  }
  EXPECT_GT(compared, 1000u);
}

TEST(MakeKeyframes, KeysSpanTheCycleAndReproduceEveryFrameWithinTheThresholds) {
  const auto& sy = solve();
  const model::Motion m = motion_from_solve(sy.record());
  KeyReduction red;
  red.position_m = 0.001;
  red.rotation_rad = 0.5 * kDeg;
  const Keyframes k = make_keyframes(sy.skeleton, m, red);
  EXPECT_DOUBLE_EQ(k.cycle_interval_s, m.duration());
  ASSERT_FALSE(k.rotations.empty());
  EXPECT_EQ(k.rotations.front().joint, sy.skeleton.root());
  EXPECT_LT(k.rotation_stats.keys, k.rotation_stats.samples);
  const model::JointId root = sy.skeleton.root();
  const Eigen::Vector3d c = sy.skeleton.joint(root).center;
  const auto fraction = [&](std::size_t f) { return (m.times[f] - m.times.front()) / m.duration(); };
  for (const auto& rk : k.rotations) {
    ASSERT_EQ(rk.keys.size(), rk.values.size());
    EXPECT_EQ(rk.keys.front(), 0.0);
    EXPECT_EQ(rk.keys.back(), 1.0);
    // Interpolate like an OrientationInterpolator and compare with every frame.
    for (std::size_t f = 0; f < m.frame_count(); ++f) {
      const double u = fraction(f);
      std::size_t i = 0;
      while (i + 2 < rk.keys.size() && rk.keys[i + 1] < u) ++i;
      const double s = (u - rk.keys[i]) / (rk.keys[i + 1] - rk.keys[i]);
      const Eigen::Quaterniond got = math::slerp(rk.values[i], rk.values[i + 1], std::clamp(s, 0.0, 1.0));
      const Eigen::Quaterniond want = rk.joint == root ? Eigen::Quaterniond(m.root_rotation[f] * m.rotation(f, root))
                                                       : m.rotation(f, rk.joint);
      EXPECT_LE(math::angle_between(got, want), 0.5 * kDeg + 1e-12) << sy.skeleton.joint(rk.joint).name << " frame " << f;
    }
  }
  // The root path is the root joint's translation field: t = T + P c − c.
  const auto& rt = k.root_translation;
  EXPECT_LT((rt.values.front() - (m.root_translation.front() + m.root_rotation.front() * c - c)).norm(), 1e-12);
  // Markers (no gaps in this trial): every frame within 1 mm of the lerp between kept keys.
  ASSERT_EQ(k.markers.size(), testing::SyntheticSolve::kMarkers.size());
  for (std::size_t mk = 0; mk < k.markers.size(); ++mk) {
    const auto& [name, pk] = k.markers[mk];
    EXPECT_EQ(name, m.marker_names[mk]);
    for (std::size_t f = 0; f < m.frame_count(); ++f) {
      const double u = fraction(f);
      std::size_t i = 0;
      while (i + 2 < pk.keys.size() && pk.keys[i + 1] < u) ++i;
      const double s = std::clamp((u - pk.keys[i]) / (pk.keys[i + 1] - pk.keys[i]), 0.0, 1.0);
      EXPECT_LE((pk.values[i] + s * (pk.values[i + 1] - pk.values[i]) - m.marker(f, mk)).norm(), 0.001 + 1e-12);
    }
  }
}

}  // namespace
}  // namespace rameno::report
