#pragma once
/// \file
/// A gradual solver: damped least squares on the geometric Jacobian (thesis §4.3, eqs. 4.17–4.20;
/// SPEC §12), with per-DOF dynamic stiffness, Baerlocher & Boulic's clamping of limits, and the
/// shoulder rhythm as a null-space secondary task. The thesis's conclusion (§10.2.5, §10.3.2) is
/// that dynamic stiffness needs a method that reaches the solution in small steps, which CCD does
/// not; docs/SOLVERS.md gives the equations and the measurements.
///
/// One iteration, for the chain's active DOFs with stiffness w_k ∈ [0, 1] (W = diag w):
///   e    = stacked effector errors (each position error clamped to max_error_m), rows weighted
///          by √(effector weight · position or orientation weight)
///   J_W  = J W                                                        (weighted columns)
///   Δy   = Σ_i σ_i / (σ_i² + λ_i²) v_i u_iᵀ e  + (I − J_W⁺ J_W) z     (eqs. 4.18, 4.19)
///          with λ_i² = λ_max² (1 − (σ_i/ε)²) for σ_i < ε, else 0      (adaptive damping)
///   Δq   = W Δy, scaled so that max |Δq_k| ≤ max_step_rad
/// or, with the transpose method (eq. 4.20), Δy = α J_Wᵀ e, α = ⟨e, J_W J_Wᵀ e⟩ / |J_W J_Wᵀ e|².
/// A DOF whose step would cross a limit is set on it and its column removed; the rest is solved
/// again for what remains of the error (Baerlocher & Boulic 2004). Every iteration starts with all
/// DOFs active again, so a clamped DOF is released as soon as the solution moves it back inside.
/// A step that would increase the effectors' error is halved (the error never increases). When
/// the solve stops: DlsOptions, below.

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "rameno/anatomy/dof_model.hpp"
#include "rameno/anatomy/isb_frames.hpp"
#include "rameno/anatomy/rhythm.hpp"
#include "rameno/ik/ccd.hpp"
#include "rameno/ik/chain.hpp"
#include "rameno/ik/jacobian.hpp"
#include "rameno/ik/solver_options.hpp"

namespace rameno::ik {

/// Which solver moves the chains.
enum class SolverKind {
  ccd,  ///< Cyclic Coordinate Descent (ik/ccd.hpp), the thesis's method
  dls,  ///< damped least squares with the null-space secondary task
  jt,   ///< Jacobian transpose (eq. 4.20)
  lm,   ///< every chain at once: whole-body Levenberg–Marquardt (ik/whole_body.hpp)
};
/// "ccd", "dls", "jt", "lm"; nullopt otherwise.
[[nodiscard]] std::optional<SolverKind> parse_solver_kind(std::string_view name);
[[nodiscard]] std::string_view solver_kind_name(SolverKind kind);

/// What is the Jacobian solvers' own; the convergence test and its tolerances, the iteration cap,
/// limits (clamped as an active set), stiffness (column weights) and weights they share with CCD
/// are in SolverOptions.
///
/// With Convergence::optimality a solve stops, converged, on the first of (SolverOptions' γ δ ε):
///   gradient: |W Jᵀ Ω e|∞ ≤ γ over the DOFs free to move (e not clamped: the gradient of ½F,
///             F = Σ_e w_e (w_p |e_p|² + w_o |e_o|²), the sum the steps lower);
///   step:     the accepted step's |Δq|∞ ≤ δ, or no halving of the step lowered F and the shortest
///             tried was below δ (F flat to rounding);
///   cost:     the accepted step lowered F by at most ε F (the transpose method, which converges
///             linearly: SolverOptions::linear_cost_tolerance);
/// unconverged when no halving of a step lowers F (`stalled`) or at the cap. The position errors
/// are then clamped to max_error_m all by one factor (the step keeps the Gauss–Newton direction, so
/// its fixed point is the optimum), not each on its own as with the tolerance test.
struct DlsOptions {
  bool transpose = false;               ///< the transpose method (eq. 4.20) instead of DLS
  /// Largest damping λ_max (metres: singular values of position rows are lever arms, m/rad).
  double damping_max = 0.02;
  /// Singular values below ε are damped, smoothly more as they approach 0 (metres).
  double damping_threshold = 0.04;
  double max_step_rad = 0.1;            ///< largest change of one DOF per iteration (the "gradual" step)
  double max_error_m = 0.05;            ///< each effector's position error is clamped to this per step
  /// Convergence::tolerance: stop (stalled, unless within tolerance) when the RMS effector error
  /// changes by less in a step. Optimality has its own tests instead.
  double min_error_change_m = 1e-7;
  int max_halvings = 8;                 ///< step halvings when a step would increase the error
  /// Gain of the rhythm secondary task (0 = off). Needs a RhythmTask; ignored by the transpose method.
  double rhythm_weight = 0.0;
  /// With the secondary task: once converged (tolerance: every effector within it; optimality: at
  /// the optimum of F), at most this many further iterations pursue it, stopping earlier when its
  /// projected step is below secondary_tolerance_rad. With the tolerance test the task's steps
  /// are first taken in every iteration too, whenever they lower the effectors' error.
  int secondary_iterations = 10;
  double secondary_tolerance_rad = 1e-3;
  /// Convergence::optimality: the task's further steps are kept while the RMS effector error stays
  /// within this distance of the optimum's (metres); the tolerance test keeps them while every
  /// effector stays within tolerance. docs/SOLVERS.md gives the measurement behind the value.
  double secondary_slack_m = 0.0005;
};

/// Humanoid info key prefix of a joint's recorded rest posture (+ the joint's name; the value
/// "x y z angle" is an SFRotation: the joint's rotation in its parent, unit axis, radians).
inline constexpr std::string_view kRestPostureInfo = "rameno.rest.";

/// The shoulder rhythm as a secondary task: the clavicle and scapula orientations (ISB frames,
/// relative to the thorax) that a published regression predicts for the current humerothoracic
/// plane of elevation and elevation (anatomy/rhythm.hpp), counted from the subject's own rest
/// girdle as the simulator does. Immutable; built once per model.
///
/// A subject model from `rameno calibrate` records the subject's static posture of the shoulder in
/// its Humanoid info (kRestPostureInfo + joint name); the rhythm's rest girdle and rest arm
/// direction are then the ones of that posture instead of the model's zero pose.
class RhythmTask {
 public:
  RhythmTask(const anatomy::IsbShoulderFrames& frames, anatomy::RhythmModel model);
  /// `frames`: the ISB frames of the segments at the model's zero pose; `rest`: the same segments'
  /// ISB frames (thorax coordinates of the zero pose) in the posture the rhythm counts from.
  RhythmTask(const anatomy::IsbShoulderFrames& frames, const anatomy::IsbShoulderFrames& rest,
             anatomy::RhythmModel model);
  /// From the skeleton's ISB landmarks and its recorded rest posture, if any; throws
  /// std::invalid_argument saying what is missing or which info entry is malformed.
  static RhythmTask for_skeleton(const model::Skeleton& s, anatomy::RhythmModel model);

