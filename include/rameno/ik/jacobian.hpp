#pragma once
/// \file
/// The geometric Jacobian of a chain's end effectors (thesis §4.3, eqs. 4.13–4.16; SPEC §12),
/// stacked for several end effectors (eq. 6.2).
///
/// Every DOF of the chain is a rotation about a world axis a_k through a world pivot c_k (the
/// joint's centre; a_k turned by the parent's frame and by the joint's outer DOFs, §8.1.1), both
/// from ik/frames.hpp, the frames CCD turns about too. For an effector at world position p that
/// DOF k moves:
///   ∂p/∂q_k = a_k × (p − c_k)      (position rows, metres per radian)
///   ∂ω/∂q_k = a_k                  (orientation rows, the effector's joint frame)
/// and 0 for a DOF that does not move the effector. Columns follow Chain::dofs; rows are, for each
/// active target in effector order, three position rows, then three orientation rows when the
/// target has an orientation and orientations are used.

#include <Eigen/Core>
#include <array>
#include <span>
#include <vector>

#include "rameno/anatomy/dof_model.hpp"
#include "rameno/ik/chain.hpp"
#include "rameno/ik/frames.hpp"

namespace rameno::ik {

/// Where each target's rows start in the stacked Jacobian (−1: none).
struct JacobianRows {
  std::array<int, kMaxEffectors> position{};
  std::array<int, kMaxEffectors> orientation{};
  int count = 0;
};

/// Row layout for the active targets; orientation rows only when `use_orientation` and the target
/// has an orientation.
JacobianRows jacobian_rows(std::span<const Target> targets, bool use_orientation);

/// Fills J (rows.count × chain.dofs.size(), column-major, any leading storage) with the geometric
/// Jacobian of `f`. Rows are not weighted. Allocates nothing.
void geometric_jacobian(const Chain& chain, const ChainFrames& f, const JacobianRows& rows,
                        Eigen::Ref<Eigen::MatrixXd> J);

/// Rotation vector (axis × angle, radians, world) that turns `current` into `desired`: log(D Cᵀ).
Eigen::Vector3d orientation_error(const Eigen::Matrix3d& desired, const Eigen::Matrix3d& current);

}  // namespace rameno::ik
