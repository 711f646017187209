#pragma once
/// \file
/// The settings every solver reads (CCD, ik/ccd.hpp; damped least squares and the Jacobian
/// transpose, ik/dls.hpp; the whole-body solve, ik/whole_body.hpp): when a solve counts as
/// converged, how long to try, and which parts of the DOF model constrain it. What is one solver's
/// own lives in CcdOptions, DlsOptions or WholeBodyOptions, so that a trial solved by any method is
/// judged by the same tests and iteration cap (docs/SOLVERS.md, "Convergence").
///
/// Two convergence tests (Convergence):
///   optimality (default): the solve stops where the weighted sum of squared effector errors
///     F = Σ_i w_i |e_i|² cannot be lowered any more: its gradient vanished (≤ γ), the step
///     vanished (≤ δ), or the last step lowered F by at most ε F. Noisy markers are then fitted as
///     well as the model allows, however far that is from them.
///   tolerance (the thesis's, §7.3, §9): the solve stops as soon as every active effector is within
///     tolerance_m; otherwise it runs to the iteration cap (the experiment series compares solvers
///     at 2 cm and 1000 iterations). On noisy markers and a tolerance below the noise no frame
///     converges, and each runs to the cap.

#include <cstdint>
#include <optional>
#include <string_view>

namespace rameno::ik {

/// Which test ends a solve.
enum class Convergence : std::uint8_t {
  optimality,  ///< at the least-squares optimum: gradient, step or relative decrease of F
  tolerance,   ///< every active effector within SolverOptions::tolerance_m (thesis)
};
/// "optimality", "tolerance"; parse returns nullopt for any other name.
[[nodiscard]] std::string_view convergence_name(Convergence c);
[[nodiscard]] std::optional<Convergence> parse_convergence(std::string_view name);

/// What ended a solve (a chain's, ik/ccd.hpp ChainReport; a frame's, ik/trial_solver.hpp; the
/// whole-body solve's). The first four mean converged, in order of strictness: the first three are
/// the optimality tests, `tolerance` the thesis's.
enum class StopCriterion : std::uint8_t {
  gradient,    ///< the projected, stiffness-scaled gradient of F vanished (≤ γ)
  step,        ///< the step (CCD: the sweep) vanished: no DOF changed by more than δ
  cost,        ///< the step (sweep) lowered F by at most ε F
  tolerance,   ///< every active effector within the tolerance (thesis)
  iterations,  ///< the iteration cap was reached first (not converged)
  stalled,     ///< no step lowered F (not converged)
  no_data,     ///< no active marker (not converged; a chain without one is, see ChainReport)
};
/// "gradient", "step", "cost", "tolerance", "iterations", "stalled", "no-data".
[[nodiscard]] std::string_view stop_criterion_name(StopCriterion c);
[[nodiscard]] constexpr bool converged(StopCriterion c) noexcept { return c <= StopCriterion::tolerance; }

struct SolverOptions {
  /// The test that ends a solve; the whole-body solve (ik/whole_body.hpp) always tests optimality.
  Convergence convergence = Convergence::optimality;
  /// With Convergence::tolerance: every active effector within this distance (thesis: 2 cm).
  double tolerance_m = 0.02;
  int max_iterations = 1000;          ///< cap (thesis: 1000); CCD: sweeps, the others: steps
  bool limits = true;                 ///< apply the DofModel's limits
  /// CCD: scale each increment by the DofModel's stiffness; DLS: weight each column by it.
  bool stiffness = true;
  double position_weight = 1.0;       ///< w_p
  /// w_o (optical markers have no orientation: 0); orientation terms only when > 0 and a target has one.
  double orientation_weight = 0.0;
  /// Optimality tests (Convergence::optimality), checked in this order:
  /// γ: the largest |w_k ∂F/∂q_k| over the DOFs free to move (stiffness w_k > 0, not held on a
  /// limit), m²/rad. The Jacobian solvers and the whole-body solve; CCD has no gradient.
  double gradient_tolerance = 1e-12;
  /// δ: the largest change of one DOF in a step (CCD: in a sweep over the chain), radians.
  double step_tolerance_rad = 1e-8;
  /// ε: the relative decrease of F in a step, (F_before − F_after) ≤ ε F_before: DLS and the
  /// whole-body solve, which converge fast near the optimum.
  double cost_tolerance = 1e-10;
  /// ε of the methods that converge linearly, CCD (per sweep) and the Jacobian transpose: along a
  /// redundant chain's valleys (AC and GH turn the humerus about nearly one centre) they lower F by
  /// a small, steady fraction per iteration for thousands of iterations, so an ε of 10⁻¹⁰ would run
  /// nearly every frame to the cap. Measured in docs/SOLVERS.md, "Convergence".
  double linear_cost_tolerance = 1e-3;
};

}  // namespace rameno::ik
