#include "rameno/anatomy/dof_angles.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "rameno/math/rotation.hpp"

namespace rameno::anatomy {

namespace {
constexpr double kMaxStep = 0.1;  // rad: longest Gauss–Newton step
}  // namespace

std::vector<double> dof_angles_from_motion(const model::Skeleton& s, const DofModel& dofs,
                                           const model::Motion& m, std::span<const double> start) {
  m.validate();
  if (m.joint_count != s.joint_count())
    throw std::invalid_argument("dof_angles_from_motion: the motion is for " + std::to_string(m.joint_count) +
                                " joints, the skeleton has " + std::to_string(s.joint_count()));
  if (dofs.joint_count() != s.joint_count())
    throw std::invalid_argument("dof_angles_from_motion: the DOF model is not for this skeleton");
  const std::size_t nd = dofs.size(), nf = m.frame_count();
  if (start.size() != nf * nd)
    throw std::invalid_argument("dof_angles_from_motion: `start` must hold frames × DOFs angles");
  std::vector<double> q(start.begin(), start.end());
  for (std::size_t j = 0; j < s.joint_count(); ++j) {
    const model::JointId id{static_cast<std::int32_t>(j)};
    const JointDofs& jd = dofs.joint(id);
    if (jd.count == 0) continue;
    const auto k = static_cast<Eigen::Index>(jd.count);
    for (std::size_t f = 0; f < nf; ++f) {
      const std::span<double> qf(q.data() + f * nd, nd);
      const Eigen::Quaterniond target = m.rotation(f, id);
      // Gauss–Newton on e = log(target · R(q)⁻¹) (parent frame). With R = R_{k−1} ⋯ R_0 the
      // angular velocity of DOF i is ω_i = (R_{k−1} ⋯ R_{i+1}) a_i, the columns of J.
      for (int it = 0; it < 100; ++it) {
        const Eigen::Vector3d e = math::rotation_vector_from_quat(target * dofs.joint_rotation(id, qf).conjugate());
        if (e.norm() < 1e-13) break;
        Eigen::Matrix<double, 3, Eigen::Dynamic> jac(3, k);
        Eigen::Quaterniond outer = Eigen::Quaterniond::Identity();
        for (Eigen::Index i = k; i-- > 0;) {
          const auto d = static_cast<std::size_t>(jd.first + i);
          jac.col(i) = outer * dofs.dofs()[d].axis;
          outer = outer * Eigen::Quaterniond(Eigen::AngleAxisd(qf[d], dofs.dofs()[d].axis));
        }
        Eigen::VectorXd step = jac.completeOrthogonalDecomposition().solve(e);
        // Near gimbal lock J is nearly singular and a full step could jump to the other Euler
        // branch; short steps keep the nearest solution to `start`.
        const double len = step.norm();
        if (len > kMaxStep) step *= kMaxStep / len;
        for (Eigen::Index i = 0; i < k; ++i) qf[static_cast<std::size_t>(jd.first + i)] += step[i];
        if (len < 1e-14) break;
      }
    }
  }
  return q;
}

double report_window_centre(const DofModel& dofs, DofIndex d, const Range& range, std::span<const double> q) {
  constexpr double pi = std::numbers::pi;
  double c = std::isfinite(range.lower) && std::isfinite(range.upper) ? 0.5 * (range.lower + range.upper) : 0.0;
  if (const auto ctrl = dofs.flip_controller(d);
      ctrl && std::abs(std::remainder(q[static_cast<std::size_t>(ctrl->value)], 2 * pi)) > pi / 2)
    c += pi;
  return std::remainder(c, 2 * pi);
}

void wrap_angles_to_ranges(const DofModel& dofs, std::span<const Range> ranges, std::span<double> q) {
  constexpr double pi = std::numbers::pi;
  const std::size_t nd = dofs.size();
  if (nd == 0) return;
  if (q.size() % nd != 0) throw std::invalid_argument("wrap_angles_to_ranges: q must hold frames × DOFs angles");
  const std::vector<double> zeros(nd, 0.0);  // a posture without any flip in force
  for (std::size_t f = 0; f < q.size() / nd; ++f) {
    const std::span<double> qf = q.subspan(f * nd, nd);
    // The centres first, from the frame's angles as solved (a flip is decided by its controller).
    std::vector<double> nominal(nd), active(nd);
    for (std::size_t i = 0; i < nd; ++i) {
      const DofIndex d{static_cast<std::int32_t>(i)};
      const Range r = i < ranges.size() ? ranges[i] : Range{};
      nominal[i] = report_window_centre(dofs, d, r, zeros);
      active[i] = report_window_centre(dofs, d, r, qf);
    }
    for (std::size_t i = 0; i < nd; ++i) {
      if (!std::isfinite(qf[i])) continue;
      // As solved within half a turn of the range's middle, or of the flipped range's where the
      // flip is in force (no rounding, no step where a flip starts); else within the active window.
      if (std::abs(qf[i] - nominal[i]) <= pi || std::abs(qf[i] - active[i]) <= pi) continue;
      qf[i] = active[i] + std::remainder(qf[i] - active[i], 2 * pi);
    }
  }
}

}  // namespace rameno::anatomy
