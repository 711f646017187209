#pragma once
// The options of `rameno solve` and how they become a pipeline::SolveJob (pipeline/solve.hpp):
// everything solve.cpp needs besides the one call that runs the job.
#include <CLI/CLI.hpp>
#include <string>

#include "export_options.hpp"
#include "marker_cleaning.hpp"
#include "solver_options.hpp"
#include "rameno/pipeline/solve.hpp"

namespace rameno::cli {

struct SolveArgs {
  std::string trial, model = "default", markers = "thesis", chains = "auto", effectors = "least-squares";
  std::string order, frames, start = "previous", exclude, placement = "rigid", axes, outdir, limit_stage = "after";
  std::string stiffness = "none", limits = "auto";
  double tolerance = 0.02;
  int max_iterations = 1000;
  int threads = 1;
  bool strip_prefix = false, keep_zero = false, quiet = false, verbose = false;
  bool rts = false;                  // --rts: temporal smoothing of the solved angles (ik/smoothing.hpp)
  std::string rts_model = "auto";    // --rts-model auto|cv|ca
  ExportArgs exports;  // --format, --reduce-*, --smooth… (export_options.hpp)
  CleaningArgs clean;  // --fill, --max-gap, --lowpass (marker_cleaning.hpp)
  SolverArgs solver;   // --solver, --rhythm, … (solver_options.hpp)
};

/// Registers every option of `rameno solve` on `sub`.
void add_solve_options(CLI::App& sub, SolveArgs& a);

/// The job the options describe, bundled names resolved (thesis, default, model1…). Throws
/// UsageError for a value the options do not allow.
pipeline::SolveJob solve_job(const SolveArgs& a);

}  // namespace rameno::cli
