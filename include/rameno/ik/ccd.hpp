#pragma once
/// \file
/// Cyclic Coordinate Descent with several end effectors (thesis §4.4, §7.3.3, §7.3.4; SPEC §10).
///
/// For DOF i with world axis a and pivot c, P_c = EE − c, P_d = target − c:
///   k1 = w_p (P_d·a)(P_c·a) + w_o Σ (u_jd·a)(u_jc·a)
///   k2 = w_p (P_d·P_c)      + w_o Σ (u_jd·u_jc)
///   k3 = a · [w_p (P_c × P_d) + w_o Σ (u_jc × u_jd)]
///   φ  = atan2(k3, k2 − k1)
/// φ is scaled by the DOF's stiffness, added to its angle, clamped to its limits, the transforms
/// are updated, and the next DOF follows. One iteration is one sweep over the chain's DOFs (with
/// MultiEffector::sequential, a round: one sweep for each active effector). The solve returns the
/// posture reached, and stops
///   - with Convergence::optimality (SolverOptions), when the sweep changed no DOF by more than δ
///     (`step`), or changed F = Σ_e w_e (w_p |Δp_e|² + w_o Σ_j |u_jd − u_jc|²) by at most ε F
///     (`cost`, ε = SolverOptions::linear_cost_tolerance: CCD converges linearly). With
///     least_squares every step lowers F; the thesis's angle averaging may raise it, and a sweep
///     that raises F by more than ε F is no convergence;
///   - with Convergence::tolerance (the thesis's test), as soon as every active effector is within
///     tolerance, checked after every DOF's step;
///   - else at the iteration cap (`iterations`).

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <span>
#include <vector>

#include "rameno/anatomy/dof_model.hpp"
#include "rameno/ik/chain.hpp"
#include "rameno/ik/frames.hpp"
#include "rameno/ik/solver_options.hpp"
#include "rameno/model/pose.hpp"

namespace rameno::ik {

/// How several end effectors drive one chain (§7.3.4).
enum class MultiEffector {
  averaging,        ///< per DOF, the weighted mean of the angles each effector asks for
  sequential,       ///< each iteration serves one effector, in a given order (ELEMD ≠ EMELD)
  state_averaging,  ///< each effector gets one pass from the same state; the states are averaged
  /// Beyond the thesis: per DOF, the exact minimiser of the weighted sum of squared effector
  /// errors, φ = atan2(Σ w k3, Σ w (k2 − k1)). Each step can only lower that sum, so the solve
  /// never diverges (the mean of angles of `averaging` can, §9.2.1).
  least_squares,
};

/// With averaging: clamp each effector's proposal before averaging, or the mean after.
enum class LimitStage { before_averaging, after_averaging };

/// What is CCD's own; the tolerance, iteration cap, limits, stiffness and weights it shares with
/// the other solvers are in SolverOptions (ik/solver_options.hpp).
struct CcdOptions {
  MultiEffector mode = MultiEffector::averaging;
  /// Sequential order as indices into Chain::effectors; empty = as listed.
  std::vector<int> order;
  LimitStage limit_stage = LimitStage::after_averaging;
};

/// Outcome of one chain solve. Fixed size: filling it allocates nothing.
struct ChainReport {
  int iterations = 0;
  /// converged(criterion), except for a chain without any active effector in the frame: it has
  /// nothing to solve, keeps its angles, and reports converged with criterion no_data.
  bool converged = false;
  StopCriterion criterion = StopCriterion::iterations;  ///< what ended the solve
  std::size_t effector_count = 0;
  /// Distance of each effector from its target after the solve (m); NaN for an inactive one.
  std::array<double, kMaxEffectors> residual_m{};
  [[nodiscard]] double max_residual_m() const;
};

/// Per-thread scratch of the CCD solver. Size it once for a skeleton and a DOF model; a solve then
/// allocates nothing.
struct CcdWorkspace {
  /// The chain's world frames, from update_chain_frames (the same routine the Jacobian solvers use)
  /// before each pass. Within a pass a step turns only the effectors: no DOF still to visit lies
  /// inside one already turned (distal first, §7.3.3), so their axes and pivots have not moved.
  ChainFrames frames;
  std::vector<double> q_start, q_sum;            ///< state averaging
  std::vector<double> q_sweep;                   ///< the angles before a sweep (optimality's step test)
  void resize(const model::Skeleton& s, const anatomy::DofModel& dm);
};

/// Solves one chain in place: q holds every DOF angle of the skeleton (radians) and is updated for
/// the chain's DOFs only. targets[e] belongs to chain.effectors[e].
ChainReport solve_ccd(const model::Skeleton& s, const anatomy::DofModel& dm, const Chain& chain,
                      std::span<const Target> targets, const ParentFrame& parent, std::span<double> q,
                      const SolverOptions& common, const CcdOptions& options, CcdWorkspace& ws);

}  // namespace rameno::ik
