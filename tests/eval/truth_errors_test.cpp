#include "rameno/eval/truth_errors.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "support/test_humanoid.hpp"
#include "rameno/anatomy/defaults.hpp"
#include "rameno/math/angle.hpp"
#include "rameno/sim/simulate.hpp"

namespace rameno::eval {
namespace {

using math::deg_to_rad;
using math::rad_to_deg;

struct Fixture {
  model::Skeleton s = testing::test_humanoid();
  anatomy::DofModel dm = anatomy::default_dof_model(s);
  sim::SimulatedTrial simulated;

  Fixture() {
    sim::SimulationOptions o;
    o.frames = 120;
    o.noise_sd_m = 0.0;
    o.artefact.scale = 0.0;
    o.heading_rad = deg_to_rad(25);
    o.position = {0.2, 0.0, 0.5};
    simulated = sim::simulate(s, dm, sim::MotionSource::of(sim::Motion::flexion), o);
  }

  // A "solution" that is the truth itself: q from the truth's DOF columns, placement from its root.
  ik::TrialSolution exact() const {
    ik::TrialSolution sol;
    sol.dof_count = dm.size();
    const auto& t = simulated.truth;
    for (std::size_t f = 0; f < t.frame_count(); ++f) {
      ik::FrameResult fr;
      fr.frame = t.frame_numbers[f];
      sol.frames.push_back(fr);
      std::vector<double> q(dm.size(), 0.0);
      for (std::size_t c = 0; c < t.dof_labels.size(); ++c) {
        const auto dot = t.dof_labels[c].find('.');
        q[static_cast<std::size_t>(dm.find(s, t.dof_labels[c].substr(0, dot), t.dof_labels[c].substr(dot + 1))->value)] =
            t.dof_angle(f, c);
      }
      sol.q.insert(sol.q.end(), q.begin(), q.end());
      sol.placement.push_back(mocap::RigidTransform{t.frames[f].root_rotation, t.frames[f].root_translation});
    }
    return sol;
  }
  std::size_t dof(const char* joint, const char* axis) const { return static_cast<std::size_t>(dm.find(s, joint, axis)->value); }
};

TEST(TruthErrors, TheTruthItselfHasNoError) {
  const Fixture fx;
  const TruthErrors e = compare_with_truth(fx.s, fx.dm, fx.simulated.markers, fx.exact(), fx.simulated.truth);
  EXPECT_EQ(e.frames, fx.simulated.truth.frame_count());
  ASSERT_TRUE(e.humerothoracic && e.ts && e.ai && e.gh_centre && e.scapula_orientation);
  EXPECT_LT(e.humerothoracic->max, 1e-9);
  EXPECT_LT(e.scapula_orientation->max, 1e-9);
  EXPECT_LT(e.clavicle_orientation->max, 1e-9);
  for (const auto& j : e.joints) {
    ASSERT_TRUE(j.has_value());
    EXPECT_LT(j->max, 1e-9);
  }
  EXPECT_LT(e.ts->max, 1e-12);
  EXPECT_LT(e.ai->max, 1e-12);
  EXPECT_LT(e.root_position.max, 1e-12);
  ASSERT_EQ(e.dofs.size(), 9u);  // SC, AC, GH x 3
  for (const auto& d : e.dofs) EXPECT_LT(d.error.max, 1e-9) << d.label;
}

TEST(TruthErrors, AWrongGlenohumeralAngleShowsInGhAndHumerothoracicOnly) {
  const Fixture fx;
  ik::TrialSolution sol = fx.exact();
  const std::size_t d = fx.dof("r_shoulder", "y");
  for (std::size_t f = 0; f < sol.frames.size(); ++f) sol.q[f * sol.dof_count + d] += deg_to_rad(5);
  const TruthErrors e = compare_with_truth(fx.s, fx.dm, fx.simulated.markers, sol, fx.simulated.truth);
  // A GH DOF off by 5° (any of them: the error is a conjugate of that rotation): a 5° joint error, and the humerus relative to the thorax
  // off by the same 5°; the scapula untouched.
  EXPECT_NEAR(rad_to_deg(e.joints[2]->rms), 5.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(e.humerothoracic->rms), 5.0, 1e-9);
  EXPECT_LT(e.joints[0]->max + e.joints[1]->max, 1e-9);
  EXPECT_LT(e.ts->max, 1e-12);
  for (const auto& de : e.dofs) {
    if (de.label == "r_shoulder.y") {
      EXPECT_NEAR(rad_to_deg(de.error.rms), 5.0, 1e-6);
    } else {
      EXPECT_LT(de.error.max, 1e-6) << de.label;
    }
  }
}

TEST(TruthErrors, AWrongScapulaMovesTsAndAiByTheGeometry) {
  const Fixture fx;
  ik::TrialSolution sol = fx.exact();
  // AC's innermost DOF (default model: about model x at the AC centre) off by 4° in frame 0 only.
  const std::size_t d = fx.dof("r_acromioclavicular", "x");
  sol.q[d] += deg_to_rad(4);
  sol.frames.resize(1);
  sol.q.resize(sol.dof_count);
  sol.placement.resize(1);
  const TruthErrors e = compare_with_truth(fx.s, fx.dm, fx.simulated.markers, sol, fx.simulated.truth);
  ASSERT_EQ(e.frames, 1u);
  // Frame 0 is the rest pose (placed): TS rotates about the AC x axis, the error is the chord
  // 2 r sin(2°) with r the distance of TS from that axis.
  const Eigen::Vector3d v = fx.s.site(fx.s.site_id("r_trigonum_spinae")).position - fx.s.joint(fx.s.joint_id("r_acromioclavicular")).center;
  const Eigen::Vector3d axis = fx.dm.dof(anatomy::DofIndex{static_cast<std::int32_t>(d)}).axis;
  const double r = (v - v.dot(axis) * axis).norm();
  EXPECT_NEAR(e.ts->rms, 2 * r * std::sin(deg_to_rad(2)), 1e-9);
  EXPECT_GT(e.ai->rms, 0.002);
  EXPECT_NEAR(rad_to_deg(e.joints[1]->rms), 4.0, 1e-9);
  EXPECT_GT(rad_to_deg(e.scapula_orientation->rms), 3.9);
}

TEST(TruthErrors, FramesAreMatchedByNumberAndLabAxesAreHonoured) {
  const Fixture fx;
  ik::TrialSolution sol = fx.exact();
  sol.frames[3].frame = 100000;  // not in the truth: skipped
  // The same physical truth declared in other lab axes: its model-space values differ, the comparison not.
  sim::GroundTruth other = fx.simulated.truth;
  std::string why;
  other.lab_axes = *mocap::LabAxes::parse("y,z,x", &why);
  const Eigen::Matrix3d m = other.lab_axes.lab_to_model() * fx.simulated.truth.lab_axes.lab_to_model().transpose();
  for (auto& tf : other.frames) {
    tf.root_translation = m * tf.root_translation;
    tf.root_rotation = Eigen::Quaterniond(m * tf.root_rotation.toRotationMatrix());
    for (auto& p : tf.points) p = m * p;
  }
  const TruthErrors e = compare_with_truth(fx.s, fx.dm, fx.simulated.markers, sol, other);
  EXPECT_EQ(e.frames, fx.simulated.truth.frame_count() - 1);
  EXPECT_LT(e.ts->max, 1e-12);
  EXPECT_LT(e.root_rotation.max, 1e-9);
  EXPECT_LT(e.root_position.max, 1e-12);
}

TEST(TruthErrors, AModelWithoutLandmarksReportsWhatItCan) {
  const Fixture fx;
  model::SkeletonBuilder b;
  for (const auto& j : fx.s.joints()) {
    if (j.parent) b.add_joint(j, std::string_view(fx.s.joint(*j.parent).name));
    else b.add_joint(j);
  }
  const model::Skeleton bare = std::move(b).build();  // joints only: no Sites
  const anatomy::DofModel dm = anatomy::default_dof_model(bare);
  ik::TrialSolution sol = fx.exact();
  const TruthErrors e = compare_with_truth(bare, dm, fx.simulated.markers, sol, fx.simulated.truth);
  EXPECT_FALSE(e.humerothoracic.has_value());
  EXPECT_FALSE(e.ts.has_value());
  ASSERT_TRUE(e.joints[2].has_value());
  EXPECT_LT(e.joints[2]->max, 1e-9);
  ASSERT_TRUE(e.gh_centre.has_value());
  EXPECT_LT(e.gh_centre->max, 1e-12);
}

}  // namespace
}  // namespace rameno::eval
