#include "rameno/eval/truth_errors.hpp"

#include <algorithm>
#include <cmath>

#include "rameno/anatomy/isb_frames.hpp"
#include "rameno/anatomy/joint_model.hpp"
#include "rameno/anatomy/rhythm.hpp"
#include "rameno/math/angle.hpp"
#include "rameno/math/euler.hpp"
#include "rameno/math/rotation.hpp"
#include "rameno/model/pose.hpp"

namespace rameno::eval {
namespace {

// Accumulates squares and the maximum; finish() turns them into ErrorStats.
struct Accumulator {
  double sq = 0.0, max = 0.0;
  std::size_t n = 0;
  void add(double e) {
    sq += e * e;
    max = std::max(max, std::abs(e));
    ++n;
  }
  [[nodiscard]] ErrorStats finish() const {
    return ErrorStats{n ? std::sqrt(sq / static_cast<double>(n)) : 0.0, max, n};
  }
};

std::optional<ErrorStats> finish_if(bool available, const Accumulator& a) {
  if (!available) return std::nullopt;
  return a.finish();
}

}  // namespace

TruthErrors compare_with_truth(const model::Skeleton& s, const anatomy::DofModel& dm, const mocap::MarkerTrial& trial,
                               const ik::TrialSolution& sol, const sim::GroundTruth& truth) {
  TruthErrors out;
  const auto isb = anatomy::isb_shoulder_frames(s);
  std::array<std::optional<model::JointId>, 3> joints;
  for (std::size_t k = 0; k < 3; ++k) joints[k] = s.find_joint(sim::kTruthJoints[k]);
  const auto ts = s.find_site("r_trigonum_spinae"), ai = s.find_site("r_angulus_inferior");
  const auto gh = s.find_joint("r_shoulder");

  // Truth world (its lab axes mapped to model space) -> the trial's model space.
  const Eigen::Matrix3d to_trial = trial.lab_axes.lab_to_model() * truth.lab_axes.lab_to_model().transpose();

  // The SC, AC, GH DOFs the per-DOF errors are reported for (joints with three DOFs).
  struct DofJoint {
    model::JointId joint;
    std::size_t first;  // index of its first DofError
    std::size_t truth;  // index into kTruthJoints
  };
  std::vector<DofJoint> dof_joints;
  for (std::size_t k = 0; k < 3; ++k) {
    const auto& j = joints[k];
    if (!j || dm.joint(*j).count != 3) continue;
    const auto& jd = dm.joint(*j);
    dof_joints.push_back(DofJoint{*j, out.dofs.size(), k});
    for (std::int32_t d = 0; d < 3; ++d) out.dofs.push_back(DofError{dm.label(s, anatomy::DofIndex{jd.first + d}), {}});
  }
  std::vector<Accumulator> dof_acc(out.dofs.size());

  Accumulator ht_acc, scap_acc, clav_acc, ts_acc, ai_acc, gh_acc, root_pos_acc, root_rot_acc;
  std::array<Accumulator, 3> joint_acc;
  model::Pose pose(s);
  model::KinematicsWorkspace ws(s);
  for (std::size_t f = 0; f < sol.frames.size(); ++f) {
    const auto ti = truth.find_frame(sol.frames[f].frame);
    if (!ti) continue;
    const sim::TruthFrame& tf = truth.frames[*ti];
    const auto q = sol.q_of(f);
    dm.to_pose(q, pose);
    pose.root_rotation = sol.placement[f].rotation;
    pose.root_translation = sol.placement[f].translation;
    model::forward_kinematics(s, pose, ws);
    ++out.frames;

    // The root joint's centre under both placements (the model origin, on the floor, would add
    // a lever arm of the pelvis height to every rotation error).
    const Eigen::Vector3d c = s.joint(s.root()).center;
    root_pos_acc.add((pose.root_rotation * c + pose.root_translation -
                      to_trial * (tf.root_rotation * c + tf.root_translation)).norm());
    root_rot_acc.add(math::angle_between(Eigen::Matrix3d(pose.root_rotation.toRotationMatrix()),
                                         Eigen::Matrix3d(to_trial * tf.root_rotation.toRotationMatrix())));
    for (std::size_t k = 0; k < 3; ++k)
      if (joints[k]) joint_acc[k].add(math::angle_between(pose.joint_rotations[static_cast<std::size_t>(joints[k]->value)],
                                                          tf.joint_rotations[k]));
    for (const auto& [j, first, k] : dof_joints) {
      const auto& jd = dm.joint(j);
      const std::vector<double> solved(q.begin() + jd.first, q.begin() + jd.first + 3);
      // The true rotation in this model's Euler terms, the solution (of the two, each angle ±2π)
      // nearest to the solved angles: an error of the angles, not of the Euler branch.
      const math::EulerFrame ef = anatomy::joint_euler_frame(dm, j);
      const Eigen::Vector3d s3(solved[0], solved[1], solved[2]);
      const Eigen::Vector3d truth3 = math::euler_closest(ef.sequence(), ef.decompose(tf.joint_rotations[k]), s3);
      for (std::size_t d = 0; d < 3; ++d) dof_acc[first + d].add(s3[static_cast<Eigen::Index>(d)] - truth3[static_cast<Eigen::Index>(d)]);
    }
    auto site = [&](model::SiteId id) { return ws.site_position[static_cast<std::size_t>(id.value)]; };
    if (ts) ts_acc.add((site(*ts) - to_trial * tf.point(sim::TruthPoint::trigonum_spinae)).norm());
    if (ai) ai_acc.add((site(*ai) - to_trial * tf.point(sim::TruthPoint::angulus_inferior)).norm());
    if (gh)
      gh_acc.add((ws.joint_position[static_cast<std::size_t>(gh->value)] - to_trial * tf.point(sim::TruthPoint::glenohumeral))
                     .norm());
    if (isb) {
      auto world = [&](model::JointId j, const Eigen::Matrix3d& rest) -> Eigen::Matrix3d {
        return ws.joint_rotation[static_cast<std::size_t>(j.value)] * rest;
      };
      const Eigen::Matrix3d thorax = world(isb->thorax, isb->thorax_rest);
      ht_acc.add(math::angle_between(Eigen::Matrix3d(thorax.transpose() * world(isb->humerus, isb->humerus_rest)),
                                     math::matrix_from_quat(tf.humerothoracic_rotation)));
      scap_acc.add(math::angle_between(Eigen::Matrix3d(thorax.transpose() * world(isb->scapula, isb->scapula_rest)),
                                       anatomy::scapula_rotation(tf.girdle.scapula)));
      clav_acc.add(math::angle_between(Eigen::Matrix3d(thorax.transpose() * world(isb->clavicle, isb->clavicle_rest)),
                                       anatomy::clavicle_rotation(tf.girdle.clavicle)));
    }
  }
  out.humerothoracic = finish_if(isb.has_value(), ht_acc);
  out.scapula_orientation = finish_if(isb.has_value(), scap_acc);
  out.clavicle_orientation = finish_if(isb.has_value(), clav_acc);
  for (std::size_t k = 0; k < 3; ++k) out.joints[k] = finish_if(joints[k].has_value(), joint_acc[k]);
  out.ts = finish_if(ts.has_value(), ts_acc);
  out.ai = finish_if(ai.has_value(), ai_acc);
  out.gh_centre = finish_if(gh.has_value(), gh_acc);
  out.root_position = root_pos_acc.finish();
  out.root_rotation = root_rot_acc.finish();
  for (std::size_t d = 0; d < out.dofs.size(); ++d) out.dofs[d].error = dof_acc[d].finish();
  return out;
}

}  // namespace rameno::eval
