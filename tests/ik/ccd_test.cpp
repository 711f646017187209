#include "rameno/ik/ccd.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "ik/test_arm.hpp"
#include "rameno/model/pose.hpp"

namespace rameno::ik {
namespace {

using anatomy::DofModel;
using model::Pose;

struct Fixture {
  model::Skeleton s = testing::test_arm();
  DofModel dm = DofModel::uniform(s, "xyz");
  model::KinematicsWorkspace fk{s};
  CcdWorkspace ws;
  Fixture() { ws.resize(s, dm); }

  // World positions of the named sites for angles q (placement identity).
  std::vector<Target> targets_for(const std::vector<double>& q, const std::vector<std::string>& sites) {
    Pose pose(s);
    dm.to_pose(q, pose);
    model::forward_kinematics(s, pose, fk);
    std::vector<Target> t;
    for (const auto& n : sites) t.push_back(Target{fk.site_position[static_cast<std::size_t>(s.site_id(n).value)], {}});
    return t;
  }
  Chain chain(const std::vector<std::string>& joints, const std::vector<std::string>& sites) {
    std::vector<model::JointId> js;
    for (const auto& j : joints) js.push_back(s.joint_id(j));
    std::vector<EndEffector> ee;
    for (const auto& n : sites) ee.push_back(EndEffector{s.site_id(n), 1.0, n});
    return make_chain(s, dm, "test", js, ee);
  }
  ParentFrame parent(const Chain& c, const std::vector<double>& q) {
    Pose pose(s);
    dm.to_pose(q, pose);
    model::forward_kinematics(s, pose, fk);
    return parent_frame(s, pose, fk, c.top);
  }
  // Actual distance of each effector from its target for angles q, by full forward kinematics.
  double max_error(const std::vector<double>& q, const std::vector<std::string>& sites, const std::vector<Target>& t) {
    Pose pose(s);
    dm.to_pose(q, pose);
    model::forward_kinematics(s, pose, fk);
    double m = 0;
    for (std::size_t i = 0; i < sites.size(); ++i)
      m = std::max(m, (fk.site_position[static_cast<std::size_t>(s.site_id(sites[i]).value)] - t[i].position).norm());
    return m;
  }
};

const std::vector<std::string> kShoulder = {"r_sternoclavicular", "r_acromioclavicular", "r_shoulder"};

TEST(Chain, OrdersDofsFromTheEffectorToTheBase) {
  Fixture f;
  const Chain c = f.chain(kShoulder, {"r_elbow_lat"});
  ASSERT_EQ(c.dofs.size(), 9u);
  EXPECT_EQ(f.dm.dof(c.dofs.front()).joint, f.s.joint_id("r_shoulder"));
  EXPECT_EQ(f.dm.dof(c.dofs.front()).order, 0);  // the innermost (axial) DOF first
  EXPECT_EQ(f.dm.dof(c.dofs.back()).joint, f.s.joint_id("r_sternoclavicular"));
  EXPECT_EQ(c.top, f.s.joint_id("r_sternoclavicular"));
}

TEST(Chain, RejectsEffectorsThatTheChainDoesNotMove) {
  Fixture f;
  EXPECT_THROW(f.chain({"r_shoulder"}, {"r_acromion"}), std::invalid_argument);
}

TEST(Ccd, SingleEffectorAlwaysConvergesOnReachableTargets) {
  // Table 9.1 of the thesis: one end effector, no limits, every frame converged.
  Fixture f;
  std::mt19937 rng(7);
  for (const std::string ee : {"r_deltoid", "r_elbow_lat", "r_elbow_med"}) {
    const Chain c = f.chain(kShoulder, {ee});
    for (int trial = 0; trial < 200; ++trial) {
      const auto truth = testing::random_q(f.s, f.dm, kShoulder, 1.2, rng);
      const auto targets = f.targets_for(truth, {ee});
      std::vector<double> q(f.dm.size(), 0.0);
      const ParentFrame pf = f.parent(c, q);
      SolverOptions common;
      common.convergence = Convergence::tolerance;
      CcdOptions opt;
      const ChainReport r = solve_ccd(f.s, f.dm, c, targets, pf, q, common, opt, f.ws);
      ASSERT_TRUE(r.converged) << ee << " trial " << trial;
      EXPECT_EQ(r.criterion, StopCriterion::tolerance);
      EXPECT_LE(r.iterations, common.max_iterations);
      EXPECT_LE(r.residual_m[0], common.tolerance_m);
      // The report agrees with an independent forward-kinematics pass.
      EXPECT_NEAR(f.max_error(q, {ee}, targets), r.residual_m[0], 1e-9);
    }
  }
}

TEST(Ccd, TightToleranceReachesTheTargetClosely) {
  Fixture f;
  std::mt19937 rng(11);
  const Chain c = f.chain(kShoulder, {"r_elbow_lat"});
  for (int trial = 0; trial < 50; ++trial) {
    const auto truth = testing::random_q(f.s, f.dm, kShoulder, 0.8, rng);
    const auto targets = f.targets_for(truth, {"r_elbow_lat"});
    std::vector<double> q(f.dm.size(), 0.0);
    SolverOptions common;
    CcdOptions opt;
    common.convergence = Convergence::tolerance;
    common.tolerance_m = 1e-6;
    const ChainReport r = solve_ccd(f.s, f.dm, c, targets, f.parent(c, q), q, common, opt, f.ws);
    EXPECT_TRUE(r.converged);
    EXPECT_LT(f.max_error(q, {"r_elbow_lat"}, targets), 1e-6 + 1e-12);
  }
}

// Consistent targets: the three humerus markers of one forward-kinematics posture.
struct MultiCase {
  MultiEffector mode;
  std::vector<std::string> joints;
  double range;  // radians, random angles of the joints' DOFs
};

class MultiEffectorTest : public ::testing::TestWithParam<MultiCase> {};

TEST_P(MultiEffectorTest, ConvergesOnConsistentTargets) {
  Fixture f;
  std::mt19937 rng(3);
  const MultiCase mc = GetParam();
  const std::vector<std::string> ees = {"r_elbow_lat", "r_elbow_med", "r_deltoid"};
  const Chain c = f.chain(mc.joints, ees);
  const int n = 100;
  for (int trial = 0; trial < n; ++trial) {
    const auto truth = testing::random_q(f.s, f.dm, mc.joints, mc.range, rng);
    const auto targets = f.targets_for(truth, ees);
    std::vector<double> q(f.dm.size(), 0.0);
    SolverOptions common;
    common.convergence = Convergence::tolerance;
    CcdOptions opt;
    opt.mode = mc.mode;
    const ChainReport r = solve_ccd(f.s, f.dm, c, targets, f.parent(c, q), q, common, opt, f.ws);
    ASSERT_TRUE(r.converged) << "trial " << trial;
    EXPECT_LE(f.max_error(q, ees, targets), common.tolerance_m + 1e-9);
    for (double v : q) ASSERT_TRUE(std::isfinite(v));
  }
}

// The thesis's angle averaging and alternation (§7.3.4) converge when the chain is not redundant
// (GH alone: the three markers fix the humerus) or the posture is near the start; on the
// redundant SC–AC–GH chain they often circle, as its tables 9.2 and 9.3 show, and the
// least-squares combination converges every time.
INSTANTIATE_TEST_SUITE_P(
    Modes, MultiEffectorTest,
    ::testing::Values(MultiCase{MultiEffector::averaging, {"r_shoulder"}, 0.6},
                      MultiCase{MultiEffector::sequential, {"r_shoulder"}, 0.1},
                      MultiCase{MultiEffector::state_averaging, {"r_shoulder"}, 0.1},
                      MultiCase{MultiEffector::least_squares, {"r_shoulder"}, 1.0},
                      MultiCase{MultiEffector::least_squares, kShoulder, 1.0}));

TEST(Ccd, AngleAveragingCanFailWhereLeastSquaresConverges) {
  // Documents the thesis's finding (§9.2.1) on the redundant chain: a clear share of frames fail.
  Fixture f;
  std::mt19937 rng(3);
  const std::vector<std::string> ees = {"r_elbow_lat", "r_elbow_med", "r_deltoid"};
  const Chain c = f.chain(kShoulder, ees);
  int failed_avg = 0, failed_ls = 0;
  for (int trial = 0; trial < 50; ++trial) {
    const auto truth = testing::random_q(f.s, f.dm, kShoulder, 0.6, rng);
    const auto targets = f.targets_for(truth, ees);
    for (auto mode : {MultiEffector::averaging, MultiEffector::least_squares}) {
      std::vector<double> q(f.dm.size(), 0.0);
      SolverOptions common;
      common.convergence = Convergence::tolerance;
      CcdOptions opt;
      opt.mode = mode;
      const ChainReport r = solve_ccd(f.s, f.dm, c, targets, f.parent(c, q), q, common, opt, f.ws);
      if (!r.converged) ++(mode == MultiEffector::averaging ? failed_avg : failed_ls);
    }
  }
  EXPECT_GT(failed_avg, 5);
  EXPECT_EQ(failed_ls, 0);
}

TEST(Ccd, SequentialOrderMatters) {
  // ELEMD and EMELD visit the effectors in different orders and so follow different paths (§9.2.1).
  Fixture f;
  std::mt19937 rng(5);
  const std::vector<std::string> ees = {"r_elbow_lat", "r_elbow_med", "r_deltoid"};
  const Chain c = f.chain(kShoulder, ees);
  const auto truth = testing::random_q(f.s, f.dm, kShoulder, 0.7, rng);
  const auto targets = f.targets_for(truth, ees);
  std::vector<double> q1(f.dm.size(), 0.0), q2(f.dm.size(), 0.0);
  SolverOptions common;
  common.tolerance_m = 0.002;
  CcdOptions a, b;
  a.mode = b.mode = MultiEffector::sequential;
  a.order = {0, 1, 2};
  b.order = {1, 0, 2};
  solve_ccd(f.s, f.dm, c, targets, f.parent(c, q1), q1, common, a, f.ws);
  solve_ccd(f.s, f.dm, c, targets, f.parent(c, q2), q2, common, b, f.ws);
  double diff = 0;
  for (std::size_t i = 0; i < q1.size(); ++i) diff += std::abs(q1[i] - q2[i]);
  EXPECT_GT(diff, 1e-6);
}

TEST(Ccd, UnreachableTargetStopsAtTheCapWithAFinitePosture) {
  Fixture f;
  const Chain c = f.chain(kShoulder, {"r_elbow_lat"});
  std::vector<Target> t{Target{Eigen::Vector3d(-3.0, 1.4, 0.0), {}}};  // three metres away
  std::vector<double> q(f.dm.size(), 0.0);
  SolverOptions common;
  CcdOptions opt;
  common.convergence = Convergence::tolerance;
  common.max_iterations = 50;
  const ChainReport r = solve_ccd(f.s, f.dm, c, t, f.parent(c, q), q, common, opt, f.ws);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.criterion, StopCriterion::iterations);
  EXPECT_EQ(r.iterations, 50);
  for (double v : q) EXPECT_TRUE(std::isfinite(v));
  // The best posture stretches the arm towards the target: closer than the rest pose was.
  const double rest = (Eigen::Vector3d(-0.225, 1.11, 0.0) - t[0].position).norm();
  EXPECT_LT(r.residual_m[0], rest - 0.2);
}

// Noisy markers of a rigid humerus turned about the GH centre: the least-squares optimum is
// Kabsch's rotation (test_arm.hpp), from theory, whatever solver finds it.
struct NoisyHumerus {
  std::vector<std::string> sites = {"r_deltoid", "r_elbow_lat", "r_elbow_med"};
  std::vector<Target> targets;
  double optimum = 0.0;             // Σ |e|² at Kabsch's rotation
  Eigen::Matrix3d best;             // Kabsch's rotation
  NoisyHumerus(Fixture& f, unsigned seed, double noise_m) {
    std::mt19937 rng(seed);
    const auto truth = testing::random_q(f.s, f.dm, {"r_shoulder"}, 0.8, rng);
    targets = f.targets_for(truth, sites);
    std::normal_distribution<double> n(0.0, noise_m);
    std::vector<Eigen::Vector3d> p, x;
    for (std::size_t i = 0; i < sites.size(); ++i) {
      targets[i].position += Eigen::Vector3d(n(rng), n(rng), n(rng));
      p.push_back(f.s.site(f.s.site_id(sites[i])).position);
      x.push_back(targets[i].position);
    }
    best = testing::best_rotation_about(f.s.joint(f.s.joint_id("r_shoulder")).center, p, x, &optimum);
  }
};

double sum_sq(Fixture& f, const std::vector<double>& q, const std::vector<std::string>& sites, const std::vector<Target>& t) {
  Pose pose(f.s);
  f.dm.to_pose(q, pose);
  model::forward_kinematics(f.s, pose, f.fk);
  double sum = 0;
  for (std::size_t i = 0; i < sites.size(); ++i)
    sum += (f.fk.site_position[static_cast<std::size_t>(f.s.site_id(sites[i]).value)] - t[i].position).squaredNorm();
  return sum;
}

// A tolerance below the noise: the thesis's test never holds and every solve runs to the cap;
// the optimality test stops at the least-squares optimum.
TEST(Ccd, NoisyTargetsConvergeAtTheOptimumUnlessTheToleranceTestIsAsked) {
  Fixture f;
  const Chain c = f.chain({"r_shoulder"}, {"r_deltoid", "r_elbow_lat", "r_elbow_med"});
  const auto gh = static_cast<std::size_t>(f.s.joint_id("r_shoulder").value);
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const NoisyHumerus h(f, seed, 0.003);
    ASSERT_GT(h.optimum, 3 * 1e-4 * 1e-4);  // no posture brings every marker within 0.1 mm
    CcdOptions opt;
    opt.mode = MultiEffector::least_squares;
    SolverOptions common;
    common.tolerance_m = 1e-4;
    common.max_iterations = 200;
    std::vector<double> q(f.dm.size(), 0.0);
    const ChainReport r = solve_ccd(f.s, f.dm, c, h.targets, f.parent(c, q), q, common, opt, f.ws);
    ASSERT_TRUE(r.converged) << "seed " << seed << ": " << stop_criterion_name(r.criterion);
    EXPECT_TRUE(r.criterion == StopCriterion::step || r.criterion == StopCriterion::cost) << stop_criterion_name(r.criterion);
    EXPECT_LT(r.iterations, common.max_iterations);
    const double got = sum_sq(f, q, h.sites, h.targets);
    EXPECT_GE(got, h.optimum * (1 - 1e-9)) << "below the theoretical optimum";
    // Linear convergence by a factor r per sweep leaves F − F* ≈ ΔF r / (1 − r) when the sweep
    // lowers F by ΔF ≤ ε F: within 3.3 % of the optimum for ε = 10⁻³ and r ≤ 0.97 (measured here:
    // 0.1–2.0 %, and 0.2–0.9° from Kabsch's rotation).
    EXPECT_LE(got, h.optimum * (1 + common.linear_cost_tolerance * 0.97 / (1 - 0.97))) << "seed " << seed;
    const Eigen::Matrix3d turned = f.fk.joint_rotation[gh];  // sum_sq ran the forward kinematics of q
    EXPECT_LT(Eigen::AngleAxisd(turned * h.best.transpose()).angle(), 0.03) << "seed " << seed;

    common.convergence = Convergence::tolerance;
    std::vector<double> qt(f.dm.size(), 0.0);
    const ChainReport t = solve_ccd(f.s, f.dm, c, h.targets, f.parent(c, qt), qt, common, opt, f.ws);
    EXPECT_FALSE(t.converged);
    EXPECT_EQ(t.criterion, StopCriterion::iterations);
    EXPECT_EQ(t.iterations, common.max_iterations);
  }
}

