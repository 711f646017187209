#include "rameno/ik/trial_solver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "ik/test_arm.hpp"

namespace rameno::ik {
namespace {

const std::vector<std::string> kMarkers = {"r_pelvis", "l_pelvis", "sacrum_cra", "vt1", "r_acromion", "r_deltoid",
                                           "r_elbow_lat", "r_elbow_med", "r_wrist_rad", "r_wrist_uln", "r_hand"};

// A trial made by forward kinematics: a smooth arm motion with the subject walking and turning.
struct Synthetic {
  model::Skeleton s = testing::test_arm();
  anatomy::DofModel dm = anatomy::DofModel::uniform(s);
  mocap::MarkerTrial trial;
  std::vector<std::vector<double>> truth;

  explicit Synthetic(std::size_t frames = 60) {
    trial.format = "synthetic";
    trial.rate_hz = 100.0;
    trial.marker_names = kMarkers;
    trial.resize(frames, kMarkers.size());
    for (std::size_t f = 0; f < frames; ++f) trial.frame_numbers[f] = static_cast<std::int64_t>(f) + 10;  // not 1-based
    model::Pose pose(s);
    model::KinematicsWorkspace fk(s);
    for (std::size_t f = 0; f < frames; ++f) {
      const double t = static_cast<double>(f) / static_cast<double>(frames);
      std::vector<double> q(dm.size(), 0.0);
      auto set = [&](const char* j, const char* a, double v) { q[static_cast<std::size_t>(dm.find(s, j, a)->value)] = v; };
      set("r_shoulder", "z", -1.2 * std::sin(std::numbers::pi * t));  // abduction and back
      set("r_shoulder", "x", 0.3 * std::sin(2 * std::numbers::pi * t));
      set("r_sternoclavicular", "z", -0.1 * std::sin(std::numbers::pi * t));
      set("r_elbow", "x", 0.5 * t);
      set("vt1", "x", 0.05 * t);
      pose.root_translation = Eigen::Vector3d(0.5 * t, 0.0, 1.0 - t);
      pose.root_rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.8 * t, Eigen::Vector3d::UnitY()));
      dm.to_pose(q, pose);
      model::forward_kinematics(s, pose, fk);
      for (std::size_t m = 0; m < kMarkers.size(); ++m)
        trial.at(f, m) = fk.site_position[static_cast<std::size_t>(s.site_id(kMarkers[m]).value)];
      truth.push_back(q);
    }
  }

  Plan plan(const std::vector<std::string>& root = {"r_pelvis", "l_pelvis", "sacrum_cra"}) const {
    std::vector<BoundMarker> b;
    for (std::size_t m = 0; m < kMarkers.size(); ++m)
      b.push_back(BoundMarker{m, s.site_id(kMarkers[m]), 1.0, kMarkers[m],
                                std::find(root.begin(), root.end(), kMarkers[m]) != root.end()});
    return make_plan(s, dm, b, plan_chains(s, dm, b), PlacementMethod::rigid, trial.marker_names);
  }
};

TEST(FrameSelection, ParsesAndPicksInclusiveRanges) {
  const auto sel = FrameSelection::parse("80:1200:10");
  ASSERT_TRUE(sel.has_value());
  mocap::MarkerTrial t;
  t.rate_hz = 200;
  t.marker_names = {"a"};
  t.resize(1400, 1);
  // The thesis's protocol: every 10th frame from 80 to 1200 is 113 frames (§9).
  EXPECT_EQ(sel->pick(t).size(), 113u);
  EXPECT_EQ(t.frame_numbers[sel->pick(t).front()], 80);
  EXPECT_EQ(t.frame_numbers[sel->pick(t).back()], 1200);
  EXPECT_EQ(FrameSelection::parse(":")->pick(t).size(), 1400u);
  EXPECT_EQ(FrameSelection::parse("1395:")->pick(t).size(), 6u);
  std::string why;
  EXPECT_FALSE(FrameSelection::parse("10:5", &why).has_value());
  EXPECT_FALSE(FrameSelection::parse("a:5", &why).has_value());
  EXPECT_FALSE(FrameSelection::parse("1:5:0", &why).has_value());
  EXPECT_NE(why.find("step"), std::string::npos);
}

