#pragma once
/// \file
/// The motion a trial solve found (SPEC §13): per solved frame the root placement and every
/// joint's rotation, the input of every animation exporter.

#include "rameno/anatomy/dof_model.hpp"
#include "rameno/ik/trial_solver.hpp"
#include "rameno/model/motion.hpp"
#include "rameno/model/skeleton.hpp"

namespace rameno::ik {

/// The motion of a solve: one frame per solved frame (frame numbers and times as the solution's),
/// the root placement of each frame, and every joint's rotation from q (DofModel::joint_rotation).
/// Quaternion curves are made sign-continuous.
[[nodiscard]] model::Motion motion_from_solution(const model::Skeleton& skeleton, const anatomy::DofModel& dofs,
                                                 const TrialSolution& solution);

}  // namespace rameno::ik