// A target beyond reach: the optimum points the effector at it, |x − c| − |p − c| away (the
// nearest point of the effector's sphere about the GH centre). Optimality stops there; the
// tolerance test never holds.
TEST(Ccd, AnUnreachableTargetConvergesOnOptimalityWithTheArmPointingAtIt) {
  Fixture f;
  const Chain c = f.chain({"r_shoulder"}, {"r_elbow_lat"});
  const Eigen::Vector3d gh = f.s.joint(f.s.joint_id("r_shoulder")).center;
  const double radius = (f.s.site(f.s.site_id("r_elbow_lat")).position - gh).norm();
  const Eigen::Vector3d u = Eigen::Vector3d(-1.0, -0.3, 0.5).normalized();
  const std::vector<Target> t{Target{gh + 1.0 * u, {}}};
  for (const auto mode : {MultiEffector::least_squares, MultiEffector::averaging}) {
    std::vector<double> q(f.dm.size(), 0.0);
    SolverOptions common;
    CcdOptions opt;
    opt.mode = mode;
    const ChainReport r = solve_ccd(f.s, f.dm, c, t, f.parent(c, q), q, common, opt, f.ws);
    ASSERT_TRUE(r.converged) << stop_criterion_name(r.criterion);
    EXPECT_LT(r.iterations, 100);
    EXPECT_NEAR(r.residual_m[0], 1.0 - radius, 1e-4);
    common.convergence = Convergence::tolerance;
    common.max_iterations = 50;
    std::fill(q.begin(), q.end(), 0.0);
    const ChainReport rt = solve_ccd(f.s, f.dm, c, t, f.parent(c, q), q, common, opt, f.ws);
    EXPECT_FALSE(rt.converged);
    EXPECT_EQ(rt.criterion, StopCriterion::iterations);
  }
}

