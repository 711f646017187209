#pragma once
// The solver choice of `rameno solve` (and of any subcommand that solves trials): --solver
// ccd|dls|jt|lm, --convergence, --rhythm W, --rhythm-model, the DLS step settings and the
// whole-body solver's loss and temporal weight (docs/SOLVERS.md). Kept apart
// from solve.cpp so that every solving subcommand parses and records them the same way.
#include <CLI/CLI.hpp>
#include <string>

#include "rameno/ik/trial_solver.hpp"

namespace rameno::cli {

struct SolverArgs {
  std::string solver = "ccd";
  std::string convergence = "optimality";  ///< or "tolerance", the thesis's test (--tolerance)
  double rhythm = 0.0;                 ///< weight of the rhythm secondary task (dls only); 0 = off
  std::string rhythm_model = "combined";
  double max_step_deg = 5.7295779513;  ///< DLS/JT: largest change of one DOF per iteration (0.1 rad)
  double damping = 0.02;               ///< DLS: largest damping λ_max, metres
  std::string loss = "none";           ///< lm: robust loss of the marker distances
  double loss_scale = 0.01;            ///< lm: its scale, metres
  double temporal_weight = 0.0;        ///< lm: pull toward the previous frame, metres per radian
};

/// lm: the rhythm term's σ (metres per radian) for `--rhythm W`: W × this. With W = 0.2, a 10°
/// deviation from the rhythm costs as much as a marker 1.7 mm off its Site.
inline constexpr double kRhythmMetresPerRadian = 0.05;

void add_solver_options(CLI::App& sub, SolverArgs& a);

/// Sets opt.solver, opt.common.convergence, opt.dls, opt.lm and opt.rhythm_model. Throws
/// UsageError for a bad value. (Whether the model has the ISB landmarks --rhythm needs is the solve
/// pipeline's check.)
void apply_solver_options(const SolverArgs& a, ik::TrialSolveOptions& opt);

}  // namespace rameno::cli
