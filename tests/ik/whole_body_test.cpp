#include "rameno/ik/whole_body.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>
#include <random>

#include "ik/test_arm.hpp"
#include "rameno/ik/trial_solver.hpp"

namespace rameno::ik {
namespace {

const std::vector<std::string> kArmMarkers = {"r_pelvis",    "l_pelvis",    "sacrum_cra",  "vt1",
                                              "r_acromion",  "r_deltoid",   "r_elbow_lat", "r_elbow_med",
                                              "r_wrist_rad", "r_wrist_uln", "r_hand"};

// One posture of the test arm, its markers by forward kinematics, and a plan over them.
struct ArmFrame {
  model::Skeleton s = testing::test_arm();
  anatomy::DofModel dm;
  std::vector<double> truth;
  mocap::MarkerTrial trial;

  // `elbow_hinge`: the elbow only flexes (one DOF), as the anatomical model has it; else it turns
  // about all three axes.
  explicit ArmFrame(const std::vector<std::string>& markers = kArmMarkers, bool elbow_hinge = false) {
    anatomy::JointDofSpec hinge;
    hinge.joint = "r_elbow";
    hinge.sequence = "x";
    dm = elbow_hinge ? anatomy::DofModelBuilder(s, {hinge}).build() : anatomy::DofModel::uniform(s);
    truth.assign(dm.size(), 0.0);
    auto set = [&](const char* j, const char* a, double v) {
      if (const auto d = dm.find(s, j, a)) truth[static_cast<std::size_t>(d->value)] = v;
    };
    set("r_shoulder", "z", -0.9);
    set("r_shoulder", "x", 0.4);
    set("r_shoulder", "y", 0.5);
    set("r_sternoclavicular", "z", -0.08);
    set("r_elbow", "x", 0.7);
    set("r_elbow", "y", 0.3);
    set("vt1", "x", 0.05);
    trial.format = "synthetic";
    trial.rate_hz = 100.0;
    trial.marker_names = markers;
    trial.resize(1, markers.size());
    trial.frame_numbers[0] = 1;
    model::Pose pose(s);
    model::KinematicsWorkspace fk(s);
    dm.to_pose(truth, pose);
    model::forward_kinematics(s, pose, fk);
    for (std::size_t m = 0; m < markers.size(); ++m)
      trial.at(0, m) = fk.site_position[static_cast<std::size_t>(s.site_id(markers[m]).value)];
  }

