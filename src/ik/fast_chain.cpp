#include "rameno/ik/fast_chain.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace rameno::ik {

namespace fast_detail {

/// R(a, θ) = cos θ I + sin θ [a]× + (1 − cos θ) a aᵀ for a unit axis a.
inline Eigen::Matrix3d axis_rotation(const Eigen::Vector3d& a, double angle) {
  const double c = std::cos(angle), s = std::sin(angle), t = 1.0 - c;
  Eigen::Matrix3d r;
  r(0, 0) = c + t * a.x() * a.x();
  r(1, 1) = c + t * a.y() * a.y();
  r(2, 2) = c + t * a.z() * a.z();
  const double xy = t * a.x() * a.y(), xz = t * a.x() * a.z(), yz = t * a.y() * a.z();
  r(0, 1) = xy - s * a.z();
  r(1, 0) = xy + s * a.z();
  r(0, 2) = xz + s * a.y();
  r(2, 0) = xz - s * a.y();
  r(1, 2) = yz - s * a.x();
  r(2, 1) = yz + s * a.x();
  return r;
}

/// World frames of the chain in one posture: what one evaluation of F and its Jacobian reads.
struct Frames {
  std::array<Eigen::Matrix3d, kFastMaxJoints> rotation;
  std::array<Eigen::Vector3d, kFastMaxJoints> position;
  std::array<Eigen::Vector3d, kFastMaxDofs> axis;   // world axis per column
  std::array<Eigen::Vector3d, kMaxEffectors> ee;    // world effector positions
};

}  // namespace fast_detail

using namespace fast_detail;

bool FastChain::fits(const Chain& chain) {
  return chain.dofs.size() <= static_cast<std::size_t>(kFastMaxDofs) &&
         chain.joints.size() <= static_cast<std::size_t>(kFastMaxJoints) && chain.effectors.size() <= kMaxEffectors;
}

FastChain::FastChain(const model::Skeleton& s, const anatomy::DofModel& dm, const Chain& chain)
    : chain_(&chain), skeleton_(&s), dm_(&dm) {
  if (!fits(chain))
    throw std::invalid_argument("FastChain: chain \"" + chain.name + "\" has " + std::to_string(chain.dofs.size()) +
                                " DOFs and " + std::to_string(chain.joints.size()) + " joints; at most " +
                                std::to_string(kFastMaxDofs) + " and " + std::to_string(kFastMaxJoints));
  n_ = static_cast<int>(chain.dofs.size());
  n_joints_ = static_cast<int>(chain.joints.size());
  n_ee_ = static_cast<int>(chain.effectors.size());
  auto local = [&](model::JointId j) -> std::int32_t {
    for (int i = 0; i < n_joints_; ++i)
      if (chain.joints[static_cast<std::size_t>(i)] == j) return i;
    return -1;
  };
  for (int i = 0; i < n_joints_; ++i) {
    const model::JointId j = chain.joints[static_cast<std::size_t>(i)];
    const model::Joint& joint = s.joint(j);
    JointData& d = joints_[static_cast<std::size_t>(i)];
    d.joint = j.value;
    d.center = joint.center;
    d.parent = (j == chain.top || !joint.parent) ? -1 : local(*joint.parent);
    if (d.parent < 0 && j != chain.top && joint.parent)
      throw std::invalid_argument("FastChain: joint " + joint.name + " hangs from a joint outside the chain");
  }
  // Columns in Chain::dofs order (deepest joint first, innermost DOF first); per joint the
  // columns outermost first, the order the frames are composed in.
  for (int k = 0; k < n_; ++k) {
    const anatomy::DofIndex dof = chain.dofs[static_cast<std::size_t>(k)];
    ColumnData& c = columns_[static_cast<std::size_t>(k)];
    c.q_index = dof.value;
    c.joint = chain.dof_joint_slot[static_cast<std::size_t>(k)];
    c.axis = dm.dof(dof).axis;
    c.moves = chain.moves[static_cast<std::size_t>(k)];
    c.lower = dm.dof(dof).lower;
    c.upper = dm.dof(dof).upper;
    c.flips = dm.flip_controller(dof).has_value();
  }
  for (int k = 0; k < n_;) {
    const std::int32_t slot = columns_[static_cast<std::size_t>(k)].joint;
    const auto& jd = dm.joint(model::JointId{joints_[static_cast<std::size_t>(slot)].joint});
    JointData& d = joints_[static_cast<std::size_t>(slot)];
    d.dof_count = jd.count;
    // chain.dofs lists the joint's DOFs innermost first (k .. k + count − 1).
    for (std::int32_t m = 0; m < jd.count; ++m) d.column[static_cast<std::size_t>(m)] = k + jd.count - 1 - m;
    k += jd.count;
  }
  for (int e = 0; e < n_ee_; ++e) {
    const model::Site& site = s.site(chain.effectors[static_cast<std::size_t>(e)].site);
    EffectorData& d = effectors_[static_cast<std::size_t>(e)];
    d.joint = local(site.joint);
    d.offset = site.position - s.joint(site.joint).center;
    d.weight = chain.effectors[static_cast<std::size_t>(e)].weight;
  }
}

