#include "rameno/mocap/placement.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace rameno::mocap {
namespace {

Eigen::Quaterniond random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
}

TEST(RegisterRigid, RecoversAKnownTransformExactly) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  for (int trial = 0; trial < 100; ++trial) {
    std::vector<Eigen::Vector3d> model, measured;
    const Eigen::Quaterniond r = random_rotation(rng);
    const Eigen::Vector3d t(u(rng) * 10, u(rng) * 10, u(rng) * 10);
    for (int i = 0; i < 4; ++i) {
      model.emplace_back(u(rng), 1.0 + u(rng), u(rng));
      measured.push_back(r * model.back() + t);
    }
    const auto res = register_rigid(model, measured);
    ASSERT_TRUE(res.has_value());
    EXPECT_LT(res->transform.rotation.angularDistance(r), 1e-9);
    EXPECT_LT((res->transform.translation - t).norm(), 1e-9);
    EXPECT_LT(res->rms_residual_m, 1e-9);
    EXPECT_NEAR(res->transform.rotation.toRotationMatrix().determinant(), 1.0, 1e-12);
  }
}

TEST(RegisterRigid, DegradesGracefullyWithNoise) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-0.15, 0.15);
  std::normal_distribution<double> noise(0.0, 0.001);  // 1 mm
  double worst = 0.0;
  for (int trial = 0; trial < 100; ++trial) {
    std::vector<Eigen::Vector3d> model, measured;
    const Eigen::Quaterniond r = random_rotation(rng);
    for (int i = 0; i < 4; ++i) {
      model.emplace_back(u(rng), 1.0 + u(rng), u(rng));
      measured.push_back(r * model.back() + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
    }
    const auto res = register_rigid(model, measured);
    ASSERT_TRUE(res.has_value());
    worst = std::max(worst, res->transform.rotation.angularDistance(r));
    EXPECT_GT(res->rms_residual_m, 0.0);
    EXPECT_LT(res->rms_residual_m, 0.004);
  }
  // 1 mm noise on points ~10 cm apart: a rotation error of a few hundredths of a radian at most.
  EXPECT_LT(worst, 0.06);
}

TEST(RegisterRigid, SkipsGapsAndRefusesDegenerateSets) {
  std::vector<Eigen::Vector3d> model{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  std::vector<Eigen::Vector3d> measured = model;
  measured[3].setConstant(std::numeric_limits<double>::quiet_NaN());
  const auto res = register_rigid(model, measured);
  ASSERT_TRUE(res.has_value());
  EXPECT_EQ(res->points_used, 3);
  measured[2].setConstant(std::numeric_limits<double>::quiet_NaN());
  EXPECT_FALSE(register_rigid(model, measured).has_value());  // two points: rotation undetermined
  std::vector<Eigen::Vector3d> line{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  EXPECT_FALSE(register_rigid(line, line).has_value());
}

TEST(RegisterRigid, NeverReturnsAMirror) {
  // Measured points are the mirror image of the model: the best proper rotation, det +1.
  std::vector<Eigen::Vector3d> model{{0.1, 0, 0}, {0, 0.2, 0}, {0, 0, 0.3}, {0.1, 0.1, 0.1}};
  std::vector<Eigen::Vector3d> measured;
  for (const auto& p : model) measured.emplace_back(-p.x(), p.y(), p.z());
  const auto res = register_rigid(model, measured);
  ASSERT_TRUE(res.has_value());
  EXPECT_NEAR(res->transform.rotation.toRotationMatrix().determinant(), 1.0, 1e-12);
  EXPECT_GT(res->rms_residual_m, 0.01);
}

TEST(PelvisThesis, CoefficientsOfTheModelReproduceTheRoot) {
  const Eigen::Vector3d rp(-0.12, 0.98, 0.10), lp(0.12, 0.98, 0.10), sa(0.0, 1.02, -0.10), root(0, 1.0, 0.0);
  const auto c = PelvisCoefficients::from_model(rp, lp, sa, root);
  ASSERT_TRUE(c.has_value());
  EXPECT_LT((c->point(rp, lp, sa) - root).norm(), 1e-12);
  // A symmetric pelvis gives s = r, as the thesis's values do (s = r = 0.2368).
  EXPECT_NEAR(c->s, c->r, 1e-12);
}

TEST(PelvisThesis, RecoversAnUprightPlacement) {
  const Eigen::Vector3d rp(-0.12, 0.98, 0.10), lp(0.12, 0.98, 0.10), sa(0.0, 1.02, -0.10), root(0, 1.0, 0.0);
  const auto c = *PelvisCoefficients::from_model(rp, lp, sa, root);
  for (double yaw : {0.0, 0.5, -2.0, 3.0}) {
    const Eigen::Quaterniond r(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitX()));
    const Eigen::Vector3d t(0.4, 0.01, -1.2);
    auto w = [&](const Eigen::Vector3d& p) { return Eigen::Vector3d(r * p + t); };
    const auto res = place_pelvis_thesis(rp, lp, sa, root, w(rp), w(lp), w(sa), c);
    ASSERT_TRUE(res.has_value());
    // The planar-projection method is approximate off the upright posture: within a few mm here.
    EXPECT_LT(res->max_residual_m, 0.005) << "yaw " << yaw;
    EXPECT_LT((res->transform.apply(root) - w(root)).norm(), 1e-9);
  }
}

// Five root markers of a pelvis and lower trunk (metres, model space), none collinear.
std::vector<Eigen::Vector3d> root_markers() {
  return {{-0.12, 0.98, 0.10}, {0.12, 0.98, 0.10}, {0.0, 1.02, -0.10}, {0.0, 1.30, -0.12}, {0.05, 1.25, 0.12}};
}

TEST(RegisterRigidRobust, OneOutlierAmongFiveIsDroppedAndTheCleanPlacementComesBack) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> dir(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const auto model = root_markers();
    const Eigen::Quaterniond r = random_rotation(rng);
    const Eigen::Vector3d t(dir(rng), 1.0 + dir(rng), dir(rng));
    std::vector<Eigen::Vector3d> measured;
    for (const auto& p : model) measured.push_back(r * p + t);
    // A ghost: one marker 5 to 50 cm off.
    const std::size_t bad = static_cast<std::size_t>(trial) % model.size();
    const Eigen::Vector3d off = Eigen::Vector3d(dir(rng), dir(rng), dir(rng)).normalized() * (0.05 + 0.45 * (dir(rng) + 1) / 2);
    measured[bad] += off;
    const auto plain = register_rigid(model, measured);
    const auto robust = register_rigid_robust(model, measured);
    ASSERT_TRUE(plain && robust);
    // Exact data on the other four: the robust fit is the true transform to rounding.
    EXPECT_LT(robust->transform.rotation.angularDistance(r), 1e-9) << "trial " << trial;
    EXPECT_LT((robust->transform.translation - t).norm(), 1e-9);
    EXPECT_EQ(robust->points_used, 4);
    EXPECT_EQ(robust->points_dropped, 1);
    // Plain Kabsch spreads the ghost over every marker: the root turns and moves.
    EXPECT_GT(plain->transform.rotation.angularDistance(r) * 0.1 + (plain->transform.translation - t).norm(), 0.005)
        << "trial " << trial;
  }
}