TEST(SolveTrial, EveryFrameReachesItsMarkers) {
  Synthetic syn;
  const Plan plan = syn.plan();
  TrialSolveOptions opt;
  opt.common.convergence = Convergence::tolerance;  // exact markers: every one within 2 cm
  opt.ccd.mode = MultiEffector::least_squares;
  const TrialSolution sol = solve_trial(syn.s, syn.dm, plan, syn.trial, opt);
  ASSERT_EQ(sol.frames.size(), syn.trial.frame_count());
  for (std::size_t f = 0; f < sol.frames.size(); ++f) {
    EXPECT_TRUE(sol.frames[f].converged) << "frame " << f;
    EXPECT_TRUE(sol.frames[f].placed);
    EXPECT_EQ(sol.frames[f].frame, static_cast<std::int64_t>(f) + 10);  // the file's numbering
    EXPECT_LT(sol.frames[f].placement_rms_m, 1e-9);
    for (std::size_t m = 0; m < sol.marker_count; ++m) EXPECT_LE(sol.marker_error_m[f * sol.marker_count + m], 0.02 + 1e-9);
  }
}

// The Jacobian solvers through solve_trial: chain reports filled as CCD fills them, warm and cold.
TEST(SolveTrial, JacobianSolversReachEveryFrameAndFillTheChainReports) {
  Synthetic syn;
  const Plan plan = syn.plan();
  for (const SolverKind kind : {SolverKind::dls, SolverKind::jt}) {
    for (const StartPose start : {StartPose::rest, StartPose::previous}) {
      TrialSolveOptions opt;
      opt.solver = kind;
      opt.start = start;
      opt.common.convergence = Convergence::tolerance;
      opt.common.max_iterations = 3000;
      const TrialSolution sol = solve_trial(syn.s, syn.dm, plan, syn.trial, opt);
      ASSERT_EQ(sol.frames.size(), syn.trial.frame_count());
      for (std::size_t f = 0; f < sol.frames.size(); ++f) {
        EXPECT_TRUE(sol.frames[f].converged) << solver_kind_name(kind) << " frame " << f;
        int iterations = 0;
        for (std::size_t c = 0; c < sol.chain_count; ++c) {
          const ChainReport& r = sol.chain_reports[f * sol.chain_count + c];
          EXPECT_EQ(r.effector_count, plan.chains[c].effectors.size());
          EXPECT_LE(r.max_residual_m(), opt.common.tolerance_m + 1e-12);
          iterations += r.iterations;
        }
        EXPECT_EQ(iterations, sol.frames[f].iterations);
        for (std::size_t m = 0; m < sol.marker_count; ++m)
          EXPECT_LE(sol.marker_error_m[f * sol.marker_count + m], 0.02 + 1e-9);
      }
    }
  }
}

TEST(SolveTrial, ParallelFramesGiveTheSameAnswerAsSerial) {
  Synthetic syn(80);
  const Plan plan = syn.plan();
  TrialSolveOptions one, two;
  two.threads = 2;
  const TrialSolution a = solve_trial(syn.s, syn.dm, plan, syn.trial, one);
  const TrialSolution b = solve_trial(syn.s, syn.dm, plan, syn.trial, two);
  EXPECT_EQ(a.q, b.q);
  for (std::size_t f = 0; f < a.frames.size(); ++f) EXPECT_EQ(a.frames[f].iterations, b.frames[f].iterations);
}