namespace fast_detail {

/// Forward kinematics of the chain; `carried` holds the rotation of each joint the chain does not
/// move (from q, fixed during the solve).
void chain_frames(const FastChain& fc, const ParentFrame& parent, std::span<const double> q,
                  const std::array<Eigen::Matrix3d, kFastMaxJoints>& carried, Frames& f) {
  const auto joints = fc.joints();
  const auto cols = fc.columns();
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const FastChain::JointData& j = joints[i];
    const bool top = j.parent < 0;
    const Eigen::Matrix3d& rp = top ? parent.rotation : f.rotation[static_cast<std::size_t>(j.parent)];
    const Eigen::Vector3d& pp = top ? parent.position : f.position[static_cast<std::size_t>(j.parent)];
    const Eigen::Vector3d& cp = top ? parent.center : joints[static_cast<std::size_t>(j.parent)].center;
    f.position[i] = pp + rp * (j.center - cp);
    if (j.dof_count == 0) {
      f.rotation[i] = rp * carried[i];
      continue;
    }
    Eigen::Matrix3d running = rp;
    for (std::int32_t m = 0; m < j.dof_count; ++m) {
      const auto c = static_cast<std::size_t>(j.column[static_cast<std::size_t>(m)]);
      f.axis[c] = running * cols[c].axis;
      running = running * axis_rotation(cols[c].axis, q[static_cast<std::size_t>(cols[c].q_index)]);
    }
    f.rotation[i] = running;
  }
  const auto ees = fc.effectors();
  for (std::size_t e = 0; e < ees.size(); ++e) {
    const auto j = static_cast<std::size_t>(ees[e].joint);
    f.ee[e] = f.position[j] + f.rotation[j] * ees[e].offset;
  }
}

void carried_rotations(const FastChain& fc, const anatomy::DofModel& dm, std::span<const double> q,
                       std::array<Eigen::Matrix3d, kFastMaxJoints>& carried) {
  const auto joints = fc.joints();
  for (std::size_t i = 0; i < joints.size(); ++i)
    carried[i] = joints[i].dof_count == 0 ? dm.joint_rotation(model::JointId{joints[i].joint}, q).toRotationMatrix()
                                          : Eigen::Matrix3d::Identity();
}

enum : std::uint8_t { kFree = 0, kFixed = 1, kHeld = 2 };

/// Solves M x = b in place (b becomes x) by the Cholesky factorisation M = L Lᵀ of its lower
/// triangle, unrolled for the fixed size N. False when M is not positive definite.
template <int N>
bool cholesky_solve(Eigen::Matrix<double, N, N>& M, Eigen::Matrix<double, N, 1>& b) {
#pragma GCC unroll 12
  for (int j = 0; j < N; ++j) {
    double d = M(j, j);
#pragma GCC unroll 12
    for (int k = 0; k < j; ++k) d -= M(j, k) * M(j, k);
    if (!(d > 0.0)) return false;
    d = std::sqrt(d);
    M(j, j) = d;
    const double inv = 1.0 / d;
#pragma GCC unroll 12
    for (int i = j + 1; i < N; ++i) {
      double v = M(i, j);
#pragma GCC unroll 12
      for (int k = 0; k < j; ++k) v -= M(i, k) * M(j, k);
      M(i, j) = v * inv;
    }
  }
  for (int i = 0; i < N; ++i) {  // L y = b
    double v = b[i];
    for (int k = 0; k < i; ++k) v -= M(i, k) * b[k];
    b[i] = v / M(i, i);
  }
  for (int i = N; i-- > 0;) {  // Lᵀ x = y
    double v = b[i];
    for (int k = i + 1; k < N; ++k) v -= M(k, i) * b[k];
    b[i] = v / M(i, i);
  }
  return true;
}

