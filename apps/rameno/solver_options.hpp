#pragma once
// The solver choice of `rameno solve` (and of any subcommand that solves trials): --solver
// ccd|dls|jt, --rhythm W, --rhythm-model, and the DLS step settings (docs/SOLVERS.md). Kept apart
// from solve.cpp so that every solving subcommand parses and records them the same way.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>

#include "rameno/ik/trial_solver.hpp"
#include "rameno/model/skeleton.hpp"

namespace rameno::cli {

struct SolverArgs {
  std::string solver = "ccd";
  double rhythm = 0.0;                 ///< weight of the rhythm secondary task (dls only); 0 = off
  std::string rhythm_model = "combined";
  double max_step_deg = 5.7295779513;  ///< DLS/JT: largest change of one DOF per iteration (0.1 rad)
  double damping = 0.02;               ///< DLS: largest damping λ_max, metres
};

void add_solver_options(CLI::App& sub, SolverArgs& a);

/// Sets opt.solver, opt.dls and opt.rhythm_model. Throws UsageError for a bad value, Failure when
/// --rhythm is asked of a model without the ISB shoulder landmarks (`model_path` names it).
void apply_solver_options(const SolverArgs& a, const model::Skeleton& skel, const std::string& model_path,
                          ik::TrialSolveOptions& opt);

/// The settings block entries: solver, rhythm weight and model, and the DLS settings used.
void add_solver_settings(const SolverArgs& a, const ik::TrialSolveOptions& opt, nlohmann::json& settings);

}  // namespace rameno::cli
