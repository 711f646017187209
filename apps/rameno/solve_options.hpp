#pragma once
// The options of `rameno solve` and how they become a pipeline::SolveJob (pipeline/solve.hpp):
// everything solve.cpp needs besides the one call that runs the job.
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "export_options.hpp"
#include "marker_cleaning.hpp"
#include "solver_options.hpp"
#include "rameno/pipeline/solve.hpp"

namespace rameno::cli {

/// Defaults: the recommended protocol (pipeline::Protocol::recommended); with `--protocol thesis`,
/// solve_job replaces the protocol's settings that were not given on the command line.
struct SolveArgs {
  std::string trial, model = "default", markers = "thesis", chains = "auto", effectors = "least-squares";
  std::string protocol = "recommended";
  std::string order, frames, start = "previous", exclude, placement = "rigid", axes, outdir, limit_stage = "after";
  std::string stiffness = "none", limits = "auto";
  double tolerance = 0.02;
  double max_angular_velocity = 2000.0;  ///< deg/s: faster is a `jump` in angles.csv
  int max_iterations = 1000;
  int threads = 1;
  std::size_t chunk_frames = 1000;   // --chunk-frames: the warm start in chunks (ik::TrialSolveOptions)
  int decimals = 4;                  // --decimals: of angles.csv
  bool strip_prefix = false, keep_zero = false, quiet = false, verbose = false, strict = false;
  bool no_clean = false;  ///< --no-clean
  bool rts = false;                  // --rts: temporal smoothing of the solved angles (ik/smoothing.hpp)
  std::string rts_model = "auto";    // --rts-model auto|cv|ca
  ExportArgs exports;  // --format, --reduce-*, --smooth… (export_options.hpp)
  CleaningArgs clean{.outliers = true, .fill = "spline"};  // --clean, --fill, --max-gap, --lowpass (marker_cleaning.hpp)
  SolverArgs solver;   // --solver, --rhythm, … (solver_options.hpp)
  std::vector<std::string> given;  ///< the options given on the command line ("--solver", …), set by the parser
  [[nodiscard]] bool was_given(const std::string& option) const;
};

/// Registers every option of `rameno solve` on `sub`.
void add_solve_options(CLI::App& sub, SolveArgs& a);

/// The job the options describe, bundled names resolved (thesis, default, model1…). Throws
/// UsageError for a value the options do not allow.
pipeline::SolveJob solve_job(const SolveArgs& a);

}  // namespace rameno::cli