/// The LM iterations for a chain of N DOFs: every matrix N × N on the stack.
template <int N>
struct LmSolver {
  using MatN = Eigen::Matrix<double, N, N>;
  using VecN = Eigen::Matrix<double, N, 1>;

  const FastChain& fc;
  const anatomy::DofModel& dm;
  std::span<const Target> targets;
  const ParentFrame& parent;
  std::span<double> q;
  const SolverOptions& common;
  const FastChainOptions& opt;

  std::array<Eigen::Matrix3d, kFastMaxJoints> carried;
  std::array<double, kMaxEffectors> weight{};  // w_e w_p, 0 for an inactive target
  Frames buffer_a, buffer_b;
  Frames* frames = &buffer_a;  // the accepted posture's
  Frames* trial = &buffer_b;   // a step's

  double cost(const Frames& f) const {
    double F = 0.0;
    for (int e = 0; e < fc.effector_count(); ++e)
      if (weight[static_cast<std::size_t>(e)] > 0.0)
        F += weight[static_cast<std::size_t>(e)] * (targets[static_cast<std::size_t>(e)].position - f.ee[static_cast<std::size_t>(e)]).squaredNorm();
    return F;
  }

  ChainReport run() {
    ChainReport r;
    const int n_ee = fc.effector_count();
    r.effector_count = static_cast<std::size_t>(n_ee);
    bool any = false;
    for (int e = 0; e < n_ee; ++e) {
      const bool active = targets[static_cast<std::size_t>(e)].active();
      weight[static_cast<std::size_t>(e)] = active ? fc.effectors()[static_cast<std::size_t>(e)].weight * common.position_weight : 0.0;
      any = any || active;
    }
    carried_rotations(fc, dm, q, carried);
    chain_frames(fc, parent, q, carried, *frames);
    if (!any) {
      r.converged = true;
      r.criterion = StopCriterion::no_data;
      report(r);
      return r;
    }
    const auto cols = fc.columns();
    double F = cost(*frames);
    double mu = opt.initial_damping;
    r.criterion = StopCriterion::iterations;
    VecN w, g, dy, dq;
    MatN A;  // W Jᵀ Ω J W (lower triangle)
    std::array<std::uint8_t, N> state{};
    std::array<double, N> lower{}, upper{}, q_old{};
    for (int k = 0; k < N; ++k) {
      const auto& col = cols[static_cast<std::size_t>(k)];
      w[k] = common.stiffness ? std::clamp(dm.stiffness(anatomy::DofIndex{col.q_index}, q), 0.0, 1.0) : 1.0;
      lower[static_cast<std::size_t>(k)] = common.limits ? col.lower : -std::numeric_limits<double>::infinity();
      upper[static_cast<std::size_t>(k)] = common.limits ? col.upper : std::numeric_limits<double>::infinity();
    }
    int it = 0;
    bool refresh = true;  // the frames changed: A and g are to be built anew
    bool accepted_last = true;
    while (it < common.max_iterations) {
      if (refresh) {
        // A = W Jᵀ Ω J W and g = W Jᵀ Ω (x − p), accumulated effector by effector over the columns
        // that move it (the Jacobian's column k for effector e: a_k × (p_e − c_k)).
        // Ranges in the current posture: only a second swing's moves with the angles.
        if (common.limits)
          for (int k = 0; k < N; ++k)
            if (cols[static_cast<std::size_t>(k)].flips) {
              const anatomy::Range rg = dm.range(anatomy::DofIndex{cols[static_cast<std::size_t>(k)].q_index}, q);
              lower[static_cast<std::size_t>(k)] = rg.lower;
              upper[static_cast<std::size_t>(k)] = rg.upper;
            }
        A.setZero();
        g.setZero();
        for (int e = 0; e < n_ee; ++e) {
          const double we = weight[static_cast<std::size_t>(e)];
          if (we == 0.0) continue;
          const Eigen::Vector3d& p = frames->ee[static_cast<std::size_t>(e)];
          const Eigen::Vector3d res = targets[static_cast<std::size_t>(e)].position - p;
          Eigen::Matrix<double, 3, N> C;
          for (int k = 0; k < N; ++k) {
            const auto& col = cols[static_cast<std::size_t>(k)];
            if (col.moves & (1u << e))
              C.col(k) = w[k] * frames->axis[static_cast<std::size_t>(k)].cross(p - frames->position[static_cast<std::size_t>(col.joint)]);
            else
              C.col(k).setZero();
          }
          const Eigen::Matrix<double, N, 3> Ct = we * C.transpose();
          A.noalias() += Ct.lazyProduct(C);
          g.noalias() += Ct * res;
        }
        // The active set: fixed DOFs, and DOFs on a limit that the descent pushes against.
        double gradient = 0.0;
        for (int k = 0; k < N; ++k) {
          const double qk = q[static_cast<std::size_t>(cols[static_cast<std::size_t>(k)].q_index)];
          if (w[k] <= 0.0) state[static_cast<std::size_t>(k)] = kFixed;
          else if ((qk >= upper[static_cast<std::size_t>(k)] && g[k] > 0.0) || (qk <= lower[static_cast<std::size_t>(k)] && g[k] < 0.0))
            state[static_cast<std::size_t>(k)] = kHeld;
          else {
            state[static_cast<std::size_t>(k)] = kFree;
            gradient = std::max(gradient, std::abs(g[k]));  // g is already W-scaled: |w_k (Jᵀ Ω e)_k|
          }
        }
        if (gradient <= common.gradient_tolerance) {
          r.criterion = StopCriterion::gradient;
          break;
        }
        for (int k = 0; k < N; ++k)
          if (state[static_cast<std::size_t>(k)] != kFree) {
            A.row(k).setZero();
            A.col(k).setZero();
            g[k] = 0.0;
          }
        refresh = false;
      }
      const double a_max = std::max(A.diagonal().maxCoeff(), 1e-300);
      MatN damped = A;
      for (int k = 0; k < N; ++k) damped(k, k) += state[static_cast<std::size_t>(k)] == kFree ? mu * a_max : 1.0;
      dy = g;
      if (!cholesky_solve<N>(damped, dy)) {  // not positive definite to rounding: damp more
        mu *= 10.0;
        if (mu > opt.max_damping) {
          r.criterion = StopCriterion::stalled;
          break;
        }
        continue;
      }
      dq = w.cwiseProduct(dy);
      double largest = dq.cwiseAbs().maxCoeff();
      if (largest > opt.max_step_rad) {
        dq *= opt.max_step_rad / largest;
        largest = opt.max_step_rad;
      }
      ++it;
      for (int k = 0; k < N; ++k) {
        const auto qi = static_cast<std::size_t>(cols[static_cast<std::size_t>(k)].q_index);
        q_old[static_cast<std::size_t>(k)] = q[qi];
        double next = q[qi] + dq[k];
        // A DOF already outside its range (the second-swing rule moved it) may move back in, never further out.
        const double lo = std::min(lower[static_cast<std::size_t>(k)], q[qi]), hi = std::max(upper[static_cast<std::size_t>(k)], q[qi]);
        next = std::clamp(next, lo, hi);
        q[qi] = next;
      }
      double step = 0.0;
      for (int k = 0; k < N; ++k)
        step = std::max(step, std::abs(q[static_cast<std::size_t>(cols[static_cast<std::size_t>(k)].q_index)] - q_old[static_cast<std::size_t>(k)]));
      // The step test before the step is taken: once the undamped-regime step (the last one was
      // accepted, μ shrinking) has vanished, F cannot change by more than rounding along it.
      if (accepted_last && step <= common.step_tolerance_rad) {
        for (int k = 0; k < N; ++k) q[static_cast<std::size_t>(cols[static_cast<std::size_t>(k)].q_index)] = q_old[static_cast<std::size_t>(k)];
        r.criterion = StopCriterion::step;
        break;
      }
      chain_frames(fc, parent, q, carried, *trial);
      const double F_new = cost(*trial);
      accepted_last = F_new <= F;
      if (accepted_last) {
        std::swap(frames, trial);
        const double before = F;
        F = F_new;
        mu = std::max(mu / 10.0, opt.min_damping);
        refresh = true;
        if (step <= common.step_tolerance_rad) {
          r.criterion = StopCriterion::step;
          break;
        }
        if (before - F <= common.cost_tolerance * before) {
          r.criterion = StopCriterion::cost;
          break;
        }
      } else {
        for (int k = 0; k < N; ++k) q[static_cast<std::size_t>(cols[static_cast<std::size_t>(k)].q_index)] = q_old[static_cast<std::size_t>(k)];
        // A refused step below δ: F is flat there to rounding, the optimum (as DLS counts it).
        if (step <= common.step_tolerance_rad) {
          r.criterion = StopCriterion::step;
          break;
        }
        mu *= 10.0;
        if (mu > opt.max_damping) {
          r.criterion = StopCriterion::stalled;
          break;
        }
      }
    }
    r.iterations = it;
    r.converged = converged(r.criterion);
    report(r);
    return r;
  }

