#include "rameno/ik/fast_chain.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "ik/test_arm.hpp"
#include "rameno/anatomy/defaults.hpp"
#include "rameno/ik/dls.hpp"
#include "rameno/ik/jacobian.hpp"
#include "rameno/io/hanim.hpp"
#include "rameno/model/pose.hpp"

namespace rameno::ik {
namespace {

using anatomy::DofModel;

const std::vector<std::string> kGirdle = {"r_sternoclavicular", "r_acromioclavicular", "r_shoulder"};
const std::vector<std::string> kArmMarkers = {"r_deltoid", "r_elbow_lat", "r_elbow_med"};

struct FastFixture {
  model::Skeleton s;
  DofModel dm;
  model::KinematicsWorkspace fk;
  FastFixture(model::Skeleton skel, DofModel m) : s(std::move(skel)), dm(std::move(m)), fk(s) {}

  static FastFixture humanoid() {
    auto res = io::read_hanim(std::string(RAMENO_DATA_DIR) + "/models/rameno-humanoid.x3d");
    EXPECT_TRUE(res.ok());
    model::Skeleton skel = std::move(res).value();
    DofModel m = anatomy::default_dof_model(skel);
    return FastFixture(std::move(skel), std::move(m));
  }
  Chain chain(const std::vector<std::string>& joints, const std::vector<std::string>& sites) const {
    return testing::named_chain(s, dm, joints, sites);
  }
  ParentFrame parent(const Chain& c) { return testing::rest_parent(s, fk, c); }
  std::vector<Target> targets_for(const std::vector<double>& q, const std::vector<std::string>& sites) {
    return testing::site_targets(s, dm, fk, q, sites);
  }
  // Σ |p_e − x_e|² by an independent full forward-kinematics pass.
  double sum_sq(const std::vector<double>& q, const std::vector<std::string>& sites, const std::vector<Target>& t) {
    model::Pose pose(s);
    dm.to_pose(q, pose);
    model::forward_kinematics(s, pose, fk);
    double sum = 0.0;
    for (std::size_t e = 0; e < sites.size(); ++e)
      if (t[e].active()) sum += (fk.site_position[static_cast<std::size_t>(s.site_id(sites[e]).value)] - t[e].position).squaredNorm();
    return sum;
  }
};

// The analytic Jacobian against central differences of the effector positions, and against the
// geometric Jacobian the DLS solver uses (ik/jacobian.hpp), on the humanoid's default joint model.
TEST(FastChain, JacobianMatchesFiniteDifferencesAndTheGeometricJacobian) {
  FastFixture f = FastFixture::humanoid();
  const Chain c = f.chain(kGirdle, kArmMarkers);
  const FastChain fc(f.s, f.dm, c);
  ASSERT_EQ(fc.dof_count(), 9);
  const ParentFrame p = f.parent(c);
  std::mt19937 rng(17);
  ChainFrames frames;
  frames.resize(f.s, f.dm);
  for (int i = 0; i < 20; ++i) {
    std::vector<double> q = testing::random_q(f.s, f.dm, kGirdle, 1.0, rng);
    std::array<Eigen::Vector3d, 3> pos, up, down;
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3 * static_cast<int>(kMaxEffectors), kFastMaxDofs> J;
    fc.kinematics(p, q, pos, &J);
    ASSERT_EQ(J.rows(), 9);
    ASSERT_EQ(J.cols(), 9);
    const double h = 1e-6;
    for (int k = 0; k < 9; ++k) {
      const auto d = static_cast<std::size_t>(c.dofs[static_cast<std::size_t>(k)].value);
      std::vector<double> qu = q, qd = q;
      qu[d] += h;
      qd[d] -= h;
      fc.kinematics(p, qu, up);
      fc.kinematics(p, qd, down);
      for (int e = 0; e < 3; ++e) {
        const Eigen::Vector3d fd = (up[static_cast<std::size_t>(e)] - down[static_cast<std::size_t>(e)]) / (2 * h);
        EXPECT_LT((J.block<3, 1>(3 * e, k) - fd).norm(), 1e-8) << "column " << k << " effector " << e;
      }
    }
    // The same posture as the shared chain frames, and the same Jacobian.
    update_chain_frames(f.s, f.dm, c, p, q, frames);
    std::vector<Target> t(3);
    for (int e = 0; e < 3; ++e) {
      t[static_cast<std::size_t>(e)].position = pos[static_cast<std::size_t>(e)];
      EXPECT_LT((frames.ee_position[static_cast<std::size_t>(e)] - pos[static_cast<std::size_t>(e)]).norm(), 1e-13);
    }
    Eigen::MatrixXd G(9, 9);
    geometric_jacobian(c, frames, jacobian_rows(t, false), G);
    EXPECT_LT((G - Eigen::MatrixXd(J)).cwiseAbs().maxCoeff(), 1e-13);
  }
}

// Turning rigid markers about one centre has a known optimum (Kabsch): the solver reaches it
// from rest on noisy targets, and its gradient vanishes there.
TEST(FastChain, ReachesTheTheoreticalOptimumOfAGlenohumeralFit) {
  FastFixture f(testing::test_arm(), DofModel::uniform(testing::test_arm(), "xyz"));
  const Chain c = f.chain({"r_shoulder"}, kArmMarkers);
  const FastChain fc(f.s, f.dm, c);
  const ParentFrame p = f.parent(c);
  const Eigen::Vector3d gh = f.s.joint(f.s.joint_id("r_shoulder")).center;
  std::mt19937 rng(31);
  std::normal_distribution<double> noise(0.0, 0.003);
  for (int i = 0; i < 20; ++i) {
    auto t = f.targets_for(testing::random_q(f.s, f.dm, {"r_shoulder"}, 0.8, rng), kArmMarkers);
    std::vector<Eigen::Vector3d> rest, x;
    for (std::size_t e = 0; e < t.size(); ++e) {
      t[e].position += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
      rest.push_back(f.s.site(f.s.site_id(kArmMarkers[e])).position);
      x.push_back(t[e].position);
    }
    double optimum = 0.0;
    (void)testing::best_rotation_about(gh, rest, x, &optimum);
    ASSERT_GT(optimum, 3e-8);
    std::vector<double> q(f.dm.size(), 0.0);
    const ChainReport r = solve_fast_chain(fc, t, p, q, SolverOptions{});
    ASSERT_TRUE(r.converged) << i << ": " << stop_criterion_name(r.criterion);
    const double got = f.sum_sq(q, kArmMarkers, t);
    EXPECT_GE(got, optimum * (1 - 1e-9));
    EXPECT_LE(got, optimum * (1 + 1e-9)) << i;
    for (const auto d : c.dofs) {
      std::vector<double> up = q, down = q;
      up[static_cast<std::size_t>(d.value)] += 1e-6;
      down[static_cast<std::size_t>(d.value)] -= 1e-6;
      EXPECT_NEAR((f.sum_sq(up, kArmMarkers, t) - f.sum_sq(down, kArmMarkers, t)) / 2e-6, 0.0, 1e-8);
    }
    // The reported residuals are the distances after the solve.
    for (std::size_t e = 0; e < 3; ++e) {
      model::Pose pose(f.s);
      f.dm.to_pose(q, pose);
      model::forward_kinematics(f.s, pose, f.fk);
      EXPECT_NEAR(r.residual_m[e], (f.fk.site_position[static_cast<std::size_t>(f.s.site_id(kArmMarkers[e]).value)] - t[e].position).norm(), 1e-12);
    }
  }
}

// The nine-DOF shoulder chain of the humanoid's default joint model on a noisy (1 mm) abduction,
// each frame warm from the previous one: the fast solver and DLS, both at the optimum
// (Convergence::optimality), reach the same marker RMS. The chain is redundant (three humerus
// markers fix six of its nine DOFs), so the two may stop at different postures of equal cost;
// the RMS agrees within 0.1 µm on every frame.
TEST(FastChain, ReachesTheSameOptimumAsDlsOnTheShoulderChain) {
  FastFixture f = FastFixture::humanoid();
  const Chain c = f.chain(kGirdle, kArmMarkers);
  const FastChain fc(f.s, f.dm, c);
  const ParentFrame p = f.parent(c);
  DlsWorkspace ws;
  ws.resize(f.s, f.dm);
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.001);
  std::vector<double> q_fast(f.dm.size(), 0.0), q_dls(f.dm.size(), 0.0);
  const auto dof = [&](const char* j, const char* a) { return static_cast<std::size_t>(f.dm.find(f.s, j, a)->value); };
  const int frames = 300;
  double worst = 0.0;
  for (int i = 0; i < frames; ++i) {
    const double s = std::sin(std::numbers::pi * i / (frames - 1));
    std::vector<double> truth(f.dm.size(), 0.0);
    truth[dof("r_shoulder", "z")] = -1.7 * s;
    truth[dof("r_shoulder", "x")] = 0.3 * s;
    truth[dof("r_sternoclavicular", "z")] = -0.25 * s;
    truth[dof("r_acromioclavicular", "z")] = -0.2 * s;
    auto t = f.targets_for(truth, kArmMarkers);
    for (auto& x : t) x.position += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    const ChainReport rf = solve_fast_chain(fc, t, p, q_fast, SolverOptions{});
    const ChainReport rd = solve_dls(f.s, f.dm, c, t, p, q_dls, SolverOptions{}, DlsOptions{}, ws);
    ASSERT_TRUE(rf.converged) << i << ": " << stop_criterion_name(rf.criterion);
    ASSERT_TRUE(rd.converged) << i << ": " << stop_criterion_name(rd.criterion);
    const double rms_fast = std::sqrt(f.sum_sq(q_fast, kArmMarkers, t) / 3), rms_dls = std::sqrt(f.sum_sq(q_dls, kArmMarkers, t) / 3);
    EXPECT_GT(rms_fast, 1e-4);  // the noise leaves a residual: a real least-squares optimum
    worst = std::max(worst, std::abs(rms_fast - rms_dls));
    EXPECT_LE(rms_fast, rms_dls + 1e-7) << i;
    EXPECT_NEAR(rms_fast, rms_dls, 1e-7) << i;
    for (const auto d : c.dofs) {  // inside the limits
      const anatomy::Range r = f.dm.range(d, q_fast);
      EXPECT_GE(q_fast[static_cast<std::size_t>(d.value)], std::min(r.lower, 0.0) - 1e-12);
      EXPECT_LE(q_fast[static_cast<std::size_t>(d.value)], std::max(r.upper, 0.0) + 1e-12);
    }
  }
  RecordProperty("worst_rms_difference_m", std::to_string(worst));
}

// Targets mostly beyond the limits: every DOF ends inside its range, a DOF of stiffness 0 keeps
// its angle, F never ends above its start, and the optimum on the box is a true one: at a free
// DOF the gradient vanishes, at a DOF on a limit it points out of the box.
TEST(FastChain, KeepsLimitsAndFixedDofsAndStopsAtTheBoxOptimum) {
  FastFixture f(testing::test_arm(), testing::limited_girdle(testing::test_arm(), 0.4, 0.0));
  const Chain c = f.chain(kGirdle, kArmMarkers);
  const FastChain fc(f.s, f.dm, c);
  const ParentFrame p = f.parent(c);
  const auto fixed = static_cast<std::size_t>(f.dm.find(f.s, "r_acromioclavicular", "y")->value);
  std::mt19937 rng(9);
  int at_limit = 0;
  for (int i = 0; i < 20; ++i) {
    const auto t = f.targets_for(testing::random_q(f.s, f.dm, kGirdle, 1.2, rng), kArmMarkers);
    std::vector<double> q(f.dm.size(), 0.0);
    q[fixed] = 0.05;
    const double start = f.sum_sq(q, kArmMarkers, t);
    const ChainReport r = solve_fast_chain(fc, t, p, q, SolverOptions{});
    EXPECT_TRUE(r.converged) << stop_criterion_name(r.criterion);
    EXPECT_EQ(q[fixed], 0.05);
    EXPECT_LE(f.sum_sq(q, kArmMarkers, t), start);
    for (const auto d : c.dofs) {
      const auto k = static_cast<std::size_t>(d.value);
      const anatomy::Range rg = f.dm.range(d, q);
      ASSERT_GE(q[k], rg.lower - 1e-12);
      ASSERT_LE(q[k], rg.upper + 1e-12);
      if (k == fixed) continue;
      std::vector<double> up = q, down = q;
      up[k] += 1e-7;
      down[k] -= 1e-7;
      const double grad = (f.sum_sq(up, kArmMarkers, t) - f.sum_sq(down, kArmMarkers, t)) / 2e-7;
      if (q[k] >= rg.upper - 1e-12) {
        ++at_limit;
        EXPECT_LT(grad, 1e-6);  // F falls beyond the upper limit
      } else if (q[k] <= rg.lower + 1e-12) {
        ++at_limit;
        EXPECT_GT(grad, -1e-6);
      } else {
        // The cost test (ε = 1e-10) ends these unreachable fits (F ≈ 0.05 m²) with |∂F/∂q| ≲ 1e-5.
        EXPECT_NEAR(grad, 0.0, 1e-5) << f.dm.label(f.s, d);
      }
    }
  }
  EXPECT_GT(at_limit, 0);
}

TEST(FastChain, LeavesMissingTargetsOutAndRefusesLongChainsAndBadSizes) {
  FastFixture f(testing::test_arm(), DofModel::uniform(testing::test_arm(), "xyz"));
  const Chain c = f.chain(kGirdle, kArmMarkers);
  const FastChain fc(f.s, f.dm, c);
  const ParentFrame p = f.parent(c);
  std::vector<double> q(f.dm.size(), 0.0);
  std::vector<Target> none(3);
  const ChainReport r = solve_fast_chain(fc, none, p, q, SolverOptions{});
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.criterion, StopCriterion::no_data);
  EXPECT_TRUE(std::all_of(q.begin(), q.end(), [](double v) { return v == 0.0; }));
  // One marker missing: solved on the other two, its residual NaN.
  std::mt19937 rng(2);
  auto t = f.targets_for(testing::random_q(f.s, f.dm, kGirdle, 0.5, rng), kArmMarkers);
  t[1] = Target{};
  const ChainReport r2 = solve_fast_chain(fc, t, p, q, SolverOptions{});
  EXPECT_TRUE(r2.converged);
  EXPECT_TRUE(std::isnan(r2.residual_m[1]));
  EXPECT_LT(r2.residual_m[0], 1e-6);
  EXPECT_LT(r2.residual_m[2], 1e-6);
  EXPECT_THROW((void)solve_fast_chain(fc, std::vector<Target>(2), p, q, SolverOptions{}), std::invalid_argument);
  std::vector<double> short_q(3, 0.0);
  EXPECT_THROW((void)solve_fast_chain(fc, t, p, short_q, SolverOptions{}), std::invalid_argument);
  const Chain whole = f.chain({"vt1", "r_sternoclavicular", "r_acromioclavicular", "r_shoulder", "r_elbow"}, {"r_wrist_rad"});
  EXPECT_FALSE(FastChain::fits(whole));
  EXPECT_THROW(FastChain(f.s, f.dm, whole), std::invalid_argument);
}

}  // namespace
}  // namespace rameno::ik
