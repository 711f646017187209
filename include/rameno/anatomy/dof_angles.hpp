#pragma once
/// \file
/// DOF angles back from joint rotations: what writes a smoothed motion's .mot file so that it agrees
/// with the smoothed animation (model/animation.hpp).

#include <span>
#include <vector>

#include "rameno/anatomy/dof_model.hpp"
#include "rameno/model/motion.hpp"
#include "rameno/model/skeleton.hpp"

namespace rameno::anatomy {

/// DOF angles (radians, frames × dofs.size(), like TrialSolution::q) whose joint rotations match
/// the motion's, per joint in the least-squares sense on the rotation-vector error, by
/// Gauss–Newton started from `start` (frames × dofs.size(), e.g. the unsmoothed solution, so the
/// nearest branch of the Euler angles is kept). Exact for a joint with three independent DOFs;
/// for one or two DOFs the nearest reachable rotation. Used to write smoothed .mot files that
/// agree with the smoothed animation. Throws std::invalid_argument for mismatched sizes.
[[nodiscard]] std::vector<double> dof_angles_from_motion(const model::Skeleton& skeleton, const anatomy::DofModel& dofs,
                                                         const model::Motion& motion, std::span<const double> start);

}  // namespace rameno::anatomy
