#include "rameno/anatomy/defaults.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <vector>

#include "anatomy/shoulder_checks.hpp"
#include "support/test_humanoid.hpp"
#include "rameno/anatomy/dof_model.hpp"
#include "rameno/math/euler.hpp"

namespace rameno::anatomy {
namespace {

using testing::move_point;

TEST(IsbFrames, AxesAtRestInModelSpace) {
  const Eigen::Matrix3d r = isb_rest_frame(Side::right);
  // ISB X anterior (+Z), Y superior (+Y), Z to the subject's right (−X) in H-Anim model space.
  EXPECT_TRUE(r.col(0).isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE(r.col(1).isApprox(Eigen::Vector3d::UnitY()));
  EXPECT_TRUE(r.col(2).isApprox(-Eigen::Vector3d::UnitX()));
  EXPECT_TRUE(math::is_right_handed_orthonormal(r));
  EXPECT_EQ(isb_rest_frame(Side::midline), r);
  const Eigen::Matrix3d l = isb_rest_frame(Side::left);
  EXPECT_TRUE(math::is_right_handed_orthonormal(l));
  EXPECT_TRUE(l.isApprox(-(Eigen::Matrix3d(Eigen::Vector3d(-1, 1, 1).asDiagonal()) * r)));
}

TEST(IsbFrames, SideFromTheName) {
  EXPECT_EQ(side_of("l_elbow"), Side::left);
  EXPECT_EQ(side_of("r_radiocarpal"), Side::right);
  EXPECT_EQ(side_of("vl5"), Side::midline);
  EXPECT_EQ(side_of("HumanoidRoot"), Side::midline);
  EXPECT_EQ(side_of("l_"), Side::midline);
}

model::Skeleton body() {
  model::SkeletonBuilder b;
  b.add_joint(model::Joint{.name = "HumanoidRoot", .center = {0, 0.9, 0}});
  b.add_joint(model::Joint{.name = "vl5", .center = {0, 1.0, -0.05}}, std::string_view("HumanoidRoot"));
  b.add_site(model::Site{.name = "top", .position = {0, 1.4, -0.05}}, "vl5");
  b.add_site(model::Site{.name = "front", .position = {0, 1.2, 0.1}}, "vl5");
  for (const double s : {-1.0, 1.0}) {
    const std::string p = s < 0 ? "r_" : "l_";
    b.add_joint(model::Joint{.name = p + "hip", .center = {s * 0.09, 0.9, 0}}, std::string_view("HumanoidRoot"));
    b.add_joint(model::Joint{.name = p + "knee", .center = {s * 0.09, 0.5, 0}}, std::string_view(p + "hip"));
    b.add_joint(model::Joint{.name = p + "ankle", .center = {s * 0.09, 0.07, 0}}, std::string_view(p + "knee"));
    b.add_site(model::Site{.name = p + "toe", .position = {s * 0.09, 0.02, 0.18}}, p + "ankle");
    b.add_site(model::Site{.name = p + "shin_front", .position = {s * 0.09, 0.3, 0.05}}, p + "knee");
  }
  return std::move(b).build();
}

TEST(DefaultJoints, ElbowFlexionIsPositiveOnBothSides) {
  const auto s = testing::shoulder_skeleton();
  const DofModel dm = default_dof_model(s);
  for (const char* p : {"r_", "l_"}) {
    EXPECT_EQ(dm.joint(s.joint_id(std::string(p) + "elbow")).sequence, "yxz");
    EXPECT_GT(move_point(s, dm, std::string(p) + "elbow", 'z', 10, std::string(p) + "wrist", false).delta().z(), 0.03) << p;
  }
}

TEST(DefaultJoints, LegSignsFollowIsb) {
  const auto s = body();
  const DofModel dm = default_dof_model(s);
  for (const char* p : {"r_", "l_"}) {
    SCOPED_TRACE(p);
    const std::string hip = std::string(p) + "hip", knee = std::string(p) + "knee", ankle = std::string(p) + "ankle";
    const double medial = std::string(p) == "r_" ? 1.0 : -1.0;  // +X is medial for the right leg
    EXPECT_GT(move_point(s, dm, hip, 'z', 10, knee, false).delta().z(), 0.05) << "hip flexion +";
    EXPECT_GT(medial * move_point(s, dm, hip, 'x', 10, knee, false).delta().x(), 0.05) << "hip adduction +";
    EXPECT_GT(medial * move_point(s, dm, hip, 'y', 10, std::string(p) + "toe").delta().x(), 0.02) << "hip internal rotation +";
    EXPECT_LT(move_point(s, dm, knee, 'z', -10, ankle, false).delta().z(), -0.05) << "knee flexion −";
    EXPECT_GT(move_point(s, dm, ankle, 'z', 10, std::string(p) + "toe").delta().y(), 0.02) << "dorsiflexion +";
  }
}

TEST(DefaultJoints, SpineSignsAndStaticStiffness) {
  const auto s = body();
  const DofModel dm = default_dof_model(s);
  EXPECT_LT(move_point(s, dm, "vl5", 'z', 10, "top").delta().z(), -0.05) << "extension +";
  EXPECT_LT(move_point(s, dm, "vl5", 'x', 10, "top").delta().x(), -0.05) << "bending to the right (−X) +";
  EXPECT_GT(move_point(s, dm, "vl5", 'y', 10, "front").delta().x(), 0.02) << "axial: the front turns left (+X)";
  for (char a : {'x', 'y', 'z'}) EXPECT_EQ(dm.dof(*dm.find(s, "vl5", std::string(1, a))).static_stiffness, kVertebraStaticStiffness);
  EXPECT_EQ(dm.dof(*dm.find(s, "r_hip", "x")).static_stiffness, 1.0);
}

TEST(DefaultJoints, HanimLimitsApplyInTheirLimitOrientation) {
  model::SkeletonBuilder b;
  b.add_joint(model::Joint{.name = "HumanoidRoot", .center = {0, 0, 0}});
  model::Joint j{.name = "r_elbow", .center = {0, 1, 0}};
  j.llimit = {-0.1, -0.2, 0.0};
  j.ulimit = {0.3, 0.4, 0.0};  // equal limits: that axis is unlimited
  j.limit_orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d(1, 2, 3).normalized()));
  b.add_joint(j, std::string_view("HumanoidRoot"));
  const auto s = std::move(b).build();
  const JointDofSpec spec = default_joint_spec(s, s.joint_id("r_elbow"));
  EXPECT_TRUE(spec.frame.isApprox(j.limit_orientation.toRotationMatrix(), 1e-12));
  EXPECT_EQ(spec.limits[0].lower, -0.1);
  EXPECT_EQ(spec.limits[1].upper, 0.4);
  EXPECT_FALSE(std::isfinite(spec.limits[2].lower));
  const DofModel dm = default_dof_model(s);
  const Dof& dx = dm.dof(*dm.find(s, "r_elbow", "x"));
  EXPECT_TRUE(dx.axis.isApprox(j.limit_orientation * Eigen::Vector3d::UnitX(), 1e-12));
  EXPECT_EQ(dx.upper, 0.3);
}

// A joint no spec names takes the axes of its limitOrientation (identity: the model axes), as a
// calibrated hinge axis is written (docs/CALIBRATION.md); its llimit/ulimit apply about them.
TEST(DefaultJoints, UnspecifiedJointsTurnWithTheirLimitOrientation) {
  model::SkeletonBuilder b;
  b.add_joint(model::Joint{.name = "HumanoidRoot", .center = {0, 0, 0}});
  model::Joint j{.name = "r_elbow", .center = {0, 1, 0}};
  j.limit_orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.06, Eigen::Vector3d::UnitY()));
  j.llimit = {0.0, -0.5, -0.1};
  j.ulimit = {2.5, 0.5, 0.1};
  b.add_joint(j, std::string_view("HumanoidRoot"));
  b.add_joint(model::Joint{.name = "r_wrist", .center = {0, 0.7, 0}}, std::string_view("r_elbow"));
  const auto s = std::move(b).build();
  const DofModel dm = DofModelBuilder(s, {}).build();
  const Dof& dx = dm.dof(*dm.find(s, "r_elbow", "x"));
  EXPECT_TRUE(dx.axis.isApprox(Eigen::Vector3d(std::cos(0.06), 0.0, -std::sin(0.06)), 1e-12));
  EXPECT_EQ(dx.lower, 0.0);
  EXPECT_EQ(dx.upper, 2.5);
  const Dof& wx = dm.dof(*dm.find(s, "r_wrist", "x"));  // identity: the model's x axis
  EXPECT_TRUE(wx.axis.isApprox(Eigen::Vector3d::UnitX(), 1e-15));
}

