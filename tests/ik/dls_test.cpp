#include "rameno/ik/dls.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <atomic>
#include <cmath>
#include <random>

#include "ik/test_arm.hpp"
#include "rameno/anatomy/defaults.hpp"
#include "rameno/model/pose.hpp"

namespace rameno::ik {
namespace {

using anatomy::DofModel;

const std::vector<std::string> kShoulder = {"r_sternoclavicular", "r_acromioclavicular", "r_shoulder"};
const std::vector<std::string> kHumerus = {"r_deltoid", "r_elbow_lat", "r_elbow_med"};

struct Fixture {
  model::Skeleton s = testing::test_arm();
  DofModel dm;
  model::KinematicsWorkspace fk{s};
  DlsWorkspace ws;
  explicit Fixture(DofModel m) : dm(std::move(m)) { ws.resize(s, dm); }
  Fixture() : Fixture(DofModel::uniform(testing::test_arm(), "xyz")) {}

  std::vector<Target> targets_for(const std::vector<double>& q, const std::vector<std::string>& sites) {
    return testing::site_targets(s, dm, fk, q, sites);
  }
  Chain chain(const std::vector<std::string>& joints, const std::vector<std::string>& sites) {
    return testing::named_chain(s, dm, joints, sites);
  }
  ParentFrame parent(const Chain& c) { return testing::rest_parent(s, fk, c); }
  // Distance of each effector from its target by an independent full forward-kinematics pass.
  double max_error(const std::vector<double>& q, const std::vector<std::string>& sites, const std::vector<Target>& t) {
    model::Pose pose(s);
    dm.to_pose(q, pose);
    model::forward_kinematics(s, pose, fk);
    double m = 0;
    for (std::size_t i = 0; i < sites.size(); ++i)
      m = std::max(m, (fk.site_position[static_cast<std::size_t>(s.site_id(sites[i]).value)] - t[i].position).norm());
    return m;
  }
};

// The thesis's test with a tight tolerance: exact targets, "converged" = within tol.
SolverOptions tight(double tol = 1e-3) {
  SolverOptions o;
  o.convergence = Convergence::tolerance;
  o.tolerance_m = tol;
  o.max_iterations = 500;
  return o;
}

TEST(SolverKind, ParsesItsNames) {
  EXPECT_EQ(parse_solver_kind("dls"), SolverKind::dls);
  EXPECT_EQ(parse_solver_kind("jt"), SolverKind::jt);
  EXPECT_EQ(parse_solver_kind("ccd"), SolverKind::ccd);
  EXPECT_FALSE(parse_solver_kind("DLS2"));
  EXPECT_EQ(solver_kind_name(SolverKind::jt), "jt");
}

TEST(Dls, SingleEffectorConvergesOnRandomReachableTargets) {
  Fixture f;
  std::mt19937 rng(11);
  for (const std::string ee : {"r_deltoid", "r_elbow_lat", "r_elbow_med"}) {
    const Chain c = f.chain(kShoulder, {ee});
    const ParentFrame p = f.parent(c);
    for (int i = 0; i < 20; ++i) {
      const auto truth = testing::random_q(f.s, f.dm, kShoulder, 0.8, rng);
      const auto t = f.targets_for(truth, {ee});
      std::vector<double> q(f.dm.size(), 0.0);
      const ChainReport r = solve_dls(f.s, f.dm, c, t, p, q, tight(), DlsOptions{}, f.ws);
      EXPECT_TRUE(r.converged) << ee << " target " << i;
      EXPECT_LE(f.max_error(q, {ee}, t), 1e-3 + 1e-12) << ee << " target " << i;
      EXPECT_NEAR(r.residual_m[0], f.max_error(q, {ee}, t), 1e-12);
    }
  }
}

TEST(Dls, SeveralEffectorsConvergeOnRandomReachableTargets) {
  Fixture f;
  std::mt19937 rng(5);
  const std::vector<std::string> joints = {"r_sternoclavicular", "r_acromioclavicular", "r_shoulder", "r_elbow"};
  const std::vector<std::string> sites = {"r_deltoid", "r_elbow_lat", "r_elbow_med", "r_wrist_rad", "r_wrist_uln"};
  const Chain c = f.chain(joints, sites);
  const ParentFrame p = f.parent(c);
  int converged = 0;
  for (int i = 0; i < 30; ++i) {
    const auto truth = testing::random_q(f.s, f.dm, joints, 0.7, rng);
    const auto t = f.targets_for(truth, sites);
    std::vector<double> q(f.dm.size(), 0.0);
    const ChainReport r = solve_dls(f.s, f.dm, c, t, p, q, tight(), DlsOptions{}, f.ws);
    if (r.converged) {
      ++converged;
      EXPECT_LE(f.max_error(q, sites, t), 1e-3 + 1e-12);
    }
  }
  // Every target is reachable; a local minimum may catch a rare random posture far from rest.
  EXPECT_GE(converged, 28);
}

TEST(Dls, TransposeMethodConvergesToo) {
  Fixture f;
  std::mt19937 rng(2);
  const Chain c = f.chain(kShoulder, kHumerus);
  const ParentFrame p = f.parent(c);
  for (int i = 0; i < 10; ++i) {
    const auto truth = testing::random_q(f.s, f.dm, kShoulder, 0.5, rng);
    const auto t = f.targets_for(truth, kHumerus);
    std::vector<double> q(f.dm.size(), 0.0);
    SolverOptions common = tight(5e-3);
    common.max_iterations = 5000;
    DlsOptions o;
    o.transpose = true;
    const ChainReport r = solve_dls(f.s, f.dm, c, t, p, q, common, o, f.ws);
    EXPECT_TRUE(r.converged) << i;
    EXPECT_LE(f.max_error(q, kHumerus, t), 5e-3 + 1e-12);
  }
}

// The arm hangs straight (shoulder, elbow and wrist nearly on one line) and the target lies
// further along that line than the arm reaches: the Jacobian is singular there.
TEST(Dls, StretchedArmTowardsAnUnreachableTargetDoesNotBlowUp) {
  Fixture f;
  const std::vector<std::string> joints = {"r_shoulder", "r_elbow"};
  const Chain c = f.chain(joints, {"r_hand"});
  const ParentFrame p = f.parent(c);
  std::vector<double> q(f.dm.size(), 0.0);
  const auto rest = f.targets_for(q, {"r_hand"});
  const Eigen::Vector3d gh = f.s.joints()[static_cast<std::size_t>(f.s.joint_id("r_shoulder").value)].center;
  std::vector<Target> t = rest;
  t[0].position = gh + 3.0 * (rest[0].position - gh);  // three arm lengths away, straight on
  for (const double damping : {0.02, 0.0}) {
    std::fill(q.begin(), q.end(), 0.0);
    SolverOptions common = tight();
    common.max_iterations = 1;
    DlsOptions o;
    o.damping_max = damping;
    double last = f.max_error(q, {"r_hand"}, t);
    for (int it = 0; it < 100; ++it) {
      const std::vector<double> before = q;
      (void)solve_dls(f.s, f.dm, c, t, p, q, common, o, f.ws);
      for (std::size_t d = 0; d < q.size(); ++d) {
        ASSERT_TRUE(std::isfinite(q[d]));
        EXPECT_LE(std::abs(q[d] - before[d]), o.max_step_rad + 1e-12) << "damping " << damping << " iteration " << it;
      }
      const double err = f.max_error(q, {"r_hand"}, t);
      EXPECT_LE(err, last + 1e-12) << "damping " << damping << " iteration " << it;
      last = err;
    }
    // The best it can do is the arm pointing at the target: the distance minus the arm's length.
    const double reach = (rest[0].position - gh).norm();
    EXPECT_NEAR(last, (t[0].position - gh).norm() - reach, 0.01 * reach);
  }
}

DofModel limited_model(const model::Skeleton& s, double shoulder_limit) { return testing::limited_girdle(s, shoulder_limit); }

// Every DOF stays inside its range after every single iteration, and the error still decreases.
TEST(Dls, ActiveSetClampingNeverLeavesALimitViolated) {
  model::Skeleton s = testing::test_arm();
  Fixture f(limited_model(s, 0.4));
  std::mt19937 rng(9);
  const Chain c = f.chain(kShoulder, kHumerus);
  const ParentFrame p = f.parent(c);
  int at_limit = 0;
  for (int i = 0; i < 10; ++i) {
    const auto truth = testing::random_q(f.s, f.dm, kShoulder, 1.2, rng);  // mostly beyond the limits
    const auto t = f.targets_for(truth, kHumerus);
    std::vector<double> q(f.dm.size(), 0.0);
    SolverOptions common = tight();
    common.max_iterations = 1;
    auto sum_sq = [&] {
      double sum = 0.0;
      model::Pose pose(f.s);
      f.dm.to_pose(q, pose);
      model::forward_kinematics(f.s, pose, f.fk);
      for (std::size_t e = 0; e < kHumerus.size(); ++e)
        sum += (f.fk.site_position[static_cast<std::size_t>(f.s.site_id(kHumerus[e]).value)] - t[e].position).squaredNorm();
      return sum;
    };
    double last = sum_sq();
    for (int it = 0; it < 200; ++it) {
      (void)solve_dls(f.s, f.dm, c, t, p, q, common, DlsOptions{}, f.ws);
      for (auto d : c.dofs) {
        const anatomy::Range r = f.dm.range(d, q);
        ASSERT_GE(q[static_cast<std::size_t>(d.value)], r.lower - 1e-12);
        ASSERT_LE(q[static_cast<std::size_t>(d.value)], r.upper + 1e-12);
      }
      // The sum of squared effector errors never increases (the largest one may trade with others).
      const double err = sum_sq();
      EXPECT_LE(err, last * (1 + 1e-9) + 1e-18) << "target " << i << " iteration " << it;
      last = err;
    }
    for (auto d : c.dofs) {
      const anatomy::Range r = f.dm.range(d, q);
      const double v = q[static_cast<std::size_t>(d.value)];
      if (std::abs(v - r.lower) < 1e-9 || std::abs(v - r.upper) < 1e-9) ++at_limit;
    }
  }
  EXPECT_GT(at_limit, 0);  // the limits did bind
}

TEST(Dls, AClampedDofIsReleasedWhenTheTargetMovesBack) {
  model::Skeleton s = testing::test_arm();
  Fixture f(limited_model(s, 0.5));
  const Chain c = f.chain(kShoulder, kHumerus);
  const ParentFrame p = f.parent(c);
  const auto gh_z = static_cast<std::size_t>(f.dm.find(f.s, "r_shoulder", "z")->value);
  std::vector<double> beyond(f.dm.size(), 0.0), inside(f.dm.size(), 0.0);
  beyond[gh_z] = -1.0;  // abduction twice the limit
  inside[gh_z] = -0.2;
  std::vector<double> q(f.dm.size(), 0.0);
  (void)solve_dls(f.s, f.dm, c, f.targets_for(beyond, kHumerus), p, q, tight(), DlsOptions{}, f.ws);
  EXPECT_NEAR(q[gh_z], -0.5, 1e-12);  // on its limit
  const auto back = f.targets_for(inside, kHumerus);
  const ChainReport r = solve_dls(f.s, f.dm, c, back, p, q, tight(), DlsOptions{}, f.ws);
  EXPECT_TRUE(r.converged);
  EXPECT_GT(q[gh_z], -0.5 + 0.1);  // released and well inside
  EXPECT_LE(f.max_error(q, kHumerus, back), 1e-3 + 1e-12);
}

// A stiffness model that fixes one DOF (stiffness 0) and counts its evaluations.
class FixOne final : public anatomy::StiffnessModel {
 public:
  explicit FixOne(anatomy::DofIndex fixed) : fixed_(fixed) {}
  double evaluate(anatomy::DofIndex d, std::span<const double>) const override {
    calls.fetch_add(1, std::memory_order_relaxed);
    return d == fixed_ ? 0.0 : 1.0;
  }
  mutable std::atomic<long> calls{0};

