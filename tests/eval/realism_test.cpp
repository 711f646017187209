#include "rameno/eval/realism.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "support/test_humanoid.hpp"
#include "rameno/anatomy/defaults.hpp"
#include "rameno/math/angle.hpp"
#include "rameno/sim/simulate.hpp"

namespace rameno::eval {
namespace {

using math::deg_to_rad;
using math::rad_to_deg;

// A solution that is the simulator's truth itself (DOF columns and root placement of the truth).
ik::TrialSolution truth_solution(const model::Skeleton& s, const anatomy::DofModel& dm, const sim::GroundTruth& t) {
  ik::TrialSolution sol;
  sol.dof_count = dm.size();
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

struct Simulated {
  model::Skeleton s = testing::test_humanoid();
  anatomy::DofModel dm = anatomy::default_dof_model(s);
  sim::SimulatedTrial simulated;
  explicit Simulated(sim::Motion motion) {
    sim::SimulationOptions o;
    o.frames = 160;
    o.noise_sd_m = 0.0;
    o.artefact.scale = 0.0;
    o.heading_rad = deg_to_rad(-30);
    o.position = {0.3, 0.0, -0.4};
    simulated = sim::simulate(s, dm, sim::MotionSource::of(motion), o);
  }
};

TEST(Realism, TheSimulatorsOwnTruthScoresZero) {
  for (auto motion : {sim::Motion::abduction, sim::Motion::flexion, sim::Motion::external_rotation,
                      sim::Motion::internal_rotation}) {
    const Simulated fx(motion);
    const auto sol = truth_solution(fx.s, fx.dm, fx.simulated.truth);
    std::string why;
    const auto rep = evaluate_realism(fx.s, fx.dm, fx.simulated.markers, sol, &fx.simulated.truth, {}, &why);
    ASSERT_TRUE(rep) << why;
    const RealismSummary& r = rep->summary;
    ASSERT_EQ(r.frames, fx.simulated.truth.frame_count());
    ASSERT_EQ(r.truth_frames, r.frames);
    for (const Summary* e : {&r.scapula_protraction, &r.scapula_upward_rotation, &r.scapula_posterior_tilt,
                             &r.clavicle_elevation, &r.clavicle_retraction})
      EXPECT_LT(e->max, 1e-9);
    EXPECT_LT(r.ts_from_rhythm.max, 1e-10);
    EXPECT_LT(r.ai_from_rhythm.max, 1e-10);
    EXPECT_EQ(r.ai_spine_out_of_range, 0u);
    for (const auto* e : {&r.truth_scapula_protraction, &r.truth_scapula_upward_rotation, &r.truth_scapula_posterior_tilt,
                          &r.truth_clavicle_elevation, &r.truth_clavicle_retraction}) {
      ASSERT_TRUE(e->has_value());
      EXPECT_LT((*e)->max, 1e-9);
    }
    EXPECT_LT(r.truth_ts->max, 1e-10);
    EXPECT_LT(r.truth_ai->max, 1e-10);
    // The motion really moved the girdle (the zero is not that of a resting scapula).
    double range = 0.0;
    for (const auto& f : rep->frames)
      range = std::max(range, std::abs(f.solved.scapula.upward_rotation - rep->frames[0].solved.scapula.upward_rotation));
    EXPECT_GT(rad_to_deg(range), 5.0);
  }
}

TEST(Realism, GrowsMonotonicallyAsTheScapulaIsRotatedAway) {
  const Simulated fx(sim::Motion::abduction);
  const auto sol = truth_solution(fx.s, fx.dm, fx.simulated.truth);
  const auto ev = RealismEvaluator::make(fx.s);
  ASSERT_TRUE(ev);
  const model::JointId ac = fx.s.joint_id("r_acromioclavicular");
  const std::size_t f = fx.simulated.truth.frame_count() / 4;  // on the way up
  model::Pose pose(fx.s);
  model::KinematicsWorkspace fk(fx.s);
  const Eigen::Vector3d axes[] = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(),
                                  Eigen::Vector3d(1, -2, 0.5).normalized()};
  for (const auto& axis : axes) {
    double last_angle = -1.0, last_ts = -1.0, last_truth = -1.0;
    for (int k = 0; k <= 8; ++k) {
      fx.dm.to_pose(sol.q_of(f), pose);
      pose.root_rotation = sol.placement[f].rotation;
      pose.root_translation = sol.placement[f].translation;
      auto& r = pose.joint_rotations[static_cast<std::size_t>(ac.value)];
      r = (r * Eigen::AngleAxisd(deg_to_rad(2.5 * k), axis)).normalized();
      model::forward_kinematics(fx.s, pose, fk);
      const FrameRealism fr = ev->evaluate(fk, sol.frames[f].frame, &fx.simulated.truth.frames[f]);
      const auto& e = fr.rhythm_error;
      const double angle = std::hypot(e.scapula_protraction, e.scapula_upward_rotation, e.scapula_posterior_tilt);
      const auto& t = *fr.truth_error;
      const double truth = std::hypot(t.scapula_protraction, t.scapula_upward_rotation, t.scapula_posterior_tilt);
      if (k == 0) {
        EXPECT_LT(angle, 1e-9);
        EXPECT_LT(fr.ts_from_rhythm_m + fr.ai_from_rhythm_m, 1e-10);
      } else {
        EXPECT_GT(angle, last_angle) << "axis " << axis.transpose() << " step " << k;
        EXPECT_GT(fr.ts_from_rhythm_m + fr.ai_from_rhythm_m, last_ts) << "axis " << axis.transpose() << " step " << k;
        EXPECT_GT(truth, last_truth);
        // The clavicle did not move: its errors against the truth stay zero.
        EXPECT_LT(std::abs(t.clavicle_elevation) + std::abs(t.clavicle_retraction), 1e-9);
      }
      last_angle = angle;
      last_ts = fr.ts_from_rhythm_m + fr.ai_from_rhythm_m;
      last_truth = truth;
    }
    EXPECT_GT(rad_to_deg(last_angle), 15.0);  // 20° away: at least most of it shows in the angles
  }
}

// ISB coordinates (X forward, Y up, Z right) -> model space (+Y up, facing +Z, +X the left).
Eigen::Vector3d model_of(const Eigen::Vector3d& isb, const Eigen::Vector3d& origin) {
  return origin + Eigen::Vector3d(-isb.z(), isb.y(), isb.x());
}

// A shoulder whose landmarks are placed by hand: an upright thorax (its ISB axes are model Z, Y,
// −X), a scapula 30° internally rotated with its medial border vertical, a hanging humerus.
model::Skeleton hand_made_shoulder(bool thorax_on_ellipsoid = false) {
  model::SkeletonBuilder b;
  const Eigen::Vector3d ij(0, 1.45, 0.05);
  auto joint = [&](const char* name, const Eigen::Vector3d& c, const char* parent) {
    model::Joint j;
    j.name = name;
    j.center = c;
    if (parent) b.add_joint(j, std::string_view(parent));
    else b.add_joint(j);
  };
  auto site = [&](const char* name, const Eigen::Vector3d& isb, const char* on) {
    model::Site s;
    s.name = name;
    s.position = model_of(isb, ij);
    b.add_site(s, on);
  };
  joint("vt1", model_of({-0.08, -0.05, 0}, ij), nullptr);
  joint("r_sternoclavicular", model_of({0.0, 0.0, 0.02}, ij), "vt1");
  joint("r_acromioclavicular", model_of({-0.13, 0.02, 0.16}, ij), "r_sternoclavicular");
  joint("r_shoulder", model_of({-0.13, -0.02, 0.18}, ij), "r_acromioclavicular");
  if (thorax_on_ellipsoid) {
    // Every fitted point on the ellipsoid centre (−0.06, −0.2, 0), radii (0.10, 0.25, 0.15).
    auto x_on = [](double y, double z, double sign) {
      const double k = 1.0 - (y + 0.2) * (y + 0.2) / 0.0625 - z * z / 0.0225;
      return -0.06 + sign * 0.10 * std::sqrt(k);
    };
    site("incisura_jugularis", {0, 0, 0}, "vt1");  // x_on(0, 0, +1) = 0
    site("c7_spinous", {x_on(0, 0, -1), 0, 0}, "vt1");
    site("processus_xiphoideus", {x_on(-0.2, 0, 1), -0.2, 0}, "vt1");
    site("t8_spinous", {x_on(-0.2, 0, -1), -0.2, 0}, "vt1");
    site("vt1", {x_on(-0.03, 0, -1), -0.03, 0}, "vt1");
    site("r_sternoclavicular_site", {x_on(-0.01, 0.02, 1), -0.01, 0.02}, "r_sternoclavicular");
    site("r_trigonum_spinae", {x_on(-0.05, 0.07, -1), -0.05, 0.07}, "r_acromioclavicular");
    site("r_angulus_inferior", {x_on(-0.17, 0.09, -1), -0.17, 0.09}, "r_acromioclavicular");
    site("r_angulus_acromialis", {-0.10, 0.0, 0.19}, "r_acromioclavicular");
  } else {
    site("incisura_jugularis", {0, 0, 0}, "vt1");
    site("c7_spinous", {-0.15, 0, 0}, "vt1");
    site("processus_xiphoideus", {0, -0.2, 0}, "vt1");
    site("t8_spinous", {-0.15, -0.2, 0}, "vt1");
    const Eigen::Vector3d ts(-0.14, -0.04, 0.07);
    site("r_trigonum_spinae", ts, "r_acromioclavicular");
    site("r_angulus_inferior", ts + Eigen::Vector3d(0, -0.12, 0), "r_acromioclavicular");
    site("r_angulus_acromialis", ts + 0.12 * Eigen::Vector3d(std::sin(deg_to_rad(30)), 0, std::cos(deg_to_rad(30))),
         "r_acromioclavicular");
  }
  site("r_humerus_lateral_epicondyle", {-0.13, -0.30, 0.21}, "r_shoulder");
  site("r_humerus_medial_epicondyle", {-0.13, -0.30, 0.15}, "r_shoulder");
  return std::move(b).build();
}

TEST(Realism, AnglesOfAPosedShoulderMatchTheHandComputedOnes) {
  const model::Skeleton s = hand_made_shoulder();
  std::string why;
  const auto ev = RealismEvaluator::make(s, {}, &why);
  ASSERT_TRUE(ev) << why;
  model::Pose pose(s);
  model::KinematicsWorkspace fk(s);
  model::forward_kinematics(s, pose, fk);
  FrameRealism r = ev->evaluate(fk, 0);
  // At rest: scapula 30° internally rotated, medial border vertical (no upward rotation or tilt).
  EXPECT_NEAR(rad_to_deg(r.solved.scapula.internal_rotation), 30.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(r.solved.scapula.upward_rotation), 0.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(r.solved.scapula.posterior_tilt), 0.0, 1e-9);
  // Clavicle SC -> AC = (−0.13, 0.02, 0.14) in ISB axes: elevation asin(0.02/|d|), retraction
  // atan2(0.13, 0.14) (the lateral end 0.13 m behind the medial one over 0.14 m to the side).
  const double d = std::sqrt(0.13 * 0.13 + 0.02 * 0.02 + 0.14 * 0.14);
  EXPECT_NEAR(r.solved.clavicle.elevation, std::asin(0.02 / d), 1e-12);
  EXPECT_NEAR(r.solved.clavicle.retraction, std::atan2(0.13, 0.14), 1e-12);
  // The humerus hangs along the thorax's axis (epicondyles straight below GH).
  EXPECT_NEAR(r.humerothoracic.elevation, 0.0, 1e-12);
  // The rest posture is its own rhythm's reference: no error.
  EXPECT_LT(std::abs(r.rhythm_error.scapula_upward_rotation) + std::abs(r.rhythm_error.clavicle_elevation), 1e-12);
  // AI from the spine line (C7–T8 at 0.15 m behind IJ, in the mid-sagittal plane): AI is at
  // x = −0.14, z = 0.07, so sqrt(0.01² + 0.07²).
  EXPECT_NEAR(r.ai_spine_m, std::hypot(0.01, 0.07), 1e-12);

  // Upward rotation 20° about the scapula's own X axis (−20° in ISB Y–X–Z), then 10° of posterior
  // tilt about its own Z axis (TS → AA): angles (30°, 20°, 10°). The scapula's rest axes in model
  // space: X = (cos30, 0, −sin30) ISB, Z = (sin30, 0, cos30) ISB.
  const double c = std::cos(deg_to_rad(30)), sn = std::sin(deg_to_rad(30));
  const Eigen::Vector3d xs = model_of({c, 0, -sn}, Eigen::Vector3d::Zero());
  const Eigen::Vector3d zs = model_of({sn, 0, c}, Eigen::Vector3d::Zero());
  pose.joint_rotations[static_cast<std::size_t>(s.joint_id("r_acromioclavicular").value)] =
      Eigen::AngleAxisd(deg_to_rad(-20), xs) * Eigen::AngleAxisd(deg_to_rad(10), zs);
  model::forward_kinematics(s, pose, fk);
  r = ev->evaluate(fk, 1);
  EXPECT_NEAR(rad_to_deg(r.solved.scapula.internal_rotation), 30.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(r.solved.scapula.upward_rotation), 20.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(r.solved.scapula.posterior_tilt), 10.0, 1e-9);
  // The humerus went with the scapula, so the rhythm moved the reference a little; the error is
  // what is left of the 20° and 10°.
  EXPECT_GT(rad_to_deg(r.rhythm_error.scapula_upward_rotation), 10.0);

  // Humerus alone: 90° of abduction (about the thorax's forward axis, the arm to the right) and
  // 90° of flexion (forwards).
  pose = model::Pose(s);
  const auto gh = static_cast<std::size_t>(s.joint_id("r_shoulder").value);
  pose.joint_rotations[gh] = Eigen::AngleAxisd(deg_to_rad(-90), Eigen::Vector3d::UnitZ());
  model::forward_kinematics(s, pose, fk);
  r = ev->evaluate(fk, 2);
  EXPECT_NEAR(rad_to_deg(r.humerothoracic.elevation), 90.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(r.humerothoracic.plane_of_elevation), 0.0, 1e-9);
  pose.joint_rotations[gh] = Eigen::AngleAxisd(deg_to_rad(-90), Eigen::Vector3d::UnitX());
  model::forward_kinematics(s, pose, fk);
  r = ev->evaluate(fk, 3);
  EXPECT_NEAR(rad_to_deg(r.humerothoracic.elevation), 90.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(r.humerothoracic.plane_of_elevation), 90.0, 1e-9);
  // The scapula stayed while the humerus rose: the rhythm wants ~25° more upward rotation (Ludewig
  // 2009: 34.4° at 90° against ~10° at rest), so the error is clearly negative.
  EXPECT_LT(rad_to_deg(r.rhythm_error.scapula_upward_rotation), -15.0);
}

TEST(Realism, TheThoraxEllipsoidIsRecoveredFromPointsOnIt) {
  const model::Skeleton s = hand_made_shoulder(true);
  std::string why;
  const auto isb = anatomy::isb_shoulder_frames(s, &why);
  ASSERT_TRUE(isb) << why;
  const auto e = fit_thorax_ellipsoid(s, *isb, &why);
  ASSERT_TRUE(e) << why;
  EXPECT_NEAR(e->centre.x(), -0.06, 1e-9);
  EXPECT_NEAR(e->centre.y(), -0.2, 1e-9);
  EXPECT_NEAR(e->centre.z(), 0.0, 1e-12);
  EXPECT_NEAR(e->radii.x(), 0.10, 1e-9);
  EXPECT_NEAR(e->radii.y(), 0.25, 1e-9);
  EXPECT_NEAR(e->radii.z(), 0.15, 1e-9);
  EXPECT_LT(e->fit_rms_m, 1e-9);
  EXPECT_EQ(e->points.size(), 8u);
}

TEST(Realism, SignedDistanceFromAnEllipsoid) {
  ThoraxEllipsoid sphere;
  sphere.centre = {0.1, 0.2, 0.3};
  sphere.radii = {0.5, 0.5, 0.5};
  const Eigen::Vector3d dir = Eigen::Vector3d(1, 2, -2).normalized();
  EXPECT_NEAR(signed_distance(sphere, sphere.centre + 0.8 * dir), 0.3, 1e-12);
  EXPECT_NEAR(signed_distance(sphere, sphere.centre + 0.2 * dir), -0.3, 1e-12);
  ThoraxEllipsoid e;
  e.radii = {0.10, 0.25, 0.15};
  // On the axes the closest point is the vertex (outside), or the nearest vertex (inside, near it).
  EXPECT_NEAR(signed_distance(e, {0.13, 0, 0}), 0.03, 1e-12);
  EXPECT_NEAR(signed_distance(e, {0, -0.30, 0}), 0.05, 1e-12);
  EXPECT_NEAR(signed_distance(e, {0.09, 0, 0}), -0.01, 1e-9);
  // Off the axes: the closest point found must lie on the surface with the offset along its normal.
  const Eigen::Vector3d p(0.12, 0.2, 0.1);
  const double d = signed_distance(e, p);
  EXPECT_GT(d, 0.0);
  // Scan the surface: no point is closer than |d|, and one is as close (to the scan's resolution).
  double best = 1e9;
  for (int i = 0; i <= 400; ++i)
    for (int j = 0; j < 800; ++j) {
      const double th = math::kPi * i / 400.0, ph = math::kTwoPi * j / 800.0;
      const Eigen::Vector3d q(0.10 * std::sin(th) * std::cos(ph), 0.25 * std::cos(th), 0.15 * std::sin(th) * std::sin(ph));
      best = std::min(best, (q - p).norm());
    }
  EXPECT_LE(d, best + 1e-12);
  EXPECT_NEAR(d, best, 2e-4);
}

TEST(Realism, TheDefaultShouldersThoraxIsAPlausibleEllipsoid) {
  const model::Skeleton s = testing::test_humanoid();
  const auto isb = anatomy::isb_shoulder_frames(s);
  ASSERT_TRUE(isb);
  std::string why;
  const auto e = fit_thorax_ellipsoid(s, *isb, &why);
  ASSERT_TRUE(e) << why;
  // An adult thorax: half-depth, half-height and half-width of 8 to 30 cm; the landmarks within a
  // centimetre of the surface; the centre behind the sternum and below the jugular notch.
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(e->radii[i], 0.08) << i;
    EXPECT_LT(e->radii[i], 0.30) << i;
  }
  EXPECT_LT(e->fit_rms_m, 0.015);
  EXPECT_LT(e->centre.x(), 0.0);
  EXPECT_LT(e->centre.y(), 0.0);
}

}  // namespace
}  // namespace rameno::eval
