#pragma once
/// \file
/// A fixed-size least-squares solver for one short chain (up to kFastMaxDofs DOFs, as the
/// SC–AC–GH shoulder chain's nine): Levenberg–Marquardt on the normal equations with a Cholesky
/// factorisation, the Jacobian taken analytically from the same world axes and pivots as
/// ik/jacobian.hpp, every matrix a fixed-size Eigen type on the stack. It solves the problem
/// solve_dls solves with Convergence::optimality (docs/SOLVERS.md, "Fixed-size least squares"):
///   F(q) = Σ_e w_e w_p |x_e − p_e(q)|²
/// over the chain's DOFs, with the DofModel's limits (an active set and a projection into the
/// box) and its stiffness, evaluated at the frame's starting posture, as column weights (Δq = W Δy;
/// a DOF of stiffness 0 does not move; at the optimum the weights change only which of equally
/// good postures a redundant chain stops at, never the cost). It
/// stops on the optimality tests of SolverOptions (γ, δ, ε; the same criteria as DLS), never lets
/// F increase, and allocates nothing. Positions only: a chain solve with orientation targets
/// (SolverOptions::orientation_weight > 0) belongs to solve_dls.
///
/// One iteration, for the free DOFs (stiffness > 0, not held on a limit the descent pushes against):
///   A = W Jᵀ Ω J W,  g = W Jᵀ Ω (x − p),  (A + μ a_max I) Δy = g,  Δq = W Δy
/// scaled so that |Δq|∞ ≤ max_step_rad, then q + Δq clamped into the box. A step that lowers F is
/// taken and μ shrinks (by 10, not below min_damping); one that does not is refused and μ grows
/// (by 10). The damping also fixes the step along a redundant chain's null space (AC and GH turn the
/// humerus about nearly one centre: J has rank 6 of 9 for three humerus markers), where the
/// Gauss–Newton system is singular.
///
/// FastChain holds what the solve reads of the model, immutable and shared by threads.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <span>

#include "rameno/anatomy/dof_model.hpp"
#include "rameno/ik/ccd.hpp"
#include "rameno/ik/chain.hpp"
#include "rameno/ik/frames.hpp"
#include "rameno/ik/solver_options.hpp"
#include "rameno/model/skeleton.hpp"

namespace rameno::ik {

/// Most DOFs and joints (moving or carried) of a chain the fixed-size solver takes.
inline constexpr int kFastMaxDofs = 12;
inline constexpr int kFastMaxJoints = 12;

/// The solver's own settings; the tolerances, the cap, limits, stiffness and w_p are SolverOptions'.
struct FastChainOptions {
  double initial_damping = 1e-6;  ///< μ₀, relative to the largest diagonal entry of A
  double min_damping = 1e-9;      ///< μ never falls below this (the null space stays damped)
  double max_damping = 1e10;      ///< past this no step lowers F: stalled
  /// |Δq|∞ of a step (trust region). Wide: the damping keeps a step short where the model is poor,
  /// and from the rest pose (an arm abducted 120°) a short cap costs iterations (docs/SOLVERS.md).
  double max_step_rad = 4.0;
};

class FastChain {
 public:
  /// Throws std::invalid_argument when the chain has more than kFastMaxDofs DOFs or kFastMaxJoints joints.
  FastChain(const model::Skeleton& s, const anatomy::DofModel& dm, const Chain& chain);
  /// Whether a chain fits the fixed sizes.
  [[nodiscard]] static bool fits(const Chain& chain);

  [[nodiscard]] int dof_count() const { return n_; }
  [[nodiscard]] int effector_count() const { return n_ee_; }
  [[nodiscard]] const Chain& chain() const { return *chain_; }

  /// World positions of the chain's effectors (effector order) for angles q (every DOF of the
  /// skeleton), the top joint hanging from `parent`; with J, also the Jacobian ∂p/∂q (3 rows per
  /// effector, effector order; columns in Chain::dofs order). Allocates nothing.
  void kinematics(const ParentFrame& parent, std::span<const double> q, std::span<Eigen::Vector3d> positions,
                  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3 * static_cast<int>(kMaxEffectors), kFastMaxDofs>* J =
                      nullptr) const;

  struct JointData {
    std::int32_t parent = -1;          ///< local index; −1: the chain's parent frame
    std::int32_t joint = 0;            ///< model JointId
    Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< rest centre (model space)
    std::int32_t dof_count = 0;        ///< DOFs this chain moves at the joint (0: carried, rotated by q as given)
    std::array<std::int32_t, 3> column{};  ///< columns (Chain::dofs order) outermost first
  };
  struct ColumnData {
    std::int32_t q_index = 0;          ///< index into q
    std::int32_t joint = 0;            ///< local joint
    Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  ///< rest axis, model space
    std::uint32_t moves = 0;           ///< bit e: moves effector e
    double lower = 0.0, upper = 0.0;   ///< the DOF's box (radians)
    bool flips = false;                ///< its range shifts with another DOF (second swing): DofModel::range
  };
  struct EffectorData {
    std::int32_t joint = 0;            ///< local joint
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< site − joint centre (model space)
    double weight = 1.0;
  };
  [[nodiscard]] std::span<const JointData> joints() const { return {joints_.data(), static_cast<std::size_t>(n_joints_)}; }
  [[nodiscard]] std::span<const ColumnData> columns() const { return {columns_.data(), static_cast<std::size_t>(n_)}; }
  [[nodiscard]] std::span<const EffectorData> effectors() const { return {effectors_.data(), static_cast<std::size_t>(n_ee_)}; }

 private:
  const Chain* chain_ = nullptr;
  int n_ = 0, n_joints_ = 0, n_ee_ = 0;
  std::array<JointData, kFastMaxJoints> joints_{};
  std::array<ColumnData, kFastMaxDofs> columns_{};
  std::array<EffectorData, kMaxEffectors> effectors_{};
  const model::Skeleton* skeleton_ = nullptr;
  const anatomy::DofModel* dm_ = nullptr;

  friend ChainReport solve_fast_chain(const FastChain&, std::span<const Target>, const ParentFrame&, std::span<double>,
                                      const SolverOptions&, const FastChainOptions&);
};

/// Solves the chain in place (q: every DOF angle of the skeleton, radians; only the chain's DOFs
/// change) at the least-squares optimum (SolverOptions' optimality tests, whatever its
/// `convergence`). targets[e] belongs to the chain's effector e; inactive targets are left out.
/// The FastChain keeps references to the skeleton, DOF model and chain it was built from.
/// Throws std::invalid_argument for wrong sizes or orientation targets with orientation_weight > 0.
ChainReport solve_fast_chain(const FastChain& fc, std::span<const Target> targets, const ParentFrame& parent,
                             std::span<double> q, const SolverOptions& common, const FastChainOptions& options = {});

}  // namespace rameno::ik
