#pragma once
/// \file
/// A kinematic chain as data (thesis §7.3.3, SPEC §10): its 1-DOF rotations ordered from the end
/// effector to the base, and its end effectors (Sites) with weights. Built once per plan, shared
/// read-only by every thread.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "rameno/anatomy/dof_model.hpp"
#include "rameno/model/skeleton.hpp"

namespace rameno::ik {

/// Most end effectors one chain may have (the residual report is a fixed array, no allocation).
inline constexpr std::size_t kMaxEffectors = 16;

struct EndEffector {
  model::SiteId site;
  double weight = 1.0;
  std::string label;   ///< the marker's name or its short name (D, EL, EM, §9.1)
};

/// What one end effector should reach in one frame. World frame, metres.
struct Target {
  Eigen::Vector3d position = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  /// Optional target orientation (columns u1, u2, u3 of §10) of the site's joint frame.
  std::optional<Eigen::Matrix3d> orientation;
  /// A target whose marker is missing in this frame is left out (SPEC §11).
  [[nodiscard]] bool active() const { return position.allFinite(); }
};

struct Chain {
  std::string name;
  /// 1-DOF rotations from the end effector to the base: the most distal joint's innermost DOF
  /// first (the order CCD visits them, §7.3.3).
  std::vector<anatomy::DofIndex> dofs;
  /// Every joint whose world frame the solve must update, in pre-order (proximal first): the paths
  /// from `top` to the joints carrying the effectors.
  std::vector<model::JointId> joints;
  /// The most proximal moving joint; its parent's frame stays fixed while the chain is solved.
  model::JointId top;
  std::vector<EndEffector> effectors;
  /// For each entry of `dofs`, bit e set when that DOF moves effector e.
  std::vector<std::uint32_t> moves;
  /// For each entry of `dofs`, its position in `joints` and whether it is the joint's outermost DOF.
  std::vector<std::int32_t> dof_joint_slot;
};

/// Builds a chain from the joints that move (any order) and the end effectors. Throws
/// std::invalid_argument when a joint has no DOF, an effector is not carried below the chain's top
/// joint, or there are more than kMaxEffectors effectors.
Chain make_chain(const model::Skeleton& skeleton, const anatomy::DofModel& dofs, std::string name,
                 const std::vector<model::JointId>& moving_joints, std::vector<EndEffector> effectors);

}  // namespace rameno::ik
