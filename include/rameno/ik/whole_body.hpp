#pragma once
/// \file
/// One least-squares problem over the whole body: every DOF of every chain of a plan at once, and
/// every marker that drives one of them, solved by Levenberg–Marquardt (docs/SOLVERS.md,
/// "Whole-body least squares"). The chain-by-chain solvers (ik/ccd.hpp, ik/dls.hpp) solve a chain
/// from the posture its ancestors reached, so a forearm marker never informs the humerus and a
/// hand marker never the elbow; here each marker informs every DOF above it.
///
/// The problem, for the DOFs q of the plan's chains (radians), the active markers i with targets
/// x_i and model Sites p_i(q) (metres), marker weights w_i and a robust loss ρ (quadratic without):
///   F(q) = Σ_i w_i ρ(|p_i(q) − x_i|)  +  ½ λ_t² |q − q₀|²  +  ½ σ² (|e_cl(q)|² + |e_sc(q)|²)
/// with q₀ the starting posture (the previous frame's solution with a warm start: the optional
/// temporal regularisation), and e_cl, e_sc the rotation vectors from the clavicle's and the
/// scapula's ISB frames to where the shoulder rhythm puts them (ik/dls.hpp RhythmTask; optional).
/// ρ is applied by iteratively reweighted least squares: the Gauss–Newton model of each iteration
/// weights marker i by w_i ρ'(r_i)/r_i at the current residual r_i.
///
/// The Jacobian is block sparse: marker i's three rows are non-zero only in the columns of the DOFs
/// of its Site's joint and that joint's ancestors, ∂p_i/∂q_k = a_k × (p_i − c_k) (ik/jacobian.hpp);
/// JᵀΩJ is accumulated block by block over those columns. Dynamic stiffness w_k ∈ [0, 1] scales
/// the columns as in the DLS solver (the step is taken in y with Δq = W y; a DOF of stiffness 0
/// does not move); limits are kept by an active set (a DOF on its limit whose descent points out
/// is held there for the iteration) and by projecting each step into the box.
///
/// A frame has converged when one of the optimality criteria holds, checked in this order:
///   gradient: max_k |w_k g_k| over the free DOFs ≤ γ, g = ∇F;
///   step:     |Δq|_∞ ≤ δ;
///   cost:     an accepted step decreased F by less than ε F (relative),
/// with γ, δ and ε those of SolverOptions (DLS reads the same). It always tests optimality:
/// SolverOptions::convergence (the thesis's tolerance test) applies to the chain solvers, among
/// them the ones that solve the held chains and the warm start below. It stops without converging
/// when the iteration cap is reached or the damping grows past any use (no step decreases F). F
/// never increases.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "rameno/anatomy/dof_model.hpp"
#include "rameno/ik/dls.hpp"
#include "rameno/ik/plan.hpp"
#include "rameno/model/pose.hpp"
#include "rameno/model/skeleton.hpp"