  void report(ChainReport& r) const {
    for (int e = 0; e < fc.effector_count(); ++e)
      r.residual_m[static_cast<std::size_t>(e)] = targets[static_cast<std::size_t>(e)].active()
                                                      ? (frames->ee[static_cast<std::size_t>(e)] - targets[static_cast<std::size_t>(e)].position).norm()
                                                      : std::numeric_limits<double>::quiet_NaN();
  }
};

template <int N>
ChainReport run_solver(const FastChain& fc, const anatomy::DofModel& dm, std::span<const Target> targets,
                       const ParentFrame& parent, std::span<double> q, const SolverOptions& common,
                       const FastChainOptions& options) {
  LmSolver<N> s{fc, dm, targets, parent, q, common, options, {}, {}, {}, {}};
  return s.run();
}

}  // namespace fast_detail

void FastChain::kinematics(const ParentFrame& parent, std::span<const double> q, std::span<Eigen::Vector3d> positions,
                           Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3 * static_cast<int>(kMaxEffectors), kFastMaxDofs>* J) const {
  if (q.size() != dm_->size() || positions.size() != static_cast<std::size_t>(n_ee_))
    throw std::invalid_argument("FastChain::kinematics: wrong sizes");
  std::array<Eigen::Matrix3d, kFastMaxJoints> carried;
  carried_rotations(*this, *dm_, q, carried);
  Frames f;
  chain_frames(*this, parent, q, carried, f);
  for (int e = 0; e < n_ee_; ++e) positions[static_cast<std::size_t>(e)] = f.ee[static_cast<std::size_t>(e)];
  if (!J) return;
  J->setZero(3 * n_ee_, n_);
  for (int e = 0; e < n_ee_; ++e)
    for (int k = 0; k < n_; ++k) {
      const ColumnData& c = columns_[static_cast<std::size_t>(k)];
      if (c.moves & (1u << e))
        J->block<3, 1>(3 * e, k) = f.axis[static_cast<std::size_t>(k)].cross(f.ee[static_cast<std::size_t>(e)] - f.position[static_cast<std::size_t>(c.joint)]);
    }
}

