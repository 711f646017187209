#include "rameno/ik/jacobian.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace rameno::ik {

void ChainFrames::resize(const model::Skeleton& s, const anatomy::DofModel& dm) {
  joint_rotation.assign(s.joint_count(), Eigen::Matrix3d::Identity());
  joint_position.assign(s.joint_count(), Eigen::Vector3d::Zero());
  axis.assign(dm.size(), Eigen::Vector3d::Zero());
  pivot.assign(dm.size(), Eigen::Vector3d::Zero());
}

void update_chain_frames(const model::Skeleton& s, const anatomy::DofModel& dm, const Chain& chain,
                         const ParentFrame& parent, std::span<const double> q, ChainFrames& f) {
  // Joints in pre-order: a parent's world frame is ready before its children's.
  for (const auto j : chain.joints) {
    const auto i = static_cast<std::size_t>(j.value);
    const model::Joint& joint = s.joints()[i];
    const bool from_parent_frame = j == chain.top || !joint.parent;
    const Eigen::Matrix3d& rp = from_parent_frame ? parent.rotation : f.joint_rotation[static_cast<std::size_t>(joint.parent->value)];
    const Eigen::Vector3d& pp = from_parent_frame ? parent.position : f.joint_position[static_cast<std::size_t>(joint.parent->value)];
    const Eigen::Vector3d& cp = from_parent_frame ? parent.center : s.joints()[static_cast<std::size_t>(joint.parent->value)].center;
    f.joint_position[i] = pp + rp * (joint.center - cp);
    f.joint_rotation[i] = rp * dm.joint_rotation(j, q).toRotationMatrix();
  }
  // DOF axes (§8.1.1): R = R(a3, q3) R(a2, q2) R(a1, q1); the world axis of DOF k is the parent's
  // frame times the rotations of the DOFs outside it, applied to its rest axis.
  for (std::size_t k = 0; k < chain.dofs.size();) {
    const model::JointId j = chain.joints[static_cast<std::size_t>(chain.dof_joint_slot[k])];
    const auto ji = static_cast<std::size_t>(j.value);
    const model::Joint& joint = s.joints()[ji];
    const Eigen::Matrix3d& rp = (j == chain.top || !joint.parent) ? parent.rotation
                                                                  : f.joint_rotation[static_cast<std::size_t>(joint.parent->value)];
    const auto& jd = dm.joint(j);
    Eigen::Matrix3d running = rp;
    for (std::int32_t m = jd.count; m-- > 0;) {
      const auto d = static_cast<std::size_t>(jd.first + m);
      f.axis[k + static_cast<std::size_t>(m)] = running * dm.dofs()[d].axis;
      f.pivot[k + static_cast<std::size_t>(m)] = f.joint_position[ji];
      running = running * Eigen::AngleAxisd(q[d], dm.dofs()[d].axis).toRotationMatrix();
    }
    k += static_cast<std::size_t>(jd.count);
  }
  for (std::size_t e = 0; e < chain.effectors.size(); ++e) {
    const model::Site& site = s.site(chain.effectors[e].site);
    const auto ji = static_cast<std::size_t>(site.joint.value);
    f.ee_position[e] = f.joint_position[ji] + f.joint_rotation[ji] * (site.position - s.joints()[ji].center);
    f.ee_rotation[e] = f.joint_rotation[ji];
  }
}

JacobianRows jacobian_rows(std::span<const Target> targets, bool use_orientation) {
  JacobianRows r;
  r.position.fill(-1);
  r.orientation.fill(-1);
  for (std::size_t e = 0; e < targets.size() && e < kMaxEffectors; ++e) {
    if (!targets[e].active()) continue;
    r.position[e] = r.count;
    r.count += 3;
    if (use_orientation && targets[e].orientation) {
      r.orientation[e] = r.count;
      r.count += 3;
    }
  }
  return r;
}

void geometric_jacobian(const Chain& chain, const ChainFrames& f, const JacobianRows& rows,
                        Eigen::Ref<Eigen::MatrixXd> J) {
  J.setZero();
  const std::size_t n_ee = chain.effectors.size();
  for (std::size_t k = 0; k < chain.dofs.size(); ++k) {
    const Eigen::Vector3d& a = f.axis[k];
    const std::uint32_t mask = chain.moves[k];
    const auto col = static_cast<Eigen::Index>(k);
    for (std::size_t e = 0; e < n_ee; ++e) {
      if (!(mask & (1u << e))) continue;
      if (rows.position[e] >= 0) J.block<3, 1>(rows.position[e], col) = a.cross(f.ee_position[e] - f.pivot[k]);
      if (rows.orientation[e] >= 0) J.block<3, 1>(rows.orientation[e], col) = a;
    }
  }
}

Eigen::Vector3d orientation_error(const Eigen::Matrix3d& desired, const Eigen::Matrix3d& current) {
  const Eigen::AngleAxisd aa(Eigen::Matrix3d(desired * current.transpose()));
  return aa.angle() * aa.axis();
}

}  // namespace rameno::ik