namespace rameno::ik {

/// The loss ρ applied to each marker's distance r (metres).
enum class RobustLoss : std::uint8_t {
  none,    ///< ρ = r²/2: plain least squares
  huber,   ///< r²/2 within the scale k, k(r − k/2) beyond it: an outlier pulls with a constant force
  cauchy,  ///< (k²/2) ln(1 + r²/k²): an outlier's pull fades with its distance
};
/// "none", "huber", "cauchy"; parse returns nullopt otherwise.
[[nodiscard]] std::string_view robust_loss_name(RobustLoss l);
[[nodiscard]] std::optional<RobustLoss> parse_robust_loss(std::string_view name);

/// The rhythm term's σ (metres per radian) per unit of rhythm weight W (`rameno solve --rhythm W`):
/// with W = 1, a 10° deviation from the rhythm costs as much as a marker 8.7 mm off its Site.
inline constexpr double kRhythmMetresPerRadian = 0.05;

/// The whole-body solver's own settings; the optimality tolerances γ δ ε, the iteration cap,
/// limits, stiffness and position weight are SolverOptions' (ik/solver_options.hpp). Defaults:
/// docs/SOLVERS.md gives the reasons.
struct WholeBodyOptions {
  double initial_damping = 1e-3;      ///< μ₀, relative to the largest diagonal entry of JᵀΩJ
  double max_step_rad = 0.5;          ///< a longer step is scaled down (trust region)
  /// λ_t (metres per radian): pull toward the starting posture; 0 = none.
  double temporal_weight = 0.0;
  RobustLoss loss = RobustLoss::none;
  double loss_scale_m = 0.01;         ///< k of the robust loss
  /// σ (metres per radian) of the rhythm term; 0 = none. Needs a RhythmTask.
  double rhythm_weight = 0.0;
  /// A frame that starts from the rest pose is first solved chain by chain with DLS (the chain
  /// hierarchy as warm start), so that the joint problem starts near the right basin.
  bool chain_warm_start = true;
};

/// The plan's chains as one problem; immutable, built once per plan, shared by threads.
///
/// A chain with more DOFs than three per marker of its own and of every chain below it — as a spine
/// of 51 DOFs under one vt1 marker and the arm's six — is *held*: it is solved first on its own, as
/// the chain hierarchy does, and stays out of the joint problem. Otherwise the markers below it
/// would turn it freely (the arm's own DOFs make up for any turn of the thorax):
/// measured on a simulated abduction (thesis markers, no soft-tissue artefact), letting the arm's
/// markers move the spine put the humerothoracic angle 11.9° RMS off the truth, holding it 1.4°.
class WholeBody {
 public:
  /// Throws std::invalid_argument when the plan has no chain.
  WholeBody(const model::Skeleton& s, const anatomy::DofModel& dm, const Plan& plan);

  /// Per chain of the plan: held (solved on its own before the joint problem).
  [[nodiscard]] const std::vector<bool>& held_chains() const { return held_; }

  /// The DOFs solved for, ascending (pre-order: a parent's DOFs before its children's).
  [[nodiscard]] const std::vector<anatomy::DofIndex>& dofs() const { return dofs_; }
  /// The markers that drive them: indices into Plan::markers, each once.
  [[nodiscard]] const std::vector<std::size_t>& markers() const { return markers_; }
  /// Columns (indices into dofs()) of the DOFs that move marker m (an index into markers()).
  [[nodiscard]] std::span<const std::int32_t> columns_of(std::size_t m) const {
    return {columns_.data() + column_start_[m], column_start_[m + 1] - column_start_[m]};
  }
  [[nodiscard]] model::JointId dof_joint(std::size_t column) const { return dof_joint_[column]; }
  /// Column of DOF d, −1 when it is not solved for.
  [[nodiscard]] std::int32_t column_of(anatomy::DofIndex d) const { return column_of_[static_cast<std::size_t>(d.value)]; }
  /// The joints that carry solved DOFs, ascending.
  [[nodiscard]] const std::vector<std::int32_t>& joints() const { return joints_; }
  /// The fewest of those whose subtrees hold them all, ascending: the part of the skeleton whose
  /// frames a change of the solved DOFs moves (the solve's forward kinematics covers only the
  /// frame_joints() of it).
  [[nodiscard]] const std::vector<std::int32_t>& moving_subtrees() const { return moving_subtrees_; }
  /// The joints of those subtrees whose frames the solve reads, ascending: those with solved DOFs,
  /// those that carry a marker's Site or a bone of the rhythm, and every joint between them and the
  /// subtree's top. An arm's solve then leaves the hand's fingers alone.
  [[nodiscard]] const std::vector<std::int32_t>& frame_joints() const { return frame_joints_; }
  /// The rhythm's bones, thorax, clavicle, scapula and humerus, as anatomy::isb_shoulder_frames(s)
  /// finds them (none without the ISB landmarks): the only ones a RhythmTask may name in the solve
  /// (their frames are read, their columns known).
  [[nodiscard]] const std::optional<std::array<model::JointId, 4>>& rhythm_bones() const { return rhythm_bones_; }
  [[nodiscard]] model::SiteId site(std::size_t m) const { return site_[m]; }
  [[nodiscard]] double weight(std::size_t m) const { return weight_[m]; }
  /// The columns between the thorax and the humerus (ascending), which turn the rhythm's desired
  /// frames (through the humerus's direction), and per column which of its bones it turns relative
  /// to the thorax: bit 0 the clavicle, bit 1 the scapula. Empty without the ISB shoulder landmarks.
  [[nodiscard]] const std::vector<std::int32_t>& rhythm_humerus_columns() const { return rhythm_humerus_columns_; }
  [[nodiscard]] const std::vector<std::uint8_t>& rhythm_column_bones() const { return rhythm_column_bones_; }