ChainReport solve_fast_chain(const FastChain& fc, std::span<const Target> targets, const ParentFrame& parent,
                             std::span<double> q, const SolverOptions& common, const FastChainOptions& options) {
  if (targets.size() != static_cast<std::size_t>(fc.n_ee_))
    throw std::invalid_argument("solve_fast_chain: " + std::to_string(targets.size()) + " targets for " +
                                std::to_string(fc.n_ee_) + " end effectors");
  if (q.size() != fc.dm_->size()) throw std::invalid_argument("solve_fast_chain: q has the wrong size");
  if (common.orientation_weight > 0.0)
    for (const auto& t : targets)
      if (t.orientation) throw std::invalid_argument("solve_fast_chain: orientation targets need solve_dls");
  if (!(options.max_step_rad > 0.0) || !(options.initial_damping > 0.0) || !(options.min_damping > 0.0))
    throw std::invalid_argument("solve_fast_chain: the step limit and the damping must be positive");
  const anatomy::DofModel& dm = *fc.dm_;
  switch (fc.n_) {
    case 1: return run_solver<1>(fc, dm, targets, parent, q, common, options);
    case 2: return run_solver<2>(fc, dm, targets, parent, q, common, options);
    case 3: return run_solver<3>(fc, dm, targets, parent, q, common, options);
    case 4: return run_solver<4>(fc, dm, targets, parent, q, common, options);
    case 5: return run_solver<5>(fc, dm, targets, parent, q, common, options);
    case 6: return run_solver<6>(fc, dm, targets, parent, q, common, options);
    case 7: return run_solver<7>(fc, dm, targets, parent, q, common, options);
    case 8: return run_solver<8>(fc, dm, targets, parent, q, common, options);
    case 9: return run_solver<9>(fc, dm, targets, parent, q, common, options);
    case 10: return run_solver<10>(fc, dm, targets, parent, q, common, options);
    case 11: return run_solver<11>(fc, dm, targets, parent, q, common, options);
    default: return run_solver<12>(fc, dm, targets, parent, q, common, options);
  }
}

}  // namespace rameno::ik