 private:
  anatomy::DofIndex fixed_;
};

TEST(Dls, StiffnessZeroKeepsADofFixedAndIsEvaluatedEveryStep) {
  Fixture f;
  const auto fixed = *f.dm.find(f.s, "r_shoulder", "x");
  auto model = std::make_shared<FixOne>(fixed);
  f.dm = anatomy::DofModelBuilder(f.dm).set_stiffness_model(model).build();
  std::mt19937 rng(4);
  const Chain c = f.chain(kShoulder, kHumerus);
  const ParentFrame p = f.parent(c);
  for (int i = 0; i < 10; ++i) {
    const auto truth = testing::random_q(f.s, f.dm, kShoulder, 0.5, rng);
    std::vector<double> q(f.dm.size(), 0.0);
    q[static_cast<std::size_t>(fixed.value)] = 0.123;
    model->calls = 0;
    const ChainReport r = solve_dls(f.s, f.dm, c, f.targets_for(truth, kHumerus), p, q, tight(), DlsOptions{}, f.ws);
    EXPECT_EQ(q[static_cast<std::size_t>(fixed.value)], 0.123);
    EXPECT_GE(model->calls.load(), static_cast<long>(r.iterations) * static_cast<long>(c.dofs.size()));
  }
}

// The ISB frames of the test arm: its rest pose has the segments' anatomical axes along the
// model's (anatomy/defaults.hpp), the thorax carried by vt1.
anatomy::IsbShoulderFrames test_arm_frames(const model::Skeleton& s) {
  anatomy::IsbShoulderFrames f;
  f.thorax = s.joint_id("vt1");
  f.clavicle = s.joint_id("r_sternoclavicular");
  f.scapula = s.joint_id("r_acromioclavicular");
  f.humerus = s.joint_id("r_shoulder");
  const Eigen::Matrix3d isb = anatomy::isb_rest_frame(anatomy::Side::right);
  f.thorax_rest = f.clavicle_rest = f.scapula_rest = f.humerus_rest = isb;
  return f;
}

// How far the girdle is from the rhythm at posture q: |e_cl| + |e_sc| of the task (radians).
double rhythm_distance(const Fixture& f, const RhythmTask& task, const Chain& c, const ParentFrame& p,
                       const std::vector<double>& q) {
  ChainFrames fr;
  fr.resize(f.s, f.dm);
  update_chain_frames(f.s, f.dm, c, p, q, fr);
  Eigen::Vector3d ec, es;
  auto rot = [&](model::JointId j) { return fr.joint_rotation[static_cast<std::size_t>(j.value)]; };
  task.errors(p.rotation, rot(task.frames().clavicle), rot(task.frames().scapula), rot(task.frames().humerus), ec, es);
  return ec.norm() + es.norm();
}

TEST(Dls, RhythmTaskMovesTheGirdleTowardsTheRegressionWithinTolerance) {
  Fixture f;
  const RhythmTask task(test_arm_frames(f.s), anatomy::RhythmModel::combined);
  const Chain c = f.chain(kShoulder, kHumerus);
  const ParentFrame p = f.parent(c);
  std::vector<double> truth(f.dm.size(), 0.0);
  truth[static_cast<std::size_t>(f.dm.find(f.s, "r_shoulder", "z")->value)] = -1.4;  // 80° of abduction
  const auto t = f.targets_for(truth, kHumerus);
  const auto girdle_error = [&](const std::vector<double>& q) { return rhythm_distance(f, task, c, p, q); };
  const SolverOptions common = tight(5e-3);
  DlsOptions o;
  o.rhythm_weight = 0.5;
  std::vector<double> with = truth, without = truth;
  const double before = girdle_error(truth);
  ASSERT_GT(before, 0.1);  // the regression wants the girdle elevated at 80°
  for (int frame = 0; frame < 30; ++frame) {  // the same target over warm-started frames
    const ChainReport r = solve_dls(f.s, f.dm, c, t, p, with, common, o, f.ws, &task);
    EXPECT_TRUE(r.converged);
    EXPECT_LE(f.max_error(with, kHumerus, t), common.tolerance_m + 1e-12);
  }
  DlsOptions plain = o;
  plain.rhythm_weight = 0.0;
  (void)solve_dls(f.s, f.dm, c, t, p, without, common, plain, f.ws, &task);
  EXPECT_NEAR(girdle_error(without), before, 1e-12);  // without the task nothing moves
  EXPECT_LT(girdle_error(with), 0.7 * before);
}

// Noisy markers of a rigid humerus turned about the GH centre, a tolerance below the noise: the
// optimality test stops at Kabsch's rotation (the least-squares optimum from theory, test_arm.hpp)
// where the gradient vanishes by finite differences; the thesis's tolerance test never holds.
TEST(Dls, NoisyTargetsConvergeAtTheOptimumUnlessTheToleranceTestIsAsked) {
  Fixture f;
  const Chain c = f.chain({"r_shoulder"}, kHumerus);
  const ParentFrame p = f.parent(c);
  const Eigen::Vector3d gh = f.s.joint(f.s.joint_id("r_shoulder")).center;
  std::mt19937 rng(31);
  std::normal_distribution<double> noise(0.0, 0.003);
  auto sum_sq = [&](const std::vector<double>& q, const std::vector<Target>& t) {
    model::Pose pose(f.s);
    f.dm.to_pose(q, pose);
    model::forward_kinematics(f.s, pose, f.fk);
    double sum = 0;
    for (std::size_t i = 0; i < kHumerus.size(); ++i)
      sum += (f.fk.site_position[static_cast<std::size_t>(f.s.site_id(kHumerus[i]).value)] - t[i].position).squaredNorm();
    return sum;
  };
  for (const bool transpose : {false, true}) {
    for (int i = 0; i < 10; ++i) {
      auto t = f.targets_for(testing::random_q(f.s, f.dm, {"r_shoulder"}, 0.8, rng), kHumerus);
      std::vector<Eigen::Vector3d> rest, x;
      for (std::size_t e = 0; e < t.size(); ++e) {
        t[e].position += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
        rest.push_back(f.s.site(f.s.site_id(kHumerus[e])).position);
        x.push_back(t[e].position);
      }
      double optimum = 0.0;
      const Eigen::Matrix3d best = testing::best_rotation_about(gh, rest, x, &optimum);
      ASSERT_GT(optimum, 3e-8);  // no posture brings every marker within 0.1 mm
      SolverOptions common;
      common.tolerance_m = 1e-4;
      common.max_iterations = 2000;
      DlsOptions o;
      o.transpose = transpose;
      std::vector<double> q(f.dm.size(), 0.0);
      const ChainReport r = solve_dls(f.s, f.dm, c, t, p, q, common, o, f.ws);
      ASSERT_TRUE(r.converged) << (transpose ? "jt " : "dls ") << i << ": " << stop_criterion_name(r.criterion);
      EXPECT_LT(r.iterations, common.max_iterations);
      const double got = sum_sq(q, t);
      EXPECT_GE(got, optimum * (1 - 1e-9)) << "below the theoretical optimum";
      // DLS converges fast near the optimum. The transpose method converges linearly, by a factor
      // r per step, which leaves F − F* ≈ ΔF r / (1 − r) when a step lowers F by ΔF ≤ ε F: within
      // 3.3 % of the optimum for its ε of 10⁻³ and r ≤ 0.97 (measured here: up to 1.4 %).
      const double linear = 1 + common.linear_cost_tolerance * 0.97 / (1 - 0.97);
      EXPECT_LE(got, optimum * (transpose ? linear : 1 + 1e-9)) << (transpose ? "jt " : "dls ") << i;
      const auto j = static_cast<std::size_t>(f.s.joint_id("r_shoulder").value);
      EXPECT_LT(Eigen::AngleAxisd(f.fk.joint_rotation[j] * best.transpose()).angle(), transpose ? 0.05 : 1e-5);
      if (!transpose) {
        for (const auto d : c.dofs) {  // ∂F/∂q_k by central differences: zero at the optimum
          std::vector<double> up = q, down = q;
          up[static_cast<std::size_t>(d.value)] += 1e-6;
          down[static_cast<std::size_t>(d.value)] -= 1e-6;
          EXPECT_NEAR((sum_sq(up, t) - sum_sq(down, t)) / 2e-6, 0.0, 1e-8) << f.dm.label(f.s, d);
        }
      }
      common.convergence = Convergence::tolerance;
      std::vector<double> qt(f.dm.size(), 0.0);
      const ChainReport rt = solve_dls(f.s, f.dm, c, t, p, qt, common, o, f.ws);
      EXPECT_FALSE(rt.converged);
      EXPECT_TRUE(rt.criterion == StopCriterion::stalled || rt.criterion == StopCriterion::iterations)
          << stop_criterion_name(rt.criterion);
    }
  }
}

// A target 1 m from the GH centre, beyond the epicondyle's reach: the optimum points the arm at
// it, |x − c| − |p − c| away. Optimality stops there, converged; the tolerance test never holds.
TEST(Dls, AnUnreachableTargetConvergesOnOptimalityWithTheArmPointingAtIt) {
  Fixture f;
  const Chain c = f.chain({"r_shoulder"}, {"r_elbow_lat"});
  const ParentFrame p = f.parent(c);
  const Eigen::Vector3d gh = f.s.joint(f.s.joint_id("r_shoulder")).center;
  const double radius = (f.s.site(f.s.site_id("r_elbow_lat")).position - gh).norm();
  const std::vector<Target> t{Target{gh + Eigen::Vector3d(-1.0, -0.3, 0.5).normalized(), {}}};
  for (const bool transpose : {false, true}) {
    DlsOptions o;
    o.transpose = transpose;
    std::vector<double> q(f.dm.size(), 0.0);
    const ChainReport r = solve_dls(f.s, f.dm, c, t, p, q, SolverOptions{}, o, f.ws);
    ASSERT_TRUE(r.converged) << stop_criterion_name(r.criterion);
    const double nearest = 1.0 - radius;
    EXPECT_GE(r.residual_m[0], nearest - 1e-12);
    // F = residual²; the transpose method's linear convergence: as in the test above.
    const double linear = 1 + SolverOptions{}.linear_cost_tolerance * 0.97 / (1 - 0.97);
    if (transpose) EXPECT_LE(r.residual_m[0] * r.residual_m[0], nearest * nearest * linear);
    else EXPECT_NEAR(r.residual_m[0], nearest, 1e-9);
    std::fill(q.begin(), q.end(), 0.0);
    SolverOptions thesis;
    thesis.convergence = Convergence::tolerance;
    EXPECT_FALSE(solve_dls(f.s, f.dm, c, t, p, q, thesis, o, f.ws).converged);
  }
}

// Optimality with the rhythm task: the girdle follows the task along the null space (as with the
// tolerance test, above), while the effectors stay within secondary_slack_m of their optimum.
TEST(Dls, RhythmTaskWithOptimalityMovesTheGirdleAndKeepsTheOptimum) {
  Fixture f;
  const RhythmTask task(test_arm_frames(f.s), anatomy::RhythmModel::combined);
  const Chain c = f.chain(kShoulder, kHumerus);
  const ParentFrame p = f.parent(c);
  std::vector<double> truth(f.dm.size(), 0.0);
  truth[static_cast<std::size_t>(f.dm.find(f.s, "r_shoulder", "z")->value)] = -1.4;
  const auto t = f.targets_for(truth, kHumerus);
  const auto girdle_error = [&](const std::vector<double>& q) { return rhythm_distance(f, task, c, p, q); };
  DlsOptions o;
  o.rhythm_weight = 0.5;
  std::vector<double> q = truth;
  const double before = girdle_error(truth);
  for (int frame = 0; frame < 30; ++frame) {
    const ChainReport r = solve_dls(f.s, f.dm, c, t, p, q, SolverOptions{}, o, f.ws, &task);
    EXPECT_TRUE(r.converged) << stop_criterion_name(r.criterion);
    // The optimum is exact (F = 0): the RMS of the three effectors may grow by at most the slack.
    EXPECT_LE(f.max_error(q, kHumerus, t), std::sqrt(3.0) * o.secondary_slack_m + 1e-12);
  }
  EXPECT_LT(girdle_error(q), 0.7 * before);
}

// A copied workspace is independent and solves the same way as the original.
TEST(Dls, ACopiedWorkspaceSolvesAlike) {
  Fixture f;
  std::mt19937 rng(21);
  const Chain c = f.chain(kShoulder, kHumerus);
  const ParentFrame p = f.parent(c);
  const auto t = f.targets_for(testing::random_q(f.s, f.dm, kShoulder, 0.6, rng), kHumerus);
  DlsWorkspace copy = f.ws;
  std::vector<double> a(f.dm.size(), 0.0), b(f.dm.size(), 0.0);
  const ChainReport ra = solve_dls(f.s, f.dm, c, t, p, a, tight(), DlsOptions{}, f.ws);
  const ChainReport rb = solve_dls(f.s, f.dm, c, t, p, b, tight(), DlsOptions{}, copy);
  EXPECT_EQ(a, b);
  EXPECT_EQ(ra.iterations, rb.iterations);
  EXPECT_NE(copy.eigen.get(), f.ws.eigen.get());
}

}  // namespace
}  // namespace rameno::ik