// A model derived through a builder takes the flip and the stiffness model; the one it started
// from stays as it was, since a built DofModel is shared read-only by the solvers.
TEST(DofModelBuilder, DerivesAModelAndLeavesItsBaseAsItWas) {
  struct Half final : StiffnessModel {
    [[nodiscard]] double evaluate(DofIndex, std::span<const double>) const override { return 0.5; }
  };
  const auto s = testing::test_humanoid();
  const DofModel base = DofModel::uniform(s, "xzy");
  const DofIndex swing2 = *base.find(s, "r_shoulder", "y"), swing1 = *base.find(s, "r_shoulder", "z");
  const DofModel derived =
      DofModelBuilder(base).set_flip(swing2, swing1).set_stiffness_model(std::make_shared<Half>()).build();
  const std::vector<double> q(base.size(), 0.0);
  EXPECT_EQ(derived.flip_controller(swing2), swing1);
  EXPECT_EQ(derived.stiffness(swing1, q), 0.5);
  EXPECT_FALSE(base.flip_controller(swing2).has_value());
  EXPECT_EQ(base.stiffness(swing1, q), 1.0);
  EXPECT_THROW(DofModelBuilder(base).set_flip(swing2, DofIndex{static_cast<std::int32_t>(base.size())}),
               std::out_of_range);
}

}  // namespace
}  // namespace rameno::anatomy