// Exact targets from the rest pose: the optimum is F = 0, which the step test recognises.
TEST(Ccd, ExactTargetsConvergeOnTheStepTest) {
  Fixture f;
  std::mt19937 rng(23);
  const Chain c = f.chain({"r_shoulder"}, {"r_elbow_lat", "r_elbow_med", "r_deltoid"});
  const auto truth = testing::random_q(f.s, f.dm, {"r_shoulder"}, 0.6, rng);
  const auto targets = f.targets_for(truth, {"r_elbow_lat", "r_elbow_med", "r_deltoid"});
  std::vector<double> q(f.dm.size(), 0.0);
  CcdOptions opt;
  opt.mode = MultiEffector::least_squares;
  const ChainReport r = solve_ccd(f.s, f.dm, c, targets, f.parent(c, q), q, SolverOptions{}, opt, f.ws);
  ASSERT_TRUE(r.converged) << stop_criterion_name(r.criterion);
  EXPECT_EQ(r.criterion, StopCriterion::step);
  EXPECT_LT(f.max_error(q, {"r_elbow_lat", "r_elbow_med", "r_deltoid"}, targets), 1e-6);
}

// A chain whose markers are all missing has nothing to solve: converged, no_data, untouched.
TEST(Ccd, AChainWithoutMarkersIsConvergedWithNoData) {
  Fixture f;
  const Chain c = f.chain(kShoulder, {"r_elbow_lat"});
  std::vector<Target> t{Target{Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN()), {}}};
  for (const auto mode : {Convergence::optimality, Convergence::tolerance}) {
    std::vector<double> q(f.dm.size(), 0.25);
    SolverOptions common;
    common.convergence = mode;
    const ChainReport r = solve_ccd(f.s, f.dm, c, t, f.parent(c, q), q, common, CcdOptions{}, f.ws);
    EXPECT_TRUE(r.converged);
    EXPECT_EQ(r.criterion, StopCriterion::no_data);
    EXPECT_EQ(r.iterations, 0);
    for (double v : q) EXPECT_EQ(v, 0.25);
  }
}

