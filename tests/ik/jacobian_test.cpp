#include "rameno/ik/jacobian.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "ik/test_arm.hpp"
#include "rameno/model/pose.hpp"

namespace rameno::ik {
namespace {

const std::vector<std::string> kArm = {"r_sternoclavicular", "r_acromioclavicular", "r_shoulder", "r_elbow"};
const std::vector<std::string> kSites = {"r_deltoid", "r_elbow_lat", "r_elbow_med", "r_wrist_rad"};

struct Fixture {
  model::Skeleton s = testing::test_arm();
  anatomy::DofModel dm;
  Chain chain;
  ParentFrame parent;
  ChainFrames frames;
  explicit Fixture(std::string_view sequence) : dm(anatomy::DofModel::uniform(s, sequence)) {
    std::vector<model::JointId> js;
    for (const auto& j : kArm) js.push_back(s.joint_id(j));
    std::vector<EndEffector> ee;
    for (const auto& n : kSites) ee.push_back(EndEffector{s.site_id(n), 1.0, n});
    chain = make_chain(s, dm, "arm", js, ee);
    // A turned and displaced parent (vt1), so that world axes differ from model axes.
    parent.rotation = Eigen::AngleAxisd(0.4, Eigen::Vector3d(0.3, 1.0, -0.2).normalized()).toRotationMatrix();
    parent.position = Eigen::Vector3d(0.5, 1.2, -0.3);
    parent.center = s.joints()[static_cast<std::size_t>(s.joint_id("vt1").value)].center;
    frames.resize(s, dm);
  }
};

// Every column against central finite differences of the effector positions and orientations,
// for two DOF sequences and random postures (eqs. 4.13–4.16).
TEST(Jacobian, MatchesCentralFiniteDifferences) {
  for (const std::string_view seq : {"xyz", "yzx"}) {
    Fixture f(seq);
    std::mt19937 rng(3);
    std::vector<Target> targets(kSites.size());
    for (auto& t : targets) {
      t.position = Eigen::Vector3d::Zero();
      t.orientation = Eigen::Matrix3d::Identity();
    }
    const JacobianRows rows = jacobian_rows(targets, true);
    ASSERT_EQ(rows.count, 6 * static_cast<int>(kSites.size()));
    for (int trial = 0; trial < 5; ++trial) {
      std::vector<double> q = testing::random_q(f.s, f.dm, kArm, 1.0, rng);
      update_chain_frames(f.s, f.dm, f.chain, f.parent, q, f.frames);
      Eigen::MatrixXd J(rows.count, static_cast<Eigen::Index>(f.chain.dofs.size()));
      geometric_jacobian(f.chain, f.frames, rows, J);
      const double h = 1e-6;
      for (std::size_t k = 0; k < f.chain.dofs.size(); ++k) {
        const auto d = static_cast<std::size_t>(f.chain.dofs[k].value);
        std::vector<double> qp = q, qm = q;
        qp[d] += h;
        qm[d] -= h;
        ChainFrames fp, fm;
        fp.resize(f.s, f.dm);
        fm.resize(f.s, f.dm);
        update_chain_frames(f.s, f.dm, f.chain, f.parent, qp, fp);
        update_chain_frames(f.s, f.dm, f.chain, f.parent, qm, fm);
        for (std::size_t e = 0; e < kSites.size(); ++e) {
          const Eigen::Vector3d dp = (fp.ee_position[e] - fm.ee_position[e]) / (2 * h);
          const Eigen::AngleAxisd dr(Eigen::Matrix3d(fp.ee_rotation[e] * fm.ee_rotation[e].transpose()));
          const Eigen::Vector3d dw = dr.angle() * dr.axis() / (2 * h);
          const auto col = static_cast<Eigen::Index>(k);
          for (int i = 0; i < 3; ++i) {
            EXPECT_NEAR(J(rows.position[e] + i, col), dp[i], 1e-7) << seq << " DOF " << k << " site " << kSites[e];
            EXPECT_NEAR(J(rows.orientation[e] + i, col), dw[i], 1e-7) << seq << " DOF " << k << " site " << kSites[e];
          }
        }
      }
    }
  }
}

TEST(Jacobian, RowsSkipInactiveTargetsAndOrientationsWhenNotUsed) {
  std::vector<Target> t(3);
  t[0].position = Eigen::Vector3d::Zero();
  t[0].orientation = Eigen::Matrix3d::Identity();
  t[2].position = Eigen::Vector3d::Ones();  // t[1] is missing (NaN)
  const JacobianRows with = jacobian_rows(t, true);
  EXPECT_EQ(with.count, 9);
  EXPECT_EQ(with.position[0], 0);
  EXPECT_EQ(with.orientation[0], 3);
  EXPECT_EQ(with.position[1], -1);
  EXPECT_EQ(with.position[2], 6);
  EXPECT_EQ(with.orientation[2], -1);
  const JacobianRows without = jacobian_rows(t, false);
  EXPECT_EQ(without.count, 6);
  EXPECT_EQ(without.orientation[0], -1);
  EXPECT_EQ(without.position[2], 3);
}

TEST(Jacobian, OrientationErrorIsTheRotationVectorBetweenFrames) {
  const Eigen::Matrix3d c = Eigen::AngleAxisd(1.1, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d axis = Eigen::Vector3d(-0.5, 0.2, 0.9).normalized();
  const Eigen::Matrix3d d = Eigen::AngleAxisd(0.7, axis).toRotationMatrix() * c;
  const Eigen::Vector3d e = orientation_error(d, c);
  EXPECT_NEAR((e - 0.7 * axis).norm(), 0.0, 1e-12);
  EXPECT_NEAR(orientation_error(c, c).norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace rameno::ik
