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

/// The middle of the window an angle of DOF d is reported in (radians, in (−π, π]): the middle of
/// its physical range `range` (anatomy::BuiltJointModel::key_ranges; 0 for an unlimited DOF),
/// shifted by 180° when the DOF's second-swing flip is in force in posture q (§8.1.1, as
/// DofModel::range shifts the range).
[[nodiscard]] double report_window_centre(const DofModel& dofs, DofIndex d, const Range& range, std::span<const double> q);

/// Every angle of `q` (frames × dofs.size(), like TrialSolution::q) that is more than 180° from
/// the middle of its DOF's range — and, where the DOF's second-swing flip is in force, from the
/// middle of the flipped range — replaced by its representative (± whole turns, the same rotation)
/// within 180° of report_window_centre. A solve that winds a DOF up through whole turns reports it
/// within one turn around its physical range; an angle within half a turn of its range's middle is
/// written as solved. Every angle ends up in [−360°, 360°]. `ranges` by DofIndex (missing
/// entries: unlimited).
void wrap_angles_to_ranges(const DofModel& dofs, std::span<const Range> ranges, std::span<double> q);

}  // namespace rameno::anatomy
