#include "rameno/ik/frames.hpp"

#include <Eigen/Geometry>

namespace rameno::ik {

ParentFrame parent_frame(const model::Skeleton& s, const model::Pose& pose, const model::KinematicsWorkspace& fk,
                         model::JointId top) {
  ParentFrame f;
  const auto& parent = s.joint(top).parent;
  if (parent) {
    const auto p = static_cast<std::size_t>(parent->value);
    f.rotation = fk.joint_rotation[p];
    f.position = fk.joint_position[p];
    f.center = s.joints()[p].center;
  } else {
    // The root's "parent" is the humanoid placement: world = t + G x.
    f.rotation = pose.root_rotation.toRotationMatrix();
    f.position = pose.root_translation;
    f.center = Eigen::Vector3d::Zero();
  }
  return f;
}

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
    const std::size_t p = from_parent_frame ? 0 : static_cast<std::size_t>(joint.parent->value);
    const Eigen::Matrix3d& rp = from_parent_frame ? parent.rotation : f.joint_rotation[p];
    const Eigen::Vector3d& pp = from_parent_frame ? parent.position : f.joint_position[p];
    const Eigen::Vector3d& cp = from_parent_frame ? parent.center : s.joints()[p].center;
    f.joint_position[i] = pp + rp * (joint.center - cp);
    f.joint_rotation[i] = rp * dm.joint_rotation(j, q).toRotationMatrix();
  }
  // DOF axes (§8.1.1): R = R(a3, q3) R(a2, q2) R(a1, q1); the world axis of DOF k is the parent's
  // frame times the rotations of the DOFs outside it, applied to its rest axis.
  for (std::size_t k = 0; k < chain.dofs.size();) {
    const model::JointId j = chain.joints[static_cast<std::size_t>(chain.dof_joint_slot[k])];
    const auto ji = static_cast<std::size_t>(j.value);
    const model::Joint& joint = s.joints()[ji];
    const bool from_parent_frame = j == chain.top || !joint.parent;
    const Eigen::Matrix3d& rp =
        from_parent_frame ? parent.rotation : f.joint_rotation[static_cast<std::size_t>(joint.parent->value)];
    const auto& jd = dm.joint(j);
    // chain.dofs lists this joint's DOFs innermost first: k .. k + count - 1.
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

}  // namespace rameno::ik