TEST(SolveTrial, WarmStartNeedsFewerIterations) {
  Synthetic syn;
  const Plan plan = syn.plan();
  TrialSolveOptions cold, warm;
  cold.ccd.mode = warm.ccd.mode = MultiEffector::least_squares;
  warm.start = StartPose::previous;
  const TrialSolution a = solve_trial(syn.s, syn.dm, plan, syn.trial, cold);
  const TrialSolution b = solve_trial(syn.s, syn.dm, plan, syn.trial, warm);
  long ia = 0, ib = 0;
  for (std::size_t f = 0; f < a.frames.size(); ++f) {
    ia += a.frames[f].iterations;
    ib += b.frames[f].iterations;
  }
  EXPECT_LT(ib, ia);
}

// One middle frame whose hand marker moved 1 m (out of reach): under the tolerance test it fails,
// and the warm start hands the next frame the last converged frame's solution, not its own.
TEST(SolveTrial, AFrameThatFailedDoesNotHandItsPostureOn) {
  Synthetic syn(30);
  const std::size_t bad = 14;
  syn.trial.at(bad, 10) += Eigen::Vector3d(1.0, 0.0, 0.0);  // r_hand
  const Plan plan = syn.plan();
  TrialSolveOptions opt;
  opt.common.convergence = Convergence::tolerance;
  opt.common.max_iterations = 200;
  opt.ccd.mode = MultiEffector::least_squares;
  opt.start = StartPose::previous;
  const TrialSolution sol = solve_trial(syn.s, syn.dm, plan, syn.trial, opt);
  ASSERT_TRUE(sol.frames[bad - 1].converged);
  ASSERT_FALSE(sol.frames[bad].converged);
  EXPECT_EQ(sol.frames[bad].criterion, StopCriterion::iterations);
  ASSERT_TRUE(sol.frames[bad + 1].converged);
  // The frame after the failed one, solved on its own from the frame before the failed one.
  FrameWorkspace ws(syn.s, syn.dm, plan);
  std::vector<double> from_before(sol.q_of(bad - 1).begin(), sol.q_of(bad - 1).end());
  (void)solve_frame(syn.s, syn.dm, plan, syn.trial, bad + 1, from_before, opt, ws);
  EXPECT_EQ(std::vector<double>(sol.q_of(bad + 1).begin(), sol.q_of(bad + 1).end()), from_before);
  // From the failed frame's posture it would have ended elsewhere: the rule makes a difference.
  std::vector<double> from_failed(sol.q_of(bad).begin(), sol.q_of(bad).end());
  (void)solve_frame(syn.s, syn.dm, plan, syn.trial, bad + 1, from_failed, opt, ws);
  EXPECT_NE(from_failed, from_before);
}

// The same trial with noise and a tolerance below it: under the tolerance test no frame converges;
// under optimality every frame does, each at an optimum, and the frame's criterion is the
// loosest of its chains'. (CCD, which converges linearly, may need more than the 300 sweeps
// allowed here along the shoulder chain's valley: ik/ccd_test.cpp tests its optimality.)
TEST(SolveTrial, NoisyMarkersConvergeOnOptimalityAndFailTheTightToleranceTest) {
  Synthetic syn(20);
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.002);
  for (std::size_t f = 0; f < syn.trial.frame_count(); ++f)
    for (std::size_t m = 3; m < kMarkers.size(); ++m) syn.trial.at(f, m) += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
  const Plan plan = syn.plan();
  for (const SolverKind kind : {SolverKind::dls}) {
    TrialSolveOptions opt;
    opt.solver = kind;
    opt.start = StartPose::previous;
    opt.common.tolerance_m = 1e-4;
    opt.common.max_iterations = 300;
    const TrialSolution sol = solve_trial(syn.s, syn.dm, plan, syn.trial, opt);
    opt.common.convergence = Convergence::tolerance;
    const TrialSolution thesis = solve_trial(syn.s, syn.dm, plan, syn.trial, opt);
    for (std::size_t f = 0; f < sol.frames.size(); ++f) {
      const FrameResult& fr = sol.frames[f];
      EXPECT_TRUE(fr.converged) << solver_kind_name(kind) << " frame " << f << ": " << stop_criterion_name(fr.criterion);
      StopCriterion loosest = StopCriterion::gradient;
      for (std::size_t c = 0; c < sol.chain_count; ++c) {
        const ChainReport& r = sol.chain_reports[f * sol.chain_count + c];
        EXPECT_TRUE(r.criterion <= StopCriterion::cost) << stop_criterion_name(r.criterion);
        loosest = std::max(loosest, r.criterion);
      }
      EXPECT_EQ(fr.criterion, loosest);
      EXPECT_FALSE(thesis.frames[f].converged) << solver_kind_name(kind) << " frame " << f;
      EXPECT_TRUE(thesis.frames[f].criterion == StopCriterion::iterations || thesis.frames[f].criterion == StopCriterion::stalled);
    }
  }
}

