#include "rameno/sim/simulate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "support/test_humanoid.hpp"
#include "rameno/anatomy/defaults.hpp"
#include "rameno/anatomy/isb_frames.hpp"
#include "rameno/math/angle.hpp"
#include "rameno/math/rotation.hpp"
#include "rameno/model/pose.hpp"

namespace rameno::sim {
namespace {

using math::deg_to_rad;
using math::rad_to_deg;

struct Fixture {
  model::Skeleton s = testing::test_humanoid();
  anatomy::DofModel dm = anatomy::default_dof_model(s);
  anatomy::IsbShoulderFrames isb = *anatomy::isb_shoulder_frames(s);

  SimulationOptions clean(std::size_t frames = 400) const {
    SimulationOptions o;
    o.frames = frames;
    o.noise_sd_m = 0.0;
    o.artefact.scale = 0.0;
    return o;
  }
  SimulatedTrial run(Motion m, const SimulationOptions& o) const { return simulate(s, dm, MotionSource::of(m), o); }

  // The posture the truth's DOF angles describe, by forward kinematics.
  void pose_from_truth(const GroundTruth& t, std::size_t f, model::KinematicsWorkspace& ws) const {
    std::vector<double> q(dm.size(), 0.0);
    for (std::size_t c = 0; c < t.dof_labels.size(); ++c) {
      const auto dot = t.dof_labels[c].find('.');
      const auto d = dm.find(s, t.dof_labels[c].substr(0, dot), t.dof_labels[c].substr(dot + 1));
      q[static_cast<std::size_t>(d->value)] = t.dof_angle(f, c);
    }
    model::Pose pose(s);
    dm.to_pose(q, pose);
    pose.root_translation = t.frames[f].root_translation;
    pose.root_rotation = t.frames[f].root_rotation;
    model::forward_kinematics(s, pose, ws);
  }
};

TEST(Simulate, CleanMarkersAreTheSitesOfTheTruePosture) {
  const Fixture fx;
  SimulationOptions o = fx.clean();
  o.heading_rad = deg_to_rad(30);
  o.position = {0.4, 0.0, -0.7};
  for (Motion m : {Motion::abduction, Motion::external_rotation}) {
    const SimulatedTrial r = fx.run(m, o);
    ASSERT_EQ(r.markers.frame_count(), o.frames);
    ASSERT_FALSE(r.truth.inconsistency().has_value());
    // The DOF columns cover the shoulder and the arm, as `rameno solve` names them.
    EXPECT_NE(std::find(r.truth.dof_labels.begin(), r.truth.dof_labels.end(), "r_shoulder.x"), r.truth.dof_labels.end());
    EXPECT_NE(std::find(r.truth.dof_labels.begin(), r.truth.dof_labels.end(), "r_sternoclavicular.z"),
              r.truth.dof_labels.end());
    model::KinematicsWorkspace ws(fx.s);
    double worst = 0.0, worst_point = 0.0, worst_rot = 0.0;
    for (std::size_t f = 0; f < o.frames; f += 7) {
      fx.pose_from_truth(r.truth, f, ws);
      for (std::size_t k = 0; k < o.markers.size(); ++k)
        worst = std::max(worst, (ws.site_position[static_cast<std::size_t>(fx.s.site_id(o.markers[k]).value)] -
                                 r.markers.at(f, k)).norm());
      worst_point = std::max(worst_point, (ws.site_position[static_cast<std::size_t>(fx.s.site_id("r_trigonum_spinae").value)] -
                                           r.truth.frames[f].point(TruthPoint::trigonum_spinae)).norm());
      worst_point = std::max(worst_point, (ws.joint_position[static_cast<std::size_t>(fx.isb.humerus.value)] -
                                           r.truth.frames[f].point(TruthPoint::glenohumeral)).norm());
      // The recorded humerothoracic rotation is the ISB humerus frame relative to the ISB thorax frame.
      const Eigen::Matrix3d ht = (ws.joint_rotation[static_cast<std::size_t>(fx.isb.thorax.value)] * fx.isb.thorax_rest).transpose() *
                                 (ws.joint_rotation[static_cast<std::size_t>(fx.isb.humerus.value)] * fx.isb.humerus_rest);
      worst_rot = std::max(worst_rot, math::angle_between(Eigen::Matrix3d(math::matrix_from_quat(r.truth.frames[f].humerothoracic_rotation)), ht));
    }
    EXPECT_LT(worst, 1e-9) << motion_code(m);
    EXPECT_LT(worst_point, 1e-9) << motion_code(m);
    EXPECT_LT(worst_rot, 1e-9) << motion_code(m);
  }
}

TEST(Simulate, TheGirdleFollowsTheRhythmAndRestsAtTheModelsRestPose) {
  const Fixture fx;
  SimulationOptions o = fx.clean();
  o.rhythm = anatomy::RhythmModel::de_groot_brand_2001;
  const SimulatedTrial r = fx.run(Motion::abduction, o);
  // Frame 0: the shoulder girdle is the model's own rest posture, the landmarks where the model has them.
  const TruthFrame& first = r.truth.frames.front();
  EXPECT_LT((first.point(TruthPoint::trigonum_spinae) - fx.s.site(fx.s.site_id("r_trigonum_spinae")).position).norm(), 1e-12);
  EXPECT_LT(math::rotation_angle(first.joint_rotations[1]), 1e-12);  // AC at rest
  EXPECT_LT(math::rotation_angle(first.joint_rotations[2]), 1e-12);  // GH at rest
  // The extreme: elevation 165° from the hanging arm; de Groot & Brand's upward rotation slope
  // 0.396 of the elevation gained (in the frontal plane the plane term stays 0).
  const std::size_t mid = o.frames / 2;
  const TruthFrame& top = r.truth.frames[mid];
  const double elevation_gain = rad_to_deg(top.humerothoracic.elevation - first.humerothoracic.elevation);
  EXPECT_GT(rad_to_deg(top.humerothoracic.elevation), 160.0);
  const double upward = rad_to_deg(top.girdle.scapula.upward_rotation - first.girdle.scapula.upward_rotation);
  EXPECT_NEAR(upward, 0.396 * elevation_gain, 0.5);
  // GH carries the rest: humerothoracic elevation minus scapular upward rotation is about 2:1 or more.
  EXPECT_GT((elevation_gain - upward) / upward, 1.4);
  // The scapula moved: TS and AI travel centimetres (AI laterally, i.e. towards −X in model space).
  const Eigen::Vector3d ai0 = first.point(TruthPoint::angulus_inferior), ai1 = top.point(TruthPoint::angulus_inferior);
  EXPECT_LT(ai1.x() - ai0.x(), -0.03);
  // Flexion protracts the scapula more than abduction (de Groot & Brand's plane term).
  const SimulatedTrial f = fx.run(Motion::flexion, o);
  EXPECT_GT(f.truth.frames[mid].girdle.scapula.internal_rotation, top.girdle.scapula.internal_rotation + deg_to_rad(8));
}

TEST(Simulate, TheGirdleMovesSmoothlyThroughEveryMotion) {
  // At 200 Hz a 7 s motion moves the girdle well under half a degree a frame; a jump (a plane of
  // elevation crossing its cut near the rest pose, a gimbal flip) would show here.
  const Fixture fx;
  const SimulationOptions o = fx.clean(1400);
  for (Motion m : {Motion::abduction, Motion::flexion, Motion::external_rotation, Motion::internal_rotation,
                   Motion::scaption}) {
    const SimulatedTrial r = fx.run(m, o);
    double worst = 0.0;
    for (std::size_t f = 1; f < o.frames; ++f) {
      const auto& a = r.truth.frames[f - 1].girdle;
      const auto& b = r.truth.frames[f].girdle;
      worst = std::max({worst, std::abs(a.clavicle.retraction - b.clavicle.retraction),
                        std::abs(a.clavicle.elevation - b.clavicle.elevation),
                        std::abs(a.clavicle.posterior_rotation - b.clavicle.posterior_rotation),
                        std::abs(a.scapula.internal_rotation - b.scapula.internal_rotation),
                        std::abs(a.scapula.upward_rotation - b.scapula.upward_rotation),
                        std::abs(a.scapula.posterior_tilt - b.scapula.posterior_tilt)});
    }
    EXPECT_LT(rad_to_deg(worst), 0.5) << motion_code(m);
  }
}

TEST(Simulate, NoiseHasTheRequestedSpreadAndIsSeeded) {
  const Fixture fx;
  SimulationOptions clean = fx.clean(1000), noisy = clean;
  noisy.noise_sd_m = 0.001;
  const SimulatedTrial a = fx.run(Motion::flexion, clean);
  const SimulatedTrial b = fx.run(Motion::flexion, noisy);
  double sum = 0.0, sq = 0.0;
  std::size_t n = 0;
  for (std::size_t f = 0; f < clean.frames; ++f)
    for (std::size_t m = 0; m < clean.markers.size(); ++m)
      for (int k = 0; k < 3; ++k) {
        const double e = b.markers.at(f, m)[k] - a.markers.at(f, m)[k];
        sum += e;
        sq += e * e;
        ++n;
      }
  const double mean = sum / static_cast<double>(n), sd = std::sqrt(sq / static_cast<double>(n) - mean * mean);
  // 33 000 samples: the sample SD is within about 1 % of σ, the mean within 0.02 σ (3 standard errors).
  EXPECT_NEAR(sd, 0.001, 0.00003);
  EXPECT_NEAR(mean, 0.0, 0.00002);
  // The truth does not depend on the noise (only its header says how much there was).
  EXPECT_TRUE(b.truth.frames == a.truth.frames);
  EXPECT_TRUE(b.truth.dof_angles == a.truth.dof_angles);
  EXPECT_TRUE(fx.run(Motion::flexion, noisy).markers == b.markers);  // same seed, same trial
  noisy.seed = 99;
  EXPECT_FALSE(fx.run(Motion::flexion, noisy).markers == b.markers);
}

TEST(Simulate, SoftTissueArtefactMovesTheAcromionAndLagsTheHumeralMarkers) {
  const Fixture fx;
  SimulationOptions o = fx.clean();
  const SimulatedTrial clean = fx.run(Motion::abduction, o);
  o.artefact.scale = 1.0;
  const SimulatedTrial sta = fx.run(Motion::abduction, o);
  const auto acr = *clean.markers.find_marker("r_acromion");
  const auto del = *clean.markers.find_marker("r_deltoid");
  const auto pel = *clean.markers.find_marker("r_pelvis");
  const std::size_t mid = o.frames / 2;
  // At rest nothing moves; at 165° the acromion marker is off its bony point by the full 15 mm.
  EXPECT_LT((sta.markers.at(0, acr) - clean.markers.at(0, acr)).norm(), 1e-12);
  EXPECT_NEAR((sta.markers.at(mid, acr) - clean.markers.at(mid, acr)).norm(), 0.015, 1e-9);
  EXPECT_LT((sta.markers.at(mid, pel) - clean.markers.at(mid, pel)).norm(), 1e-15);
  // The deltoid marker stays on its circle about the humerus's long axis (same distance from GH)
  // but turns back by 30 % of the 45° external rotation of the humerus.
  const Eigen::Vector3d gh = clean.truth.frames[mid].point(TruthPoint::glenohumeral);
  EXPECT_NEAR((sta.markers.at(mid, del) - gh).norm(), (clean.markers.at(mid, del) - gh).norm(), 1e-12);
  const Eigen::Vector3d elbow = 0.5 * (clean.markers.at(mid, *clean.markers.find_marker("r_elbow_lat")) +
                                       clean.markers.at(mid, *clean.markers.find_marker("r_elbow_med")));
  const Eigen::Vector3d axis = (gh - elbow).normalized();
  auto radial = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d v = p - gh;
    return Eigen::Vector3d(v - v.dot(axis) * axis);
  };
  const Eigen::Vector3d r0 = radial(clean.markers.at(mid, del)), r1 = radial(sta.markers.at(mid, del));
  const double lag = rad_to_deg(std::atan2(r0.cross(r1).norm(), r0.dot(r1)));
  EXPECT_NEAR(lag, 0.3 * 45.0, 1.0);
  // Turned back against the external rotation: about +axis (internal direction, towards GH).
  EXPECT_GT(r0.cross(r1).dot(axis), 0.0);
  // Scale 0 is no artefact at all.
  o.artefact.scale = 0.0;
  EXPECT_TRUE(fx.run(Motion::abduction, o).markers == clean.markers);
}

TEST(Simulate, GapsAvoidThePelvisAndHaveTheirLengths) {
  const Fixture fx;
  SimulationOptions o = fx.clean();
  o.gaps = 12;
  o.gap_min_frames = 5;
  o.gap_max_frames = 20;
  const SimulatedTrial r = fx.run(Motion::internal_rotation, o);
  std::size_t gap_frames = 0;
  for (std::size_t m = 0; m < o.markers.size(); ++m) {
    const mocap::GapStats g = mocap::gap_stats(r.markers, m);
    gap_frames += g.gap_frames;
    if (m < 3) {
      EXPECT_EQ(g.gap_frames, 0u) << o.markers[m];
    }
    if (g.gap_runs > 0) {
      EXPECT_LE(g.longest_gap, 2 * 20u);  // two gaps may touch
    }
  }
  EXPECT_GE(gap_frames, 5u);
  EXPECT_LE(gap_frames, 12u * 20u);
}

TEST(Simulate, SwayMovesTheThoraxAndAddsSpineColumns) {
  const Fixture fx;
  SimulationOptions o = fx.clean();
  const SimulatedTrial still = fx.run(Motion::flexion, o);
  EXPECT_EQ(std::find(still.truth.dof_labels.begin(), still.truth.dof_labels.end(), "vt8.x"), still.truth.dof_labels.end());
  o.sway_rad = deg_to_rad(3);
  const SimulatedTrial sway = fx.run(Motion::flexion, o);
  EXPECT_NE(std::find(sway.truth.dof_labels.begin(), sway.truth.dof_labels.end(), "vt8.x"), sway.truth.dof_labels.end());
  const auto vt1 = *still.markers.find_marker("vt1");
  double moved = 0.0;
  for (std::size_t f = 0; f < o.frames; ++f) moved = std::max(moved, (sway.markers.at(f, vt1) - still.markers.at(f, vt1)).norm());
  EXPECT_GT(moved, 0.005);
  EXPECT_LT(moved, 0.05);
  // The girdle is relative to the thorax: the same humerothoracic motion gives the same girdle.
  EXPECT_NEAR(sway.truth.frames[200].girdle.scapula.upward_rotation, still.truth.frames[200].girdle.scapula.upward_rotation, 1e-9);
}

TEST(Simulate, DofAnglesRecomposeTheJointRotation) {
  const Fixture fx;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const model::JointId gh = fx.s.joint_id("r_shoulder");
  for (int i = 0; i < 50; ++i) {
    const Eigen::Quaterniond q = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized();
    const std::vector<double> a = joint_dof_angles(fx.dm, gh, q);
    ASSERT_EQ(a.size(), 3u);
    std::vector<double> full(fx.dm.size(), 0.0);
    const auto& jd = fx.dm.joint(gh);
    for (int k = 0; k < 3; ++k) full[static_cast<std::size_t>(jd.first + k)] = a[static_cast<std::size_t>(k)];
    EXPECT_LT(math::angle_between(fx.dm.joint_rotation(gh, full), q), 1e-9);
  }
  // A swing of 110° about the middle axis reads as 110°, not as 70° with the other two near 180°.
  const auto& jd = fx.dm.joint(gh);
  const std::size_t middle = static_cast<std::size_t>(jd.sequence[1] - 'x');
  const Eigen::Quaterniond swing(Eigen::AngleAxisd(deg_to_rad(110), jd.frame.col(static_cast<Eigen::Index>(middle))));
  const std::vector<double> a = joint_dof_angles(fx.dm, gh, swing);
  EXPECT_NEAR(rad_to_deg(a[1]), 110.0, 1e-9);
  EXPECT_NEAR(a[0], 0.0, 1e-9);
  EXPECT_NEAR(a[2], 0.0, 1e-9);
}

TEST(Simulate, MissingLandmarksAndBadOptionsAreReported) {
  const Fixture fx;
  SimulationOptions o = fx.clean();
  o.markers = {"r_pelvis", "no_such_marker"};
  EXPECT_THROW((void)fx.run(Motion::abduction, o), std::invalid_argument);
  o = fx.clean();
  o.frames = 1;
  EXPECT_THROW((void)fx.run(Motion::abduction, o), std::invalid_argument);
  o = fx.clean();
  const anatomy::DofModel other = anatomy::DofModel::uniform(testing::test_humanoid());
  model::SkeletonBuilder b;
  model::Joint root;
  root.name = "HumanoidRoot";
  b.add_joint(root);
  const model::Skeleton tiny = std::move(b).build();
  EXPECT_THROW((void)simulate(tiny, anatomy::DofModel::uniform(tiny), MotionSource::of(Motion::abduction), o),
               std::invalid_argument);
  EXPECT_THROW((void)simulate(tiny, other, MotionSource::of(Motion::abduction), o), std::invalid_argument);
}

}  // namespace
}  // namespace rameno::sim
