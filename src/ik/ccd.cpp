#include "rameno/ik/ccd.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace rameno::ik {

double ChainReport::max_residual_m() const {
  double m = 0.0;
  for (std::size_t e = 0; e < effector_count; ++e)
    if (std::isfinite(residual_m[e])) m = std::max(m, residual_m[e]);
  return m;
}

void CcdWorkspace::resize(const model::Skeleton& s, const anatomy::DofModel& dm) {
  frames.resize(s, dm);
  q_start.assign(dm.size(), 0.0);
  q_sum.assign(dm.size(), 0.0);
  q_sweep.assign(dm.size(), 0.0);
}

namespace {

struct Solver {
  const model::Skeleton& s;
  const anatomy::DofModel& dm;
  const Chain& chain;
  std::span<const Target> targets;
  const ParentFrame& parent;
  std::span<double> q;
  const SolverOptions& common;
  const CcdOptions& opt;
  CcdWorkspace& ws;
  std::size_t n_ee;
  double tol2;
  bool check_tolerance;  // Convergence::tolerance: test after every DOF's step

  // World frames of the chain's joints, DOF axes and pivots, effector positions from q: the
  // Jacobian solvers' routine, so every solver starts a pass from the same kinematics.
  void update_frames() { update_chain_frames(s, dm, chain, parent, q, ws.frames); }

  [[nodiscard]] bool within_tolerance() const {
    for (std::size_t e = 0; e < n_ee; ++e) {
      if (!targets[e].active()) continue;
      if ((ws.frames.ee_position[e] - targets[e].position).squaredNorm() > tol2) return false;
    }
    return true;
  }

  // F = Σ_e w_e (w_p |x_e − p_e|² + w_o Σ_j |u_jd − u_jc|²) over the active effectors: what the
  // least-squares step minimises per DOF (k1, k2, k3 are its terms, |a − b|² = |a|² + |b|² − 2 a·b).
  [[nodiscard]] double cost() const {
    double f = 0.0;
    for (std::size_t e = 0; e < n_ee; ++e) {
      if (!targets[e].active()) continue;
      double fe = common.position_weight * (ws.frames.ee_position[e] - targets[e].position).squaredNorm();
      if (common.orientation_weight > 0.0 && targets[e].orientation)
        fe += common.orientation_weight * (*targets[e].orientation - ws.frames.ee_rotation[e]).squaredNorm();
      f += chain.effectors[e].weight * fe;
    }
    return f;
  }

  void save_sweep_start() {
    for (auto dof : chain.dofs) ws.q_sweep[static_cast<std::size_t>(dof.value)] = q[static_cast<std::size_t>(dof.value)];
  }
  [[nodiscard]] double sweep_step() const {
    double m = 0.0;
    for (auto dof : chain.dofs) {
      const auto d = static_cast<std::size_t>(dof.value);
      m = std::max(m, std::abs(q[d] - ws.q_sweep[d]));
    }
    return m;
  }

  struct Terms {
    double k1 = 0.0, k2 = 0.0, k3 = 0.0;
  };

  // The angle about (a, c) that brings effector e closest to its target (§10).
  [[nodiscard]] double proposal(std::size_t k, std::size_t e) const {
    const Terms t = terms(k, e);
    return angle(t);
  }

  static double angle(const Terms& t) {
    const double y = t.k3, x = t.k2 - t.k1;
    if (!(std::abs(y) > 1e-300 || std::abs(x) > 1e-300)) return 0.0;  // target on the axis or at the pivot
    return std::atan2(y, x);
  }

  [[nodiscard]] Terms terms(std::size_t k, std::size_t e) const {
    const Eigen::Vector3d& a = ws.frames.axis[k];
    const Eigen::Vector3d pc = ws.frames.ee_position[e] - ws.frames.pivot[k];
    const Eigen::Vector3d pd = targets[e].position - ws.frames.pivot[k];
    const double wp = common.position_weight;
    double k1 = wp * pd.dot(a) * pc.dot(a);
    double k2 = wp * pd.dot(pc);
    Eigen::Vector3d v = wp * pc.cross(pd);
    if (common.orientation_weight > 0.0 && targets[e].orientation) {
      const double wo = common.orientation_weight;
      const Eigen::Matrix3d& od = *targets[e].orientation;
      const Eigen::Matrix3d& oc = ws.frames.ee_rotation[e];
      for (int j = 0; j < 3; ++j) {
        k1 += wo * od.col(j).dot(a) * oc.col(j).dot(a);
        k2 += wo * od.col(j).dot(oc.col(j));
        v += wo * oc.col(j).cross(od.col(j));
      }
    }
    return Terms{k1, k2, a.dot(v)};
  }

