#include "rameno/model/pose.hpp"

#include <stdexcept>

namespace rameno::model {

void KinematicsWorkspace::resize(const Skeleton& skeleton) {
  joint_rotation.assign(skeleton.joint_count(), Eigen::Matrix3d::Identity());
  joint_position.assign(skeleton.joint_count(), Eigen::Vector3d::Zero());
  site_position.assign(skeleton.site_count(), Eigen::Vector3d::Zero());
}

namespace {

inline void update_joint(const Skeleton& s, const Pose& pose, std::size_t i, KinematicsWorkspace& ws) {
  const Joint& j = s.joints()[i];
  const Eigen::Matrix3d r = pose.joint_rotations[i].toRotationMatrix();
  if (j.parent) {
    const auto p = static_cast<std::size_t>(j.parent->value);
    const Eigen::Vector3d& cp = s.joints()[p].center;
    ws.joint_position[i] = ws.joint_position[p] + ws.joint_rotation[p] * (j.center - cp);
    ws.joint_rotation[i] = ws.joint_rotation[p] * r;
  } else {
    const Eigen::Matrix3d g = pose.root_rotation.toRotationMatrix();
    ws.joint_position[i] = pose.root_translation + g * j.center;
    ws.joint_rotation[i] = g * r;
  }
}

void check(const Skeleton& s, const Pose& pose, const KinematicsWorkspace& ws) {
  if (pose.joint_rotations.size() != s.joint_count())
    throw std::invalid_argument("forward_kinematics: pose has " + std::to_string(pose.joint_rotations.size()) +
                                " joint rotations, the skeleton has " + std::to_string(s.joint_count()) + " joints");
  if (ws.joint_rotation.size() != s.joint_count() || ws.site_position.size() != s.site_count())
    throw std::invalid_argument("forward_kinematics: workspace was sized for another skeleton");
}

}  // namespace

void forward_kinematics(const Skeleton& s, const Pose& pose, KinematicsWorkspace& ws) {
  check(s, pose, ws);
  for (std::size_t i = 0; i < s.joint_count(); ++i) update_joint(s, pose, i, ws);
  for (std::size_t k = 0; k < s.site_count(); ++k) {
    const Site& site = s.sites()[k];
    ws.site_position[k] = ws.point(s, site.joint, site.position);
  }
}

void forward_kinematics_subtree(const Skeleton& s, const Pose& pose, JointId from, KinematicsWorkspace& ws) {
  check(s, pose, ws);
  // Joints are stored in depth-first pre-order, so the subtree of `from` is one index range.
  const auto begin = static_cast<std::size_t>(from.value);
  const auto end = static_cast<std::size_t>(s.subtree_end(from).value);
  for (std::size_t i = begin; i < end; ++i) update_joint(s, pose, i, ws);
  for (std::size_t k = 0; k < s.site_count(); ++k) {
    const Site& site = s.sites()[k];
    const auto j = static_cast<std::size_t>(site.joint.value);
    if (j >= begin && j < end) ws.site_position[k] = ws.point(s, site.joint, site.position);
  }
}

void forward_kinematics_joints(const Skeleton& s, const Pose& pose, std::span<const std::int32_t> joints,
                               KinematicsWorkspace& ws) {
  for (const std::int32_t j : joints) update_joint(s, pose, static_cast<std::size_t>(j), ws);
}

}  // namespace rameno::model