TEST(Ccd, DegenerateInputsGiveNoNaN) {
  Fixture f;
  // Target exactly at the glenohumeral centre; two coincident effectors (same site twice).
  const Chain c = f.chain(kShoulder, {"r_elbow_lat", "r_elbow_lat"});
  const Eigen::Vector3d gh = f.s.joint(f.s.joint_id("r_shoulder")).center;
  std::vector<Target> t{Target{gh, {}}, Target{gh, {}}};
  for (auto mode : {MultiEffector::averaging, MultiEffector::sequential, MultiEffector::state_averaging}) {
    std::vector<double> q(f.dm.size(), 0.0);
    SolverOptions common;
    CcdOptions opt;
    opt.mode = mode;
    common.max_iterations = 30;
    const ChainReport r = solve_ccd(f.s, f.dm, c, t, f.parent(c, q), q, common, opt, f.ws);
    for (double v : q) EXPECT_TRUE(std::isfinite(v));
    EXPECT_TRUE(std::isfinite(r.residual_m[0]));
  }
}

TEST(Ccd, ZeroLengthSegmentGivesNoNaN) {
  // A joint whose centre coincides with its child's, and an effector Site at a joint centre.
  model::SkeletonBuilder b;
  b.add_joint(model::Joint{.name = "HumanoidRoot", .center = {0, 1, 0}});
  b.add_joint(model::Joint{.name = "a", .center = {0, 1.5, 0}}, std::string_view("HumanoidRoot"));
  b.add_joint(model::Joint{.name = "b", .center = {0, 1.5, 0}}, std::string_view("a"));
  b.add_site(model::Site{.name = "tip", .position = {0, 1.5, 0}}, "b");
  b.add_site(model::Site{.name = "end", .position = {0, 1.2, 0}}, "b");
  const model::Skeleton s = std::move(b).build();
  const DofModel dm = DofModel::uniform(s);
  CcdWorkspace ws;
  ws.resize(s, dm);
  const Chain c = make_chain(s, dm, "z", {s.joint_id("a"), s.joint_id("b")},
                             {EndEffector{s.site_id("tip"), 1, "tip"}, EndEffector{s.site_id("end"), 1, "end"}});
  std::vector<Target> t{Target{Eigen::Vector3d(0.3, 1.6, 0.2), {}}, Target{Eigen::Vector3d(0.2, 1.7, 0.0), {}}};
  std::vector<double> q(dm.size(), 0.0);
  ParentFrame pf;
  pf.rotation.setIdentity();
  pf.position = s.joint(s.root()).center;
  pf.center = s.joint(s.root()).center;
  SolverOptions common;
  CcdOptions opt;
  common.max_iterations = 20;
  const ChainReport r = solve_ccd(s, dm, c, t, pf, q, common, opt, ws);
  for (double v : q) EXPECT_TRUE(std::isfinite(v));
  EXPECT_TRUE(std::isfinite(r.residual_m[0]));
  EXPECT_TRUE(std::isfinite(r.residual_m[1]));
}

