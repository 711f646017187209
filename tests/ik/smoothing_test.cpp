// Temporal smoothing of a solved trial (ik/smoothing.hpp): on a trial with 1 mm of marker noise the
// humerothoracic orientation moves nearer the truth; frames without data are bridged; the limits
// hold; the marker errors are the smoothed motion's and the solver's are kept.
#include "rameno/ik/smoothing.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <optional>
#include <random>

#include "ik/test_arm.hpp"

namespace rameno::ik {
namespace {

const std::vector<std::string> kArm = {"r_pelvis",    "l_pelvis",    "sacrum_cra",  "vt1",
                                       "r_acromion",  "r_deltoid",   "r_elbow_lat", "r_elbow_med",
                                       "r_wrist_rad", "r_wrist_uln", "r_hand"};

// Gaussian deviates by Box–Muller from mt19937_64 (the same numbers on every platform).
double gauss(std::mt19937_64& rng) {
  const double u1 = (static_cast<double>(rng() >> 11) + 0.5) / 9007199254740992.0;
  const double u2 = static_cast<double>(rng() >> 11) / 9007199254740992.0;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

// The test arm with as many DOFs as its markers determine, so that each frame's solution is the
// truth plus what the noise does: SC swings (the acromion marker), GH turns about three axes
// (deltoid and epicondyles), the elbow flexes and the forearm turns (the styloids); the thorax,
// AC and the wrist do not move. `elbow_upper`: the elbow's flexion limit (radians), if any.
anatomy::DofModel well_posed(const model::Skeleton& s, std::optional<double> elbow_upper = std::nullopt) {
  anatomy::JointDofSpec sc, gh, elbow;
  sc.joint = "r_sternoclavicular";
  sc.sequence = "yz";
  gh.joint = "r_shoulder";
  gh.sequence = "yzx";
  elbow.joint = "r_elbow";
  elbow.sequence = "xy";
  if (elbow_upper) elbow.limits[0] = anatomy::Range{-0.5, *elbow_upper};
  return anatomy::DofModelBuilder(s, {sc, gh, elbow}, false).build();
}

// An arm raised and lowered over 3 s at 100 Hz (the test arm; markers by forward kinematics plus
// Gaussian noise of `noise_m` per coordinate), the truth's angles kept.
struct NoisyTrial {
  model::Skeleton s = testing::test_arm();
  anatomy::DofModel dm;
  mocap::MarkerTrial trial;
  std::vector<std::vector<double>> truth;

  explicit NoisyTrial(double noise_m, std::size_t frames = 300, std::optional<double> elbow_upper = std::nullopt) {
    dm = well_posed(s, elbow_upper);
    trial.format = "synthetic";
    trial.rate_hz = 100.0;
    trial.marker_names = kArm;
    trial.resize(frames, kArm.size());
    model::Pose pose(s);
    model::KinematicsWorkspace fk(s);
    std::mt19937_64 rng(17);
    for (std::size_t f = 0; f < frames; ++f) {
      const double t = static_cast<double>(f) / static_cast<double>(frames - 1);
      std::vector<double> q(dm.size(), 0.0);
      auto set = [&](const char* j, const char* a, double v) { q[static_cast<std::size_t>(dm.find(s, j, a)->value)] = v; };
      set("r_shoulder", "z", -1.3 * std::sin(std::numbers::pi * t));
      set("r_shoulder", "x", 0.4 * std::sin(2 * std::numbers::pi * t));
      set("r_shoulder", "y", 0.3 * t);
      set("r_sternoclavicular", "z", -0.15 * std::sin(std::numbers::pi * t));
      set("r_sternoclavicular", "y", 0.1 * t);
      set("r_elbow", "x", 0.2 + 0.3 * t);
      set("r_elbow", "y", 0.4 * std::sin(std::numbers::pi * t));
      pose.root_translation = Eigen::Vector3d(0.2 * t, 0.0, 0.0);
      dm.to_pose(q, pose);
      model::forward_kinematics(s, pose, fk);
      for (std::size_t m = 0; m < kArm.size(); ++m) {
        Eigen::Vector3d p = fk.site_position[static_cast<std::size_t>(s.site_id(kArm[m]).value)];
        for (int k = 0; k < 3; ++k) p[k] += noise_m * gauss(rng);
        trial.at(f, m) = p;
      }
      truth.push_back(q);
    }
  }

  [[nodiscard]] Plan plan() const {
    std::vector<BoundMarker> b;
    const std::vector<std::string> root = {"r_pelvis", "l_pelvis", "sacrum_cra"};
    for (std::size_t m = 0; m < kArm.size(); ++m)
      b.push_back(BoundMarker{m, s.site_id(kArm[m]), 1.0, kArm[m], std::find(root.begin(), root.end(), kArm[m]) != root.end()});
    return make_plan(s, dm, b, plan_chains(s, dm, b), PlacementMethod::rigid, trial.marker_names);
  }

  // The whole-body least-squares solve (it fits the noise, as an optimum must), warm started.
  [[nodiscard]] TrialSolution solve(const Plan& plan) const {
    TrialSolveOptions o;
    o.solver = SolverKind::lm;
    o.start = StartPose::previous;
    return solve_trial(s, dm, plan, trial, o);
  }

  // The humerus relative to vt1 (humerothoracic: SC · AC · GH, AC fixed here), from q.
  [[nodiscard]] Eigen::Quaterniond ht(std::span<const double> q) const {
    Eigen::Quaterniond r = Eigen::Quaterniond::Identity();
    for (const char* j : {"r_sternoclavicular", "r_acromioclavicular", "r_shoulder"}) r = r * dm.joint_rotation(s.joint_id(j), q);
    return r;
  }
  // RMS over the frames of the angle between the solved and the true humerothoracic rotations (rad).
  [[nodiscard]] double ht_rms(const TrialSolution& sol) const {
    double sq = 0.0;
    for (std::size_t f = 0; f < sol.frames.size(); ++f) {
      const double a = ht(sol.q_of(f)).angularDistance(ht(truth[f]));
      sq += a * a;
    }
    return std::sqrt(sq / static_cast<double>(sol.frames.size()));
  }
};

// The gain comes from time: each frame's pose from its own noisy markers, the smoother's from all.
TEST(SmoothTrial, MarkerNoiseOnTheHumerusFallsWithSmoothing) {
  const NoisyTrial nt(0.001);
  const Plan plan = nt.plan();
  TrialSolution sol = nt.solve(plan);
  const double before = nt.ht_rms(sol);
  EXPECT_GT(before, math::deg_to_rad(0.3));  // the noise shows (1 mm on markers ~10 cm apart)
  const std::vector<FrameResult> frames = sol.frames;
  const std::vector<double> errors = sol.marker_error_m;
  const TrialSmoothingReport rep = smooth_trial(nt.s, nt.dm, plan, nt.trial, sol);
  const double after = nt.ht_rms(sol);
  EXPECT_LT(after, 0.5 * before) << math::rad_to_deg(before) << " -> " << math::rad_to_deg(after) << " deg";
  EXPECT_NEAR(rep.sample_interval_s, 0.01, 1e-12);
  // Every DOF of a chain is reported; GH (three DOFs) as a rotation, SC and the elbow per angle;
  // the root as its centre's path and its rotation; each from every frame.
  std::size_t chain_dofs = 0;
  std::vector<bool> seen(nt.dm.size(), false);
  for (const auto& c : plan.chains)
    for (auto d : c.dofs) chain_dofs += !seen[static_cast<std::size_t>(d.value)] && (seen[static_cast<std::size_t>(d.value)] = true);
  EXPECT_EQ(rep.dofs.size(), chain_dofs);
  std::vector<std::string> labels;
  for (const auto& sr : rep.series) {
    labels.push_back(sr.label);
    EXPECT_TRUE(sr.smoothed) << sr.label;
    EXPECT_EQ(sr.measured_frames, 300u);
    EXPECT_EQ(sr.models.size(), sr.kind == SeriesSmoothing::Kind::angle ? 1u : sr.kind == SeriesSmoothing::Kind::rotation ? 4u : 3u);
    EXPECT_GT(sr.noise_sd, 0.0);
    EXPECT_LT(sr.smoothed_sd, sr.noise_sd) << sr.label;
  }
  EXPECT_EQ(labels, (std::vector<std::string>{"r_sternoclavicular.y", "r_sternoclavicular.z", "r_shoulder", "r_elbow.x",
                                              "r_elbow.y", "root.position", "root.rotation"}));
  for (const auto& d : rep.dofs) {
    EXPECT_TRUE(d.smoothed);
    if (d.label.rfind("r_shoulder", 0) == 0) EXPECT_EQ(rep.series[d.series].label, "r_shoulder");
    else EXPECT_EQ(rep.series[d.series].label, d.label);
  }
  // The root's noise is what 1 mm on the pelvis triangle gives: the root joint's centre lies near
  // the triangle's centroid, whose noise is 1 mm / √3 ≈ 0.6 mm per coordinate.
  const SeriesSmoothing& root = rep.series[5];
  EXPECT_GT(root.noise_sd, 0.0002);
  EXPECT_LT(root.noise_sd, 0.001);
  // The solver's reports are untouched; the marker errors are the smoothed poses', the solver's kept.
  ASSERT_EQ(sol.frames.size(), frames.size());
  for (std::size_t f = 0; f < frames.size(); ++f) {
    EXPECT_EQ(sol.frames[f].iterations, frames[f].iterations);
    EXPECT_EQ(sol.frames[f].converged, frames[f].converged);
  }
  EXPECT_EQ(sol.solver_marker_error_m, errors);
  EXPECT_NE(sol.marker_error_m, errors);
  // Recomputed independently: the hand marker's distance from its Site in a smoothed frame.
  model::Pose pose(nt.s);
  model::KinematicsWorkspace fk(nt.s);
  const std::size_t f = 123, hand = 10;  // kArm[10]
  std::size_t b = 0;
  while (plan.markers[b].marker != hand) ++b;
  pose.root_rotation = sol.placement[f].rotation;
  pose.root_translation = sol.placement[f].translation;
  nt.dm.to_pose(sol.q_of(f), pose);
  model::forward_kinematics(nt.s, pose, fk);
  const double e = (fk.site_position[static_cast<std::size_t>(nt.s.site_id("r_hand").value)] - nt.trial.at(f, hand)).norm();
  EXPECT_NEAR(sol.marker_error_m[f * sol.marker_count + b], e, 1e-12);
  EXPECT_NE(sol.marker_error_m[f * sol.marker_count + b], errors[f * sol.marker_count + b]);
}

// Frames whose root cannot be placed have no measurement: between measured frames the smoother
// bridges them (finite, the humerus near the truth), at the ends they keep the solver's angles; their marker
// errors stay unknown.
TEST(SmoothTrial, FramesWithoutDataAreBridged) {
  NoisyTrial nt(0.001);
  const auto gap = mocap::MarkerTrial::gap();
  for (std::size_t f = 60; f < 70; ++f)
    for (std::size_t m = 0; m < 3; ++m) nt.trial.at(f, m) = gap;  // no pelvis: the frame is not placed
  for (std::size_t m = 0; m < 3; ++m) nt.trial.at(0, m) = gap;
  const Plan plan = nt.plan();
  TrialSolution sol = nt.solve(plan);
  ASSERT_FALSE(sol.frames[65].placed);
  const std::vector<double> q0(sol.q_of(0).begin(), sol.q_of(0).end());
  const std::vector<double> q65(sol.q_of(65).begin(), sol.q_of(65).end());
  const TrialSmoothingReport rep = smooth_trial(nt.s, nt.dm, plan, nt.trial, sol);
  const auto gh = static_cast<std::size_t>(nt.dm.find(nt.s, "r_shoulder", "z")->value);
  for (const auto& sr : rep.series) {
    EXPECT_EQ(sr.measured_frames, 289u) << sr.label;
    EXPECT_EQ(sr.bridged_frames, 10u) << sr.label;
  }
  for (std::size_t f = 60; f < 70; ++f) {
    EXPECT_TRUE(std::isfinite(sol.q_of(f)[gh]));
    // Judged on the humerus, not one DOF: the girdle's DOFs share the motion with GH.
    EXPECT_LT(nt.ht(sol.q_of(f)).angularDistance(nt.ht(nt.truth[f])), math::deg_to_rad(1.0)) << f;
    EXPECT_TRUE(std::isnan(sol.marker_error_m[f * sol.marker_count + 5]));
  }
  // The solver left the unplaced frame where the frame before it was (warm start): now it moves.
  EXPECT_GT(std::abs(sol.q_of(65)[gh] - q65[gh]), math::deg_to_rad(1.0));
  // Frame 0 is before the first measurement: as solved.
  for (std::size_t d = 0; d < q0.size(); ++d) EXPECT_EQ(sol.q_of(0)[d], q0[d]);
}

// A step that the smoother rounds, right at the elbow's upper limit: without limits its curve
// leaves the range near the step; with limits every frame stays within it.
TEST(SmoothTrial, SmoothedAnglesStayWithinTheLimits) {
  const NoisyTrial nt(0.001, 300, 0.5);
  const Plan plan = nt.plan();
  const TrialSolution solved = nt.solve(plan);
  const auto d = static_cast<std::size_t>(nt.dm.find(nt.s, "r_elbow", "x")->value);
  std::mt19937_64 rng(3);
  TrialSolution sol = solved;
  for (std::size_t f = 0; f < sol.frames.size(); ++f)
    sol.q[f * sol.dof_count + d] = std::min(0.5, (f < 150 ? 0.5 : 0.2) + 0.01 * gauss(rng));
  TrialSolution free = sol;
  TrialSmoothingOptions off;
  off.limits = false;
  smooth_trial(nt.s, nt.dm, plan, nt.trial, free, off);
  double over = -1.0;
  for (std::size_t f = 0; f < free.frames.size(); ++f) over = std::max(over, free.q[f * free.dof_count + d] - 0.5);
  EXPECT_GT(over, 1e-4);  // the rounded step overshoots the plateau
  const TrialSmoothingReport rep = smooth_trial(nt.s, nt.dm, plan, nt.trial, sol);
  for (std::size_t f = 0; f < sol.frames.size(); ++f) EXPECT_LE(sol.q[f * sol.dof_count + d], 0.5) << f;
  for (const auto& r : rep.dofs)
    if (r.dof.value == static_cast<std::int32_t>(d)) {
      EXPECT_GT(r.clamped_frames, 0u);
    }
}

// Without noise the solver's curves are what the markers say: the likelihood finds no noise to
// remove and the curves stay (within a hundredth of a degree).
TEST(SmoothTrial, ANoiseFreeTrialIsLeftAsItWas) {
  const NoisyTrial nt(0.0, 200);
  const Plan plan = nt.plan();
  TrialSolution sol = nt.solve(plan);
  const std::vector<double> q = sol.q;
  smooth_trial(nt.s, nt.dm, plan, nt.trial, sol);
  double worst = 0.0;
  for (std::size_t k = 0; k < q.size(); ++k) worst = std::max(worst, std::abs(sol.q[k] - q[k]));
  EXPECT_LT(worst, math::deg_to_rad(0.01));
}

TEST(SmoothTrial, ASolutionOfAnotherModelIsRefused) {
  const NoisyTrial nt(0.001, 20);
  const Plan plan = nt.plan();
  TrialSolution sol = nt.solve(plan);
  sol.q.pop_back();
  EXPECT_THROW(smooth_trial(nt.s, nt.dm, plan, nt.trial, sol), std::invalid_argument);
}

}  // namespace
}  // namespace rameno::ik
