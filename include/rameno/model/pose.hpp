#pragma once
/// \file
/// A posture of the skeleton, and forward kinematics into a caller-owned workspace.
///
/// World placement: world(x) = root_translation + root_rotation * x for a point x of the posed
/// model (SPEC §5: the global placement of the Humanoid). Each joint then rotates its subtree about
/// its own rest `center`, as H-Anim's Joint transform does: a point x carried by joint j is mapped
/// to center_j + R_j (x − center_j) in its parent's frame.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <span>
#include <vector>

#include "rameno/model/skeleton.hpp"

namespace rameno::model {

struct Pose {
  Eigen::Vector3d root_translation = Eigen::Vector3d::Zero();               ///< metres, world
  Eigen::Quaterniond root_rotation = Eigen::Quaterniond::Identity();       ///< model -> world
  std::vector<Eigen::Quaterniond> joint_rotations;                          ///< one per joint, parent frame

  Pose() = default;
  /// The rest pose of `skeleton`: every rotation identity, no placement.
  explicit Pose(const Skeleton& skeleton)
      : joint_rotations(skeleton.joint_count(), Eigen::Quaterniond::Identity()) {}
};

/// World frames of every joint and site, sized once for one skeleton (no allocation per call).
struct KinematicsWorkspace {
  /// World rotation of each joint's frame (model axes at rest).
  std::vector<Eigen::Matrix3d> joint_rotation;
  /// World position of each joint's center.
  std::vector<Eigen::Vector3d> joint_position;
  /// World position of each site.
  std::vector<Eigen::Vector3d> site_position;

  KinematicsWorkspace() = default;
  explicit KinematicsWorkspace(const Skeleton& skeleton) { resize(skeleton); }
  void resize(const Skeleton& skeleton);

  /// World position of a point given in model space at rest, carried by joint j.
  [[nodiscard]] Eigen::Vector3d point(const Skeleton& s, JointId j, const Eigen::Vector3d& rest_point) const {
    const auto i = static_cast<std::size_t>(j.value);
    return joint_position[i] + joint_rotation[i] * (rest_point - s.joints()[i].center);
  }
};

/// Computes the world frames of all joints and sites. Allocates nothing when `ws` was sized for
/// this skeleton. Throws std::invalid_argument when pose.joint_rotations has the wrong size.
void forward_kinematics(const Skeleton& skeleton, const Pose& pose, KinematicsWorkspace& ws);

/// Recomputes only the subtree below (and including) joint `from`, assuming its parent's frame in
/// `ws` is current. Used by solvers that move one joint at a time.
void forward_kinematics_subtree(const Skeleton& skeleton, const Pose& pose, JointId from, KinematicsWorkspace& ws);

/// Recomputes the frames of the listed joints only (no sites), in the order given: each joint's
/// parent is to be current in `ws` before it (ascending indices are pre-order, parents first). For
/// solvers that need a few frames of a large subtree, such as an arm's under its hand's fingers.
/// Checks nothing (a hot path): the caller guarantees the sizes and indices.
void forward_kinematics_joints(const Skeleton& skeleton, const Pose& pose, std::span<const std::int32_t> joints,
                               KinematicsWorkspace& ws);

}  // namespace rameno::model