TEST(Ccd, InactiveTargetsAreLeftOut) {
  Fixture f;
  std::mt19937 rng(9);
  const std::vector<std::string> ees = {"r_elbow_lat", "r_elbow_med"};
  const Chain c = f.chain(kShoulder, ees);
  const auto truth = testing::random_q(f.s, f.dm, kShoulder, 0.5, rng);
  auto targets = f.targets_for(truth, ees);
  targets[1].position.setConstant(std::numeric_limits<double>::quiet_NaN());
  std::vector<double> q(f.dm.size(), 0.0);
  const ChainReport r = solve_ccd(f.s, f.dm, c, targets, f.parent(c, q), q, SolverOptions{}, CcdOptions{}, f.ws);
  EXPECT_TRUE(r.converged);
  EXPECT_TRUE(std::isnan(r.residual_m[1]));
  EXPECT_LE(r.residual_m[0], 0.02);
}

TEST(Ccd, LimitsAreNeverExceeded) {
  Fixture f;
  std::vector<anatomy::JointDofSpec> specs;
  for (const auto& j : kShoulder) {
    anatomy::JointDofSpec sp;
    sp.joint = j;
    sp.sequence = "xyz";
    for (auto& l : sp.limits) l = anatomy::Range{-0.2, 0.3};
    specs.push_back(sp);
  }
  f.dm = anatomy::DofModelBuilder(f.s, specs).build();
  f.ws.resize(f.s, f.dm);
  std::mt19937 rng(13);
  const std::vector<std::string> ees = {"r_elbow_lat", "r_deltoid"};
  const Chain c = f.chain(kShoulder, ees);
  for (auto stage : {LimitStage::before_averaging, LimitStage::after_averaging}) {
    for (int trial = 0; trial < 30; ++trial) {
      const auto truth = testing::random_q(f.s, f.dm, kShoulder, 1.0, rng);
      const auto targets = f.targets_for(truth, ees);
      std::vector<double> q(f.dm.size(), 0.0);
      SolverOptions common;
      CcdOptions opt;
      opt.limit_stage = stage;
      common.max_iterations = 100;
      solve_ccd(f.s, f.dm, c, targets, f.parent(c, q), q, common, opt, f.ws);
      for (auto d : c.dofs) {
        EXPECT_GE(q[static_cast<std::size_t>(d.value)], -0.2 - 1e-12);
        EXPECT_LE(q[static_cast<std::size_t>(d.value)], 0.3 + 1e-12);
      }
    }
  }
}

