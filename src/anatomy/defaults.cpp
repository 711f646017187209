#include "rameno/anatomy/defaults.hpp"

#include <cctype>

namespace rameno::anatomy {

bool is_vertebra(const std::string& n) {
  if (n.size() < 3 || n[0] != 'v' || (n[1] != 'l' && n[1] != 't' && n[1] != 'c')) return false;
  for (std::size_t i = 2; i < n.size(); ++i)
    if (!std::isdigit(static_cast<unsigned char>(n[i]))) return false;
  return true;
}

Side side_of(std::string_view name) {
  if (name.size() > 2 && name[1] == '_') {
    if (name[0] == 'l') return Side::left;
    if (name[0] == 'r') return Side::right;
  }
  return Side::midline;
}

Eigen::Matrix3d isb_rest_frame(Side side) {
  Eigen::Matrix3d b;
  // ISB X anterior, Y superior, Z to the subject's right, in H-Anim model axes (SPEC §2).
  b.col(0) = Eigen::Vector3d::UnitZ();
  b.col(1) = Eigen::Vector3d::UnitY();
  b.col(2) = -Eigen::Vector3d::UnitX();
  if (side == Side::left) {
    // −M B with M = diag(−1, 1, 1): a rotation by θ about a mirrors to θ about −M a.
    const Eigen::Matrix3d m = Eigen::Vector3d(-1.0, 1.0, 1.0).asDiagonal();
    b = -(m * b);
  }
  return b;
}

JointDofSpec default_joint_spec(const model::Skeleton& s, model::JointId joint, std::string_view sequence) {
  const model::Joint& j = s.joint(joint);
  JointDofSpec spec;
  spec.joint = j.name;
  spec.sequence = std::string(sequence);
  spec.frame = isb_rest_frame(side_of(j.name));
  // A model that turns a joint's limitOrientation states its axes (a calibrated hinge axis,
  // docs/CALIBRATION.md); one that leaves it at the identity gets the ISB frame of its side.
  if (!j.limit_orientation.isApprox(Eigen::Quaterniond::Identity(), 1e-12))
    spec.frame = j.limit_orientation.normalized().toRotationMatrix();
  if (j.llimit.size() == 3 && j.ulimit.size() == 3) {
    // H-Anim: llimit/ulimit are rotations about the axes of the frame limitOrientation gives.
    // An axis whose two limits are equal is read as unlimited, as DofModel::uniform reads it.
    spec.frame = j.limit_orientation.normalized().toRotationMatrix();
    for (std::size_t a = 0; a < 3; ++a)
      if (j.llimit[a] < j.ulimit[a]) spec.limits[a] = Range{j.llimit[a], j.ulimit[a]};
  }
  if (is_vertebra(j.name)) spec.static_stiffness = {kVertebraStaticStiffness, kVertebraStaticStiffness, kVertebraStaticStiffness};
  return spec;
}

std::vector<JointDofSpec> default_joint_specs(const model::Skeleton& s, std::string_view sequence) {
  std::vector<JointDofSpec> specs;
  specs.reserve(s.joint_count());
  for (std::size_t i = 0; i < s.joint_count(); ++i)
    specs.push_back(default_joint_spec(s, model::JointId{static_cast<std::int32_t>(i)}, sequence));
  return specs;
}

DofModel default_dof_model(const model::Skeleton& s) { return DofModelBuilder(s, default_joint_specs(s)).build(); }

}  // namespace rameno::anatomy
