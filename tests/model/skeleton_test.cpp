#include "rameno/model/skeleton.hpp"

#include <gtest/gtest.h>

#include "rameno/model/pose.hpp"

namespace rameno::model {
namespace {

// A small arm: root -> shoulder -> elbow -> wrist, with a sibling leg added between, so the
// builder's pre-order reordering is exercised.
Skeleton arm() {
  SkeletonBuilder b;
  Joint root{.name = "HumanoidRoot", .center = {0, 1, 0}};
  b.add_joint(root);
  b.add_joint(Joint{.name = "r_shoulder", .center = {-0.2, 1.4, 0}}, std::string_view("HumanoidRoot"));
  b.add_joint(Joint{.name = "r_hip", .center = {-0.1, 0.9, 0}}, std::string_view("HumanoidRoot"));
  b.add_joint(Joint{.name = "r_elbow", .center = {-0.2, 1.1, 0}}, std::string_view("r_shoulder"));
  b.add_joint(Joint{.name = "r_knee", .center = {-0.1, 0.5, 0}}, std::string_view("r_hip"));
  b.add_joint(Joint{.name = "r_wrist", .center = {-0.2, 0.85, 0}}, std::string_view("r_elbow"));
  b.add_site(Site{.name = "r_hand", .position = {-0.2, 0.75, 0}}, "r_wrist");
  b.add_site(Site{.name = "r_elbow_lat", .position = {-0.23, 1.1, 0}}, "r_elbow");
  return std::move(b).build();
}

TEST(Skeleton, PreOrderAndSubtreeRanges) {
  const Skeleton s = arm();
  ASSERT_EQ(s.joint_count(), 6u);
  for (std::size_t i = 1; i < s.joint_count(); ++i) {
    ASSERT_TRUE(s.joints()[i].parent.has_value());
    EXPECT_LT(s.joints()[i].parent->value, static_cast<int>(i));
  }
  const JointId sh = s.joint_id("r_shoulder");
  EXPECT_TRUE(s.is_ancestor(sh, s.joint_id("r_wrist")));
  EXPECT_FALSE(s.is_ancestor(sh, s.joint_id("r_knee")));
  EXPECT_EQ(s.subtree_end(sh).value - sh.value, 3);
}

TEST(Skeleton, AliasesFindBothVersions) {
  const Skeleton s = arm();
  EXPECT_EQ(s.find_joint("humanoid_root"), s.find_joint("HumanoidRoot"));
  EXPECT_EQ(s.find_joint("r_radiocarpal"), s.find_joint("r_wrist"));
  EXPECT_FALSE(s.find_joint("l_wrist").has_value());
}

TEST(Skeleton, BuilderRejectsBadTrees) {
  SkeletonBuilder b;
  b.add_joint(Joint{.name = "a"});
  EXPECT_THROW(b.add_joint(Joint{.name = "a"}), std::invalid_argument);
  EXPECT_THROW(b.add_joint(Joint{.name = "b"}, std::string_view("nope")), std::invalid_argument);
  b.add_joint(Joint{.name = "c"});  // a second root
  EXPECT_THROW((void)std::move(b).build(), std::invalid_argument);
}

TEST(ForwardKinematics, RotatingTheShoulderMovesTheArmAboutItsCenter) {
  const Skeleton s = arm();
  KinematicsWorkspace ws(s);
  Pose pose(s);
  forward_kinematics(s, pose, ws);
  const SiteId hand = s.site_id("r_hand");
  EXPECT_TRUE(ws.site_position[hand.value].isApprox(Eigen::Vector3d(-0.2, 0.75, 0)));
  // 90 degrees about +Z at the shoulder swings the hanging arm towards -X (the humanoid's right).
  pose.joint_rotations[s.joint_id("r_shoulder").value] =
      Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  forward_kinematics(s, pose, ws);
  const double len = 1.4 - 0.75;
  EXPECT_TRUE(ws.site_position[hand.value].isApprox(Eigen::Vector3d(-0.2 + len, 1.4, 0), 1e-12));
  // A subtree update from the elbow gives the same as a full pass.
  KinematicsWorkspace ws2 = ws;
  pose.joint_rotations[s.joint_id("r_elbow").value] =
      Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
  forward_kinematics(s, pose, ws);
  forward_kinematics_subtree(s, pose, s.joint_id("r_elbow"), ws2);
  for (std::size_t k = 0; k < s.site_count(); ++k) EXPECT_TRUE(ws.site_position[k].isApprox(ws2.site_position[k]));
}

TEST(ForwardKinematics, ListedJointsGetTheFramesOfTheWholePass) {
  const Skeleton s = arm();
  KinematicsWorkspace whole(s), listed(s);
  Pose pose(s);
  pose.root_translation = {0.1, -0.2, 0.3};
  forward_kinematics(s, pose, whole);
  forward_kinematics(s, pose, listed);
  pose.joint_rotations[s.joint_id("r_shoulder").value] = Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 0).normalized()));
  pose.joint_rotations[s.joint_id("r_elbow").value] = Eigen::Quaterniond(Eigen::AngleAxisd(-0.6, Eigen::Vector3d::UnitX()));
  pose.joint_rotations[s.joint_id("r_hip").value] = Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()));
  forward_kinematics(s, pose, whole);
  // Shoulder, elbow and hip only (not one index range: the wrist lies between the elbow and the
  // hip in pre-order): the wrist, the knee and every Site keep their earlier values.
  const std::vector<std::int32_t> listed_joints = {s.joint_id("r_shoulder").value, s.joint_id("r_elbow").value,
                                                   s.joint_id("r_hip").value};
  ASSERT_TRUE(std::is_sorted(listed_joints.begin(), listed_joints.end()));
  const auto wrist = static_cast<std::size_t>(s.joint_id("r_wrist").value);
  ASSERT_GT(wrist, static_cast<std::size_t>(s.joint_id("r_elbow").value));
  ASSERT_LT(wrist, static_cast<std::size_t>(s.joint_id("r_hip").value));
  const Eigen::Vector3d wrist_before = listed.joint_position[wrist];
  const Eigen::Vector3d hand_before = listed.site_position[static_cast<std::size_t>(s.site_id("r_hand").value)];
  forward_kinematics_joints(s, pose, listed_joints, listed);
  for (const std::int32_t j : listed_joints) {
    EXPECT_EQ(listed.joint_rotation[static_cast<std::size_t>(j)], whole.joint_rotation[static_cast<std::size_t>(j)]);
    EXPECT_EQ(listed.joint_position[static_cast<std::size_t>(j)], whole.joint_position[static_cast<std::size_t>(j)]);
  }
  EXPECT_EQ(listed.joint_position[wrist], wrist_before);
  EXPECT_FALSE(listed.joint_position[wrist].isApprox(whole.joint_position[wrist], 1e-6));
  EXPECT_EQ(listed.site_position[static_cast<std::size_t>(s.site_id("r_hand").value)], hand_before);
}

TEST(ForwardKinematics, GlobalPlacementIsRigid) {
  const Skeleton s = arm();
  KinematicsWorkspace ws(s);
  Pose pose(s);
  pose.root_translation = {1, 2, 3};
  pose.root_rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  forward_kinematics(s, pose, ws);
  for (std::size_t k = 0; k < s.site_count(); ++k) {
    const Eigen::Vector3d expect = pose.root_translation + pose.root_rotation * s.sites()[k].position;
    EXPECT_TRUE(ws.site_position[k].isApprox(expect, 1e-12));
  }
}

TEST(ForwardKinematics, RejectsAPoseOfTheWrongSize) {
  const Skeleton s = arm();
  KinematicsWorkspace ws(s);
  Pose pose;
  EXPECT_THROW(forward_kinematics(s, pose, ws), std::invalid_argument);
}

}  // namespace
}  // namespace rameno::model