TEST(Ccd, OrientationTargetIsReached) {
  Fixture f;
  std::mt19937 rng(17);
  const Chain c = f.chain(kShoulder, {"r_elbow_lat"});
  int ok = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const auto truth = testing::random_q(f.s, f.dm, {"r_shoulder"}, 0.6, rng);
    auto targets = f.targets_for(truth, {"r_elbow_lat"});
    targets[0].orientation = f.fk.joint_rotation[static_cast<std::size_t>(f.s.joint_id("r_shoulder").value)];
    std::vector<double> q(f.dm.size(), 0.0);
    SolverOptions common;
    CcdOptions opt;
    common.orientation_weight = 0.05;  // metres² per unit of orientation mismatch
    common.tolerance_m = 1e-4;
    common.max_iterations = 3000;
    solve_ccd(f.s, f.dm, c, targets, f.parent(c, q), q, common, opt, f.ws);
    Pose pose(f.s);
    f.dm.to_pose(q, pose);
    model::forward_kinematics(f.s, pose, f.fk);
    const Eigen::Matrix3d got = f.fk.joint_rotation[static_cast<std::size_t>(f.s.joint_id("r_shoulder").value)];
    const double ang = Eigen::AngleAxisd(got.transpose() * *targets[0].orientation).angle();
    if (ang < 0.05) ++ok;
  }
  // Position alone leaves the humerus free to spin about the effector; with w_o it matches.
  EXPECT_GE(ok, 18);
}

}  // namespace
}  // namespace rameno::ik