TEST(RegisterRigidRobust, WithNoiseItMatchesTheFitOfTheCleanMarkers) {
  std::mt19937 rng(6);
  std::normal_distribution<double> noise(0.0, 0.002);  // 2 mm, soft tissue
  const auto model = root_markers();
  const Eigen::Quaterniond r(Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.2, 1.0, 0.1).normalized()));
  std::vector<Eigen::Vector3d> measured;
  for (const auto& p : model) measured.push_back(r * p + Eigen::Vector3d(0.3, 0.0, -1.0) + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  const std::vector<Eigen::Vector3d> clean_model(model.begin(), model.begin() + 4), clean(measured.begin(), measured.begin() + 4);
  measured[4] += Eigen::Vector3d(0.0, 0.15, 0.0);
  const auto expected = register_rigid(clean_model, clean);
  const auto robust = register_rigid_robust(model, measured);
  const auto plain = register_rigid(model, measured);
  ASSERT_TRUE(expected && robust && plain);
  EXPECT_LT(robust->transform.rotation.angularDistance(expected->transform.rotation), 1e-12);
  EXPECT_LT((robust->transform.translation - expected->transform.translation).norm(), 1e-12);
  EXPECT_GT(plain->transform.rotation.angularDistance(expected->transform.rotation), 0.05);  // about 3° off
}

TEST(RegisterRigidRobust, CleanDataGiveExactlyThePlainFit) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.005);  // 5 mm: all within the 3 cm threshold
  const auto model = root_markers();
  std::vector<Eigen::Vector3d> measured;
  for (const auto& p : model) measured.push_back(p + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  const std::vector<double> w{1.0, 2.0, 1.0, 0.5, 1.0};
  const auto plain = register_rigid(model, measured, w);
  const auto robust = register_rigid_robust(model, measured, w);
  ASSERT_TRUE(plain && robust);
  EXPECT_EQ(robust->transform.rotation.coeffs(), plain->transform.rotation.coeffs());  // bit for bit
  EXPECT_EQ(robust->transform.translation, plain->transform.translation);
  EXPECT_EQ(robust->points_dropped, 0);
}

TEST(RegisterRigidRobust, ThreeMarkersCannotOutvoteOneAndTwoGhostsAmongSixAreBothDropped) {
  auto model = root_markers();
  std::vector<Eigen::Vector3d> measured = model;
  measured[0] += Eigen::Vector3d(0.2, 0.0, 0.0);
  // Three points: nothing to compare with, the plain fit.
  const std::vector<Eigen::Vector3d> m3(model.begin(), model.begin() + 3), x3(measured.begin(), measured.begin() + 3);
  const auto three = register_rigid_robust(m3, x3);
  ASSERT_TRUE(three);
  EXPECT_EQ(three->points_dropped, 0);
  EXPECT_EQ(three->points_used, 3);
  // Six points, two of them ghosts.
  model.emplace_back(-0.05, 1.20, 0.13);
  measured.push_back(model.back());
  measured[3] += Eigen::Vector3d(0.0, -0.3, 0.1);
  const auto six = register_rigid_robust(model, measured);
  ASSERT_TRUE(six);
  EXPECT_EQ(six->points_dropped, 2);
  EXPECT_EQ(six->points_used, 4);
  EXPECT_LT(six->max_residual_m, 1e-9);
  EXPECT_LT(six->transform.rotation.angularDistance(Eigen::Quaterniond::Identity()), 1e-9);
}

}  // namespace
}  // namespace rameno::mocap