  // Rotates every effector that DOF k moves by phi about its axis and pivot.
  void rotate_effectors(std::size_t k, double phi) {
    if (phi == 0.0) return;
    ChainFrames& f = ws.frames;
    const Eigen::Matrix3d r = Eigen::AngleAxisd(phi, f.axis[k]).toRotationMatrix();
    const std::uint32_t mask = chain.moves[k];
    for (std::size_t e = 0; e < n_ee; ++e) {
      if (!(mask & (1u << e))) continue;
      f.ee_position[e] = f.pivot[k] + r * (f.ee_position[e] - f.pivot[k]);
      f.ee_rotation[e] = r * f.ee_rotation[e];
    }
  }

  double clamped(std::size_t d, double value) {
    if (!common.limits) return value;
    const double keep = q[d];
    q[d] = value;
    dm.clamp(anatomy::DofIndex{static_cast<std::int32_t>(d)}, q);
    const double out = q[d];
    q[d] = keep;
    return out;
  }

  // Applies the step for DOF k driven by the effectors in `mask`; returns true once converged.
  bool step(std::size_t k, std::uint32_t drive) {
    const auto d = static_cast<std::size_t>(chain.dofs[k].value);
    const std::uint32_t mask = chain.moves[k] & drive;
    if (!mask) return false;
    double sum = 0.0, wsum = 0.0;
    if (opt.mode == MultiEffector::least_squares) {
      Terms all;
      for (std::size_t e = 0; e < n_ee; ++e) {
        if (!(mask & (1u << e)) || !targets[e].active()) continue;
        const Terms t = terms(k, e);
        const double w = chain.effectors[e].weight;
        all.k1 += w * t.k1;
        all.k2 += w * t.k2;
        all.k3 += w * t.k3;
        wsum += w;
      }
      if (wsum <= 0.0) return false;
      double phi = angle(all);
      if (common.stiffness) phi *= dm.stiffness(chain.dofs[k], q);
      const double target = clamped(d, q[d] + phi);
      const double applied = target - q[d];
      q[d] = target;
      rotate_effectors(k, applied);
      return check_tolerance && within_tolerance();
    }
    const bool before = common.limits && opt.limit_stage == LimitStage::before_averaging;
    for (std::size_t e = 0; e < n_ee; ++e) {
      if (!(mask & (1u << e)) || !targets[e].active()) continue;
      double phi = proposal(k, e);
      if (before) phi = clamped(d, q[d] + phi) - q[d];
      const double w = chain.effectors[e].weight;
      sum += w * phi;
      wsum += w;
    }
    if (wsum <= 0.0) return false;
    double phi = sum / wsum;
    if (common.stiffness) phi *= dm.stiffness(chain.dofs[k], q);
    const double target = clamped(d, q[d] + phi);
    const double applied = target - q[d];
    q[d] = target;
    rotate_effectors(k, applied);
    return check_tolerance && within_tolerance();
  }

  // One pass over the chain driven by the effectors in `drive`; returns true once converged.
  bool pass(std::uint32_t drive, bool stop_early) {
    for (std::size_t k = 0; k < chain.dofs.size(); ++k)
      if (step(k, drive) && stop_early) return true;
    return check_tolerance && within_tolerance();
  }

  void fill_report(ChainReport& r) const {
    r.effector_count = n_ee;
    for (std::size_t e = 0; e < n_ee; ++e)
      r.residual_m[e] = targets[e].active() ? (ws.frames.ee_position[e] - targets[e].position).norm()
                                            : std::numeric_limits<double>::quiet_NaN();
  }