TEST(SolveTrial, MissingMarkersAreLeftOutAndMissingRootFailsTheFrame) {
  Synthetic syn(20);
  const auto nan = mocap::MarkerTrial::gap();
  syn.trial.at(5, 6) = nan;  // r_elbow_lat missing in frame index 5
  for (std::size_t m = 0; m < 3; ++m) syn.trial.at(7, m) = nan;  // no pelvis in frame index 7
  const Plan plan = syn.plan();
  TrialSolveOptions opt;
  const TrialSolution sol = solve_trial(syn.s, syn.dm, plan, syn.trial, opt);
  EXPECT_TRUE(sol.frames[5].converged);
  EXPECT_TRUE(std::isnan(sol.marker_error_m[5 * sol.marker_count + 6]));
  EXPECT_FALSE(sol.frames[7].placed);
  EXPECT_FALSE(sol.frames[7].converged);
  EXPECT_TRUE(sol.frames[8].converged);
}

// With a warm start, a frame with one or two root markers keeps the orientation of the frame
// solved before it (frames before the first placeable one: after it) and refits the translation;
// without any root marker, or starting from rest, it stays unplaced. The subject turns 0.8 rad
// over 60 frames: holding the orientation one frame costs 0.013 rad.
TEST(SolveTrial, AWarmStartHoldsTheRootThroughFramesWithTooFewRootMarkers) {
  Synthetic syn(60);
  const auto nan = mocap::MarkerTrial::gap();
  for (std::size_t f : {0u, 1u, 30u, 59u}) syn.trial.at(f, 1) = nan;  // l_pelvis
  for (std::size_t m = 0; m < 3; ++m) syn.trial.at(45, m) = nan;      // no root marker at all
  const Plan plan = syn.plan();
  TrialSolveOptions warm;
  warm.solver = SolverKind::lm;
  warm.start = StartPose::previous;
  const TrialSolution sol = solve_trial(syn.s, syn.dm, plan, syn.trial, warm);
  for (std::size_t f = 0; f < 60; ++f) {
    const bool held = f == 0 || f == 1 || f == 30 || f == 59;
    EXPECT_EQ(sol.frames[f].placement_held, held) << f;
    EXPECT_EQ(sol.frames[f].placed, f != 45) << f;
    if (f == 45) continue;
    const double t = static_cast<double>(f) / 60.0;
    const Eigen::Quaterniond truth(Eigen::AngleAxisd(0.8 * t, Eigen::Vector3d::UnitY()));
    EXPECT_LT(sol.placement[f].rotation.angularDistance(truth), held ? 2.5 * 0.8 / 60.0 : 1e-6) << f;
    EXPECT_LT((sol.placement[f].translation - Eigen::Vector3d(0.5 * t, 0.0, 1.0 - t)).norm(), held ? 0.01 : 1e-6) << f;
    EXPECT_TRUE(sol.frames[f].converged) << f;
  }
  TrialSolveOptions cold = warm;
  cold.start = StartPose::rest;
  const TrialSolution c = solve_trial(syn.s, syn.dm, plan, syn.trial, cold);
  for (std::size_t f : {0u, 1u, 30u, 45u, 59u}) EXPECT_FALSE(c.frames[f].placed) << f;
}

