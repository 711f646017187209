#include "rameno/ik/jacobian.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace rameno::ik {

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