 private:
  std::vector<bool> held_;
  std::vector<anatomy::DofIndex> dofs_;
  std::vector<model::JointId> dof_joint_;        // per column
  std::vector<std::int32_t> column_of_;          // per DOF of the model
  std::vector<std::int32_t> joints_;             // joints with solved DOFs, ascending
  std::vector<std::int32_t> moving_subtrees_;    // their subtrees' tops
  std::vector<std::int32_t> frame_joints_;       // the joints of those the solve reads, ascending
  std::optional<std::array<model::JointId, 4>> rhythm_bones_;
  std::vector<std::size_t> markers_;
  std::vector<model::SiteId> site_;              // per marker
  std::vector<double> weight_;                   // per marker
  std::vector<std::int32_t> columns_;            // concatenated per marker
  std::vector<std::size_t> column_start_;        // markers + 1
  std::vector<std::int32_t> rhythm_humerus_columns_;
  std::vector<std::uint8_t> rhythm_column_bones_;
};

/// Per-thread scratch; sized once for a problem, a solve then allocates nothing.
struct WholeBodyWorkspace {
  model::Pose pose;
  /// After a solve, current only for WholeBody::frame_joints, the joints above the moving subtrees
  /// and the markers' Sites.
  model::KinematicsWorkspace fk;
  std::vector<Eigen::Vector3d> axis, pivot;      ///< per column, world
  std::vector<Eigen::Vector3d> residual;         ///< per marker
  std::vector<Eigen::Vector3d> jacobian;         ///< scratch: one marker's Jacobian columns
  std::vector<double> irls;                      ///< per marker: w_i ρ'(r)/r
  std::vector<double> q_start, q_trial, w;
  std::vector<std::uint8_t> state;               ///< per column: free, fixed, held on a limit
  Eigen::MatrixXd A;                             ///< JᵀΩJ (+ regularisation), upper triangle
  /// The free columns' damped, scaled system (upper triangle) and its Cholesky factor, packed in
  /// the leading block.
  Eigen::MatrixXd A_free;
  Eigen::VectorXd g, y, y_free;                  ///< ∇F; the step Δq; the scaled right-hand side and solution (packed)
  std::vector<std::int32_t> free_columns;
  WholeBodyWorkspace(const model::Skeleton& s, const anatomy::DofModel& dm, const WholeBody& wb);
};

struct WholeBodyReport {
  StopCriterion criterion = StopCriterion::no_data;
  int iterations = 0;
  double cost = 0.0;             ///< F at the solution
  double marker_rms_m = 0.0;     ///< RMS distance of the active markers from their Sites
  double gradient = 0.0;         ///< max_k |w_k ∂F/∂q_k| at the solution
  std::size_t active_markers = 0;
  [[nodiscard]] bool converged() const { return ik::converged(criterion); }
};

/// Solves the frame in place: q (every DOF of the skeleton, radians) holds the start and receives
/// the solution; only wb.dofs() change. targets[m] is the measured position of wb.markers()[m]
/// (world, metres; not finite = missing). `root` places the humanoid (pose root rotation and
/// translation). `rhythm` is used when options.rhythm_weight > 0. Throws std::invalid_argument for
/// wrong sizes.
WholeBodyReport solve_whole_body(const model::Skeleton& s, const anatomy::DofModel& dm, const WholeBody& wb,
                                 std::span<const Eigen::Vector3d> targets, const Eigen::Quaterniond& root_rotation,
                                 const Eigen::Vector3d& root_translation, std::span<double> q,
                                 const SolverOptions& common, const WholeBodyOptions& options, WholeBodyWorkspace& ws,
                                 const RhythmTask* rhythm = nullptr);

}  // namespace rameno::ik