// solve_frame writes what FrameOutput asks for, the same as solve_trial stores it, and nothing else.
TEST(SolveFrame, FillsTheOutputItIsGivenAndChecksItsSize) {
  Synthetic syn(20);
  syn.trial.at(3, 6) = mocap::MarkerTrial::gap();
  const Plan plan = syn.plan();
  TrialSolveOptions opt;
  opt.ccd.mode = MultiEffector::least_squares;
  const TrialSolution sol = solve_trial(syn.s, syn.dm, plan, syn.trial, opt);
  FrameWorkspace ws(syn.s, syn.dm, plan);
  std::vector<ChainReport> reports(plan.chains.size());
  std::vector<double> errors(plan.markers.size());
  mocap::RigidTransform placement;
  for (const std::size_t f : {std::size_t{0}, std::size_t{3}}) {
    std::vector<double> q(syn.dm.size(), 0.0);
    const FrameResult r = solve_frame(syn.s, syn.dm, plan, syn.trial, f, q, opt, ws, {reports, errors, &placement});
    EXPECT_EQ(r.iterations, sol.frames[f].iterations);
    EXPECT_EQ(std::vector<double>(sol.q_of(f).begin(), sol.q_of(f).end()), q);
    for (std::size_t c = 0; c < reports.size(); ++c)
      EXPECT_EQ(reports[c].iterations, sol.chain_reports[f * sol.chain_count + c].iterations);
    for (std::size_t m = 0; m < errors.size(); ++m) {
      const double stored = sol.marker_error_m[f * sol.marker_count + m];
      if (std::isnan(stored)) EXPECT_TRUE(std::isnan(errors[m]));
      else EXPECT_EQ(errors[m], stored);
    }
    EXPECT_EQ(placement.rotation.coeffs(), sol.placement[f].rotation.coeffs());
    EXPECT_EQ(placement.translation, sol.placement[f].translation);
    // Without an output the solution is the same.
    std::vector<double> bare(syn.dm.size(), 0.0);
    (void)solve_frame(syn.s, syn.dm, plan, syn.trial, f, bare, opt, ws);
    EXPECT_EQ(bare, q);
  }
  std::vector<double> q(syn.dm.size(), 0.0);
  std::vector<double> short_errors(plan.markers.size() - 1);
  EXPECT_THROW((void)solve_frame(syn.s, syn.dm, plan, syn.trial, 0, q, opt, ws, {.marker_errors_m = short_errors}),
               std::invalid_argument);
}

TEST(SolveTrial, ThesisPelvisPlacementWorksForAnUprightSubject) {
  Synthetic syn(20);
  std::vector<BoundMarker> b;
  for (std::size_t m = 0; m < kMarkers.size(); ++m) b.push_back(BoundMarker{m, syn.s.site_id(kMarkers[m]), 1.0, kMarkers[m], m < 3});
  const Plan plan = make_plan(syn.s, syn.dm, b, plan_chains(syn.s, syn.dm, b), PlacementMethod::thesis_pelvis, syn.trial.marker_names);
  TrialSolveOptions opt;
  opt.common.convergence = Convergence::tolerance;
  opt.ccd.mode = MultiEffector::least_squares;
  const TrialSolution sol = solve_trial(syn.s, syn.dm, plan, syn.trial, opt);
  for (const auto& fr : sol.frames) {
    EXPECT_TRUE(fr.placed);
    EXPECT_LT(fr.placement_rms_m, 1e-6);  // pure rotation about the vertical: exact
    EXPECT_TRUE(fr.converged);
  }
}

}  // namespace
}  // namespace rameno::ik