  ChainReport run() {
    ChainReport r;
    std::uint32_t active = 0;
    for (std::size_t e = 0; e < n_ee; ++e)
      if (targets[e].active()) active |= (1u << e);
    update_frames();
    if (active == 0) {  // nothing to solve: converged, as the thesis counted it
      r.converged = true;
      r.criterion = StopCriterion::no_data;
      fill_report(r);
      return r;
    }
    if (check_tolerance && within_tolerance()) {
      r.converged = true;
      r.criterion = StopCriterion::tolerance;
      fill_report(r);
      return r;
    }
    // The sequential order, restricted to the active effectors.
    std::array<int, kMaxEffectors> order{};
    std::size_t n_order = 0;
    if (opt.mode == MultiEffector::sequential) {
      if (opt.order.empty()) {
        for (std::size_t e = 0; e < n_ee; ++e)
          if (active & (1u << e)) order[n_order++] = static_cast<int>(e);
      } else {
        for (int e : opt.order)
          if (e >= 0 && static_cast<std::size_t>(e) < n_ee && (active & (1u << e)) && n_order < kMaxEffectors) order[n_order++] = e;
      }
      if (n_order == 0) {  // the order names none of the active effectors
        r.criterion = StopCriterion::no_data;
        fill_report(r);
        return r;
      }
    }
    // Optimality: the tests compare the posture and F before and after a sweep; with sequential a
    // round of sweeps, one for each active effector, since one effector's sweep leaves the others'.
    const bool optimality = !check_tolerance;
    const int round = opt.mode == MultiEffector::sequential ? static_cast<int>(n_order) : 1;
    double f_before = optimality ? cost() : 0.0;
    if (optimality) save_sweep_start();
    r.criterion = StopCriterion::iterations;
    for (int it = 0; it < common.max_iterations; ++it) {
      r.iterations = it + 1;
      bool done = false;
      switch (opt.mode) {
        case MultiEffector::averaging:
        case MultiEffector::least_squares:
          done = pass(active, true);
          break;
        case MultiEffector::sequential:
          done = pass(1u << order[static_cast<std::size_t>(it) % n_order], true);
          break;
        case MultiEffector::state_averaging: {
          for (auto dof : chain.dofs) {
            const auto d = static_cast<std::size_t>(dof.value);
            ws.q_start[d] = q[d];
            ws.q_sum[d] = 0.0;
          }
          double wsum = 0.0;
          for (std::size_t e = 0; e < n_ee; ++e) {
            if (!(active & (1u << e))) continue;
            for (auto dof : chain.dofs) q[static_cast<std::size_t>(dof.value)] = ws.q_start[static_cast<std::size_t>(dof.value)];
            update_frames();
            pass(1u << e, false);
            const double w = chain.effectors[e].weight;
            for (auto dof : chain.dofs) ws.q_sum[static_cast<std::size_t>(dof.value)] += w * q[static_cast<std::size_t>(dof.value)];
            wsum += w;
          }
          for (auto dof : chain.dofs) {
            const auto d = static_cast<std::size_t>(dof.value);
            q[d] = ws.q_sum[d] / wsum;
            if (common.limits) dm.clamp(dof, q);
          }
          update_frames();
          done = check_tolerance && within_tolerance();
          break;
        }
      }
      if (done) {
        r.converged = true;
        r.criterion = StopCriterion::tolerance;
        break;
      }
      if (opt.mode != MultiEffector::state_averaging) update_frames();
      if (optimality && (it + 1) % round == 0) {
        const double f = cost();
        if (sweep_step() <= common.step_tolerance_rad) r.criterion = StopCriterion::step;
        else if (std::abs(f_before - f) <= common.linear_cost_tolerance * f_before) r.criterion = StopCriterion::cost;
        if (converged(r.criterion)) {
          r.converged = true;
          break;
        }
        f_before = f;
        save_sweep_start();
      }
    }
    fill_report(r);
    return r;
  }
};

}  // namespace

ChainReport solve_ccd(const model::Skeleton& s, const anatomy::DofModel& dm, const Chain& chain,
                      std::span<const Target> targets, const ParentFrame& parent, std::span<double> q,
                      const SolverOptions& common, const CcdOptions& options, CcdWorkspace& ws) {
  if (targets.size() != chain.effectors.size())
    throw std::invalid_argument("solve_ccd: " + std::to_string(targets.size()) + " targets for " +
                                std::to_string(chain.effectors.size()) + " end effectors");
  if (q.size() != dm.size()) throw std::invalid_argument("solve_ccd: q has the wrong size");
  if (ws.frames.joint_rotation.size() != s.joint_count() || ws.frames.axis.size() != dm.size())
    throw std::invalid_argument("solve_ccd: workspace was sized for another model");
  if (ws.q_sweep.size() != dm.size()) throw std::invalid_argument("solve_ccd: workspace was sized for another model");
  Solver solver{s, dm, chain, targets, parent, q, common, options, ws, chain.effectors.size(),
                common.tolerance_m * common.tolerance_m, common.convergence == Convergence::tolerance};
  return solver.run();
}

}  // namespace rameno::ik
