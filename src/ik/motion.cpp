#include "rameno/ik/motion.hpp"

#include <stdexcept>

namespace rameno::ik {

model::Motion motion_from_solution(const model::Skeleton& s, const anatomy::DofModel& dofs,
                                   const TrialSolution& sol) {
  if (dofs.joint_count() != s.joint_count())
    throw std::invalid_argument("motion_from_solution: the DOF model is not for this skeleton");
  if (sol.dof_count != dofs.size() || sol.q.size() != sol.frames.size() * sol.dof_count ||
      sol.placement.size() != sol.frames.size())
    throw std::invalid_argument("motion_from_solution: the solution's sizes do not match its DOF model");
  const std::size_t nf = sol.frames.size(), nj = s.joint_count();
  model::Motion m(nf, nj);
  for (std::size_t f = 0; f < nf; ++f) {
    m.frame_numbers[f] = sol.frames[f].frame;
    m.times[f] = sol.frames[f].time;
    m.root_translation[f] = sol.placement[f].translation;
    m.root_rotation[f] = sol.placement[f].rotation.normalized();
    const auto q = sol.q_of(f);
    for (std::size_t j = 0; j < nj; ++j)
      m.joint_rotations[f * nj + j] = dofs.joint_rotation(model::JointId{static_cast<std::int32_t>(j)}, q);
  }
  m.make_sign_continuous();
  return m;
}

}  // namespace rameno::ik