  [[nodiscard]] const anatomy::IsbShoulderFrames& frames() const { return frames_; }
  /// Desired world orientations of the clavicle and scapula ISB frames given the world rotations
  /// of the thorax's and the humerus's joints.
  void desired(const Eigen::Matrix3d& thorax_world, const Eigen::Matrix3d& humerus_world, Eigen::Matrix3d& clavicle_isb_world,
               Eigen::Matrix3d& scapula_isb_world) const;
  /// How the desired frames turn with the humerus (for an exact Jacobian of the errors): the
  /// desired frames' angular velocities (world, per radian) with respect to the humerothoracic
  /// plane of elevation and elevation, the gradients of those two angles with respect to the
  /// humerus's world Y axis (per unit of its change), and that axis. `thorax_world` and
  /// `humerus_world` as for desired(). The rates are central differences of the rhythm (10⁻⁶ rad).
  struct Rates {
    Eigen::Vector3d clavicle[2], scapula[2];  ///< per plane of elevation, per elevation
    Eigen::Vector3d plane_gradient, elevation_gradient;
    Eigen::Vector3d humerus_axis;
  };
  void rates(const Eigen::Matrix3d& thorax_world, const Eigen::Matrix3d& humerus_world, Rates& out) const;
  /// Rotation vectors (world, radians) from the current clavicle and scapula ISB frames to the
  /// desired ones, given the world rotations of the thorax, SC, AC and GH joints.
  void errors(const Eigen::Matrix3d& thorax_world, const Eigen::Matrix3d& sc_world, const Eigen::Matrix3d& ac_world,
              const Eigen::Matrix3d& gh_world, Eigen::Vector3d& clavicle_error, Eigen::Vector3d& scapula_error) const;

 private:
  anatomy::IsbShoulderFrames frames_;
  anatomy::ShoulderRhythm rhythm_;
};

/// Largest Gram matrix the solver decomposes: min(rows, DOFs) ≤ 6 rows × kMaxEffectors.
inline constexpr int kMaxGram = 6 * static_cast<int>(kMaxEffectors);

/// Per-thread scratch of the DLS solver. Size it once (resize); a solve allocates nothing.
struct DlsWorkspace {
  using Gram = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxGram, kMaxGram>;
  using TaskVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxGram, 1>;
  ChainFrames frames;
  std::vector<double> jacobian, weighted;        ///< kMaxGram × DOFs each, column-major
  std::vector<double> w, dq, dy, z, tmp_n, q_old;  ///< DOF-sized
  std::vector<std::uint8_t> state;               ///< per chain DOF: 0 free, 1 fixed (stiffness 0), 2 clamped
  TaskVector e, e_left, tmp_m, coef;
  TaskVector e_full;                             ///< the weighted errors, not clamped (the gradient of F)
  Gram gram;
  std::unique_ptr<Eigen::SelfAdjointEigenSolver<Gram>> eigen;
  void resize(const model::Skeleton& s, const anatomy::DofModel& dm);

  DlsWorkspace() = default;
  DlsWorkspace(const DlsWorkspace& o);             ///< a deep copy (never shared between threads)
  DlsWorkspace& operator=(const DlsWorkspace& o);
  DlsWorkspace(DlsWorkspace&&) noexcept = default;
  DlsWorkspace& operator=(DlsWorkspace&&) noexcept = default;
  ~DlsWorkspace() = default;
};

/// Solves one chain in place (q: every DOF angle of the skeleton, radians; only the chain's DOFs
/// change). targets[e] belongs to chain.effectors[e]. `rhythm` (optional) drives the null space
/// when options.rhythm_weight > 0 and the chain moves the SC or the AC joint; the humerus is where
/// q poses it (in this chain or not). The thorax's world rotation is taken from the chain when the
/// chain moves it, else from `parent` when the thorax is the chain's top's parent, else from
/// `thorax_world` (the caller's forward kinematics); without any, the task is off.
/// Throws std::invalid_argument for wrong sizes.
ChainReport solve_dls(const model::Skeleton& s, const anatomy::DofModel& dm, const Chain& chain,
                      std::span<const Target> targets, const ParentFrame& parent, std::span<double> q,
                      const SolverOptions& common, const DlsOptions& options, DlsWorkspace& ws,
                      const RhythmTask* rhythm = nullptr, const Eigen::Matrix3d* thorax_world = nullptr);

}  // namespace rameno::ik
