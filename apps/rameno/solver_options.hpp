#pragma once
// The solver choice of `rameno solve` (and of any subcommand that solves trials): --solver
// ccd|dls|jt|lm, --convergence, --rhythm W, --rhythm-model, the DLS step settings and the
// whole-body solver's loss and temporal weight (docs/SOLVERS.md). Kept apart
// from solve.cpp so that every solving subcommand parses and records them the same way.
#include <CLI/CLI.hpp>
#include <string>

#include "rameno/ik/trial_solver.hpp"

namespace rameno::cli {

/// The defaults are the recommended protocol's (pipeline::Protocol::recommended; `--protocol
/// thesis` replaces those the user did not give, solve_options.cpp).
struct SolverArgs {
  std::string solver = "lm";
  double rhythm = 1.0;                 ///< weight of the rhythm task (dls: null-space task; lm: cost term); 0 = off
  std::string convergence = "optimality";  ///< or "tolerance", the thesis's test (--tolerance)
  std::string rhythm_model = "combined";
  double max_step_deg = 5.7295779513;  ///< DLS/JT: largest change of one DOF per iteration (0.1 rad)
  double damping = 0.02;               ///< DLS: largest damping λ_max, metres
  std::string loss = "huber";          ///< lm: robust loss of the marker distances
  double loss_scale = 0.01;            ///< lm: its scale, metres
  double temporal_weight = 0.0;        ///< lm: pull toward the previous frame, metres per radian
};


void add_solver_options(CLI::App& sub, SolverArgs& a);

/// Sets opt.solver, opt.common.convergence, opt.dls, opt.lm and opt.rhythm_model. Throws
/// UsageError for a bad value. (Whether the model has the ISB landmarks --rhythm needs is the solve
/// pipeline's check.)
void apply_solver_options(const SolverArgs& a, ik::TrialSolveOptions& opt);

}  // namespace rameno::cli
