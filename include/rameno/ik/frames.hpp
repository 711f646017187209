#pragma once
/// \file
/// World frames of one chain in one posture: its joints, the world axis and pivot of each of its
/// DOFs (§8.1.1), and its end effectors. Every chain solver starts from these — CCD turns about
/// the axes and pivots (§4.4, §7.3.3), the Jacobian solvers take their columns from them (§4.3,
/// ik/jacobian.hpp) — so there is one routine that computes them, and a solver's result does not
/// depend on which copy of the kinematics it was given.

#include <Eigen/Core>
#include <array>
#include <span>
#include <vector>

#include "rameno/anatomy/dof_model.hpp"
#include "rameno/ik/chain.hpp"
#include "rameno/model/pose.hpp"

namespace rameno::ik {

/// The fixed frame of the chain's top joint's parent, taken from a full forward-kinematics pass of
/// the current posture (or the root placement when the top joint is the root).
struct ParentFrame {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< world rotation of the parent's frame
  Eigen::Vector3d position = Eigen::Vector3d::Zero();      ///< world position of the parent's center
  Eigen::Vector3d center = Eigen::Vector3d::Zero();        ///< the parent's rest center (model space)
};
ParentFrame parent_frame(const model::Skeleton& s, const model::Pose& pose, const model::KinematicsWorkspace& fk,
                         model::JointId top);

/// World frames of one chain in one posture. Size once (resize); update allocates nothing.
struct ChainFrames {
  std::vector<Eigen::Matrix3d> joint_rotation;   ///< world, by joint id (chain joints only are valid)
  std::vector<Eigen::Vector3d> joint_position;   ///< world, by joint id
  std::vector<Eigen::Vector3d> axis;             ///< world axis of each chain DOF (chain order)
  std::vector<Eigen::Vector3d> pivot;            ///< world pivot of each chain DOF (chain order)
  std::array<Eigen::Vector3d, kMaxEffectors> ee_position{};  ///< world, metres
  std::array<Eigen::Matrix3d, kMaxEffectors> ee_rotation{};  ///< world rotation of the site's joint frame
  void resize(const model::Skeleton& s, const anatomy::DofModel& dm);
};

/// World frames of the chain's joints, DOF axes and pivots, and effectors for angles q (radians),
/// the chain's top joint hanging from `parent`. Requires `f` sized for s and dm.
void update_chain_frames(const model::Skeleton& s, const anatomy::DofModel& dm, const Chain& chain,
                         const ParentFrame& parent, std::span<const double> q, ChainFrames& f);

}  // namespace rameno::ik