  [[nodiscard]] Plan plan() const {
    std::vector<BoundMarker> b;
    const std::vector<std::string> root = {"r_pelvis", "l_pelvis", "sacrum_cra"};
    for (std::size_t m = 0; m < trial.marker_names.size(); ++m) {
      const std::string& n = trial.marker_names[m];
      b.push_back(BoundMarker{m, s.site_id(n), 1.0, n, std::find(root.begin(), root.end(), n) != root.end()});
    }
    return make_plan(s, dm, b, plan_chains(s, dm, b), PlacementMethod::rigid, trial.marker_names);
  }
};

// F(q) = ½ Σ |p_i(q) − x_i|² over the problem's markers, computed independently of the solver.
double cost(const ArmFrame& a, const WholeBody& wb, const Plan& plan, const std::vector<double>& q) {
  model::Pose pose(a.s);
  model::KinematicsWorkspace fk(a.s);
  a.dm.to_pose(q, pose);
  model::forward_kinematics(a.s, pose, fk);
  double f = 0.0;
  for (std::size_t m = 0; m < wb.markers().size(); ++m) {
    const Eigen::Vector3d& x = a.trial.at(0, plan.markers[wb.markers()[m]].marker);
    f += 0.5 * (fk.site_position[static_cast<std::size_t>(wb.site(m).value)] - x).squaredNorm();
  }
  return f;
}

std::vector<Eigen::Vector3d> targets_of(const ArmFrame& a, const WholeBody& wb, const Plan& plan) {
  std::vector<Eigen::Vector3d> t;
  for (const auto b : wb.markers()) t.push_back(a.trial.at(0, plan.markers[b].marker));
  return t;
}

SolverOptions free_options() {
  SolverOptions c;
  c.limits = false;
  c.stiffness = false;
  return c;
}

TEST(WholeBody, EachMarkerMovesWithEveryDofAboveIt) {
  const ArmFrame a;
  const Plan plan = a.plan();
  const WholeBody wb(a.s, a.dm, plan);
  ASSERT_FALSE(wb.markers().empty());
  for (std::size_t m = 0; m < wb.markers().size(); ++m) {
    const model::JointId carrier = a.s.site(wb.site(m)).joint;
    std::size_t expected = 0;
    for (std::size_t k = 0; k < wb.dofs().size(); ++k) expected += a.s.is_ancestor(wb.dof_joint(k), carrier) ? 1 : 0;
    EXPECT_EQ(wb.columns_of(m).size(), expected) << a.s.site(wb.site(m)).name;
  }
  // The hand marker is moved by the shoulder's DOFs too: the chain-by-chain solve never lets it.
  const auto hand = std::find_if(wb.markers().begin(), wb.markers().end(),
                                 [&](std::size_t b) { return plan.markers[b].label == "r_hand"; });
  ASSERT_NE(hand, wb.markers().end());
  const auto cols = wb.columns_of(static_cast<std::size_t>(hand - wb.markers().begin()));
  const auto gh = a.dm.find(a.s, "r_shoulder", "x");
  EXPECT_NE(std::find(cols.begin(), cols.end(), wb.column_of(*gh)), cols.end());
}

TEST(WholeBody, ExactMarkersAreReachedFromRest) {
  const ArmFrame a;
  const Plan plan = a.plan();
  const WholeBody wb(a.s, a.dm, plan);
  WholeBodyWorkspace ws(a.s, a.dm, wb);
  std::vector<double> q(a.dm.size(), 0.0);
  const auto t = targets_of(a, wb, plan);
  const WholeBodyReport r = solve_whole_body(a.s, a.dm, wb, t, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(), q,
                                             free_options(), WholeBodyOptions{}, ws);
  EXPECT_TRUE(r.converged()) << stop_criterion_name(r.criterion);
  EXPECT_LT(r.marker_rms_m, 1e-7);
  EXPECT_LT(cost(a, wb, plan, q), 1e-13);
}

TEST(WholeBody, NoisyMarkersEndAtALocalMinimumOfTheCost) {
  ArmFrame a;
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.003);
  for (std::size_t m = 3; m < a.trial.marker_names.size(); ++m)
    a.trial.at(0, m) += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
  const Plan plan = a.plan();
  const WholeBody wb(a.s, a.dm, plan);
  WholeBodyWorkspace ws(a.s, a.dm, wb);
  std::vector<double> q = a.truth;
  const auto t = targets_of(a, wb, plan);
  const WholeBodyReport r = solve_whole_body(a.s, a.dm, wb, t, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(), q,
                                             free_options(), WholeBodyOptions{}, ws);
  ASSERT_TRUE(r.converged()) << stop_criterion_name(r.criterion);
  const double f0 = cost(a, wb, plan, q);
  EXPECT_NEAR(r.cost, f0, 1e-12);
  // Optimality from theory: no DOF can be nudged either way to a lower cost, and the central
  // finite-difference gradient vanishes.
  for (std::size_t k = 0; k < wb.dofs().size(); ++k) {
    const auto d = static_cast<std::size_t>(wb.dofs()[k].value);
    for (const double h : {1e-4, -1e-4}) {
      std::vector<double> p = q;
      p[d] += h;
      EXPECT_GE(cost(a, wb, plan, p), f0 - 1e-15) << a.dm.label(a.s, wb.dofs()[k]) << " by " << h;
    }
    std::vector<double> up = q, down = q;
    up[d] += 1e-6;
    down[d] -= 1e-6;
    EXPECT_NEAR((cost(a, wb, plan, up) - cost(a, wb, plan, down)) / 2e-6, 0.0, 1e-8) << a.dm.label(a.s, wb.dofs()[k]);
  }
}

TEST(WholeBody, LimitsHoldAndTheSolutionIsOptimalWithinThem) {
  const ArmFrame a;
  const Plan plan = a.plan();
  // Elbow flexion capped below the truth (0.7 rad): the optimum sits on the cap.
  anatomy::JointDofSpec spec;
  spec.joint = "r_elbow";
  spec.limits[0] = anatomy::Range{-0.2, 0.4};
  const anatomy::DofModel dm = anatomy::DofModelBuilder(a.s, {spec}).build();
  const auto elbow = *dm.find(a.s, "r_elbow", "x");
  ASSERT_EQ(dm.size(), a.dm.size());
  const WholeBody wb(a.s, dm, plan);
  WholeBodyWorkspace ws(a.s, dm, wb);
  std::vector<double> q(dm.size(), 0.0);
  SolverOptions c = free_options();
  c.limits = true;
  const auto t = targets_of(a, wb, plan);
  const WholeBodyReport r =
      solve_whole_body(a.s, dm, wb, t, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(), q, c, WholeBodyOptions{}, ws);
  EXPECT_TRUE(r.converged()) << stop_criterion_name(r.criterion);
  EXPECT_NEAR(q[static_cast<std::size_t>(elbow.value)], 0.4, 1e-12);
  EXPECT_GT(r.marker_rms_m, 1e-3);  // the capped elbow cannot reach the forearm markers
}

TEST(WholeBody, ARobustLossKeepsAGhostMarkerFromMovingTheArm) {
  ArmFrame a;
  const std::size_t ghost = 8;  // r_wrist_rad
  ASSERT_EQ(a.trial.marker_names[ghost], "r_wrist_rad");
  a.trial.at(0, ghost) += Eigen::Vector3d(0.0, 0.4, 0.3);
  const Plan plan = a.plan();
  const WholeBody wb(a.s, a.dm, plan);
  const auto t = targets_of(a, wb, plan);
  // From a warm start 0.1 rad off in every DOF, as the previous frame gives it in a trial. The
  // measure: how far the other markers end from their (exact) targets.
  auto solve = [&](RobustLoss loss) {
    WholeBodyWorkspace ws(a.s, a.dm, wb);
    std::vector<double> q = a.truth;
    for (const auto d : wb.dofs()) q[static_cast<std::size_t>(d.value)] += 0.1;
    WholeBodyOptions o;
    o.loss = loss;
    o.loss_scale_m = 0.01;
    const auto r =
        solve_whole_body(a.s, a.dm, wb, t, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(), q, free_options(), o, ws);
    EXPECT_TRUE(r.converged()) << robust_loss_name(loss) << ": " << stop_criterion_name(r.criterion);
    double worst = 0.0;
    for (std::size_t m = 0; m < wb.markers().size(); ++m)
      if (plan.markers[wb.markers()[m]].marker != ghost) worst = std::max(worst, ws.residual[m].norm());
    return worst;
  };
  const double plain = solve(RobustLoss::none), huber = solve(RobustLoss::huber), cauchy = solve(RobustLoss::cauchy);
  // Cauchy's pull of a marker r off is k²/r for r ≫ k: 0.2 mm at 0.5 m, against the plain pull of
  // 0.5 m; what is left moves the clean markers by about a millimetre.
  EXPECT_GT(plain, 0.02);
  EXPECT_LT(cauchy, 0.002);
  EXPECT_LT(cauchy, plain / 10.0);
  EXPECT_LT(huber, plain / 2.0);
}

TEST(WholeBody, ForearmMarkersInformTheHumerusTwistThatChainsCannot) {
  // With one humerus marker (the lateral epicondyle) the humerus's twist about the line from the
  // GH centre to it, its long axis, is left to the forearm's markers through the elbow's hinge,
  // which only the whole-body solve lets inform it. Chain by chain, the humerus chain picks a
  // twist from its one marker alone and the hinged forearm cannot make up for it.
  const std::vector<std::string> markers = {"r_pelvis",    "l_pelvis",    "sacrum_cra",  "vt1",   "r_acromion",
                                            "r_elbow_lat", "r_wrist_rad", "r_wrist_uln", "r_hand"};
  const ArmFrame a(markers, /*elbow_hinge=*/true);
  const Plan plan = a.plan();
  TrialSolveOptions o;
  o.common.limits = false;
  o.common.stiffness = false;
  o.common.tolerance_m = 1e-6;
  o.solver = SolverKind::dls;
  const TrialSolution chains = solve_trial(a.s, a.dm, plan, a.trial, o);
  o.solver = SolverKind::lm;
  const TrialSolution joint = solve_trial(a.s, a.dm, plan, a.trial, o);
  auto worst_marker = [](const TrialSolution& sol) {
    double w = 0.0;
    for (const double e : sol.marker_error_m) w = std::max(w, e);
    return w;
  };
  // The humerus's orientation error against the truth: the angle of R_solved R_trueᵀ of r_shoulder.
  auto humerus_error = [&](const TrialSolution& sol) {
    model::Pose solved(a.s), truth(a.s);
    model::KinematicsWorkspace fs(a.s), ft(a.s);
    const std::vector<double> q(sol.q_of(0).begin(), sol.q_of(0).end());
    a.dm.to_pose(q, solved);
    a.dm.to_pose(a.truth, truth);
    solved.root_rotation = sol.placement[0].rotation;
    solved.root_translation = sol.placement[0].translation;
    model::forward_kinematics(a.s, solved, fs);
    model::forward_kinematics(a.s, truth, ft);
    const auto h = static_cast<std::size_t>(a.s.joint_id("r_shoulder").value);
    return Eigen::AngleAxisd(fs.joint_rotation[h] * ft.joint_rotation[h].transpose()).angle();
  };
  EXPECT_TRUE(joint.frames[0].converged) << stop_criterion_name(joint.frames[0].criterion);
  EXPECT_LT(worst_marker(joint), 1e-6);
  // The girdle (SC, AC) may still turn about the humerus markers' line with the exact markers, so
  // the humerus is not pinned exactly; its orientation error shrinks five-fold or more (measured 13.5° -> 2.1°).
  std::cout << "humerus orientation error: chains " << humerus_error(chains) << " rad, whole body " << humerus_error(joint) << " rad\n";
  EXPECT_GT(humerus_error(chains), 0.1);
  EXPECT_LT(humerus_error(joint), humerus_error(chains) / 5.0);
}

}  // namespace
}  // namespace rameno::ik
