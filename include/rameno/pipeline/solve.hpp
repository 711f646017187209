#pragma once
/// \file
/// One solve from files to files — what `rameno solve` runs, and what every other front end (the
/// Python binding, batch processing) runs the same way: read the model, the marker set and the
/// trial; assemble the problem once (ik/problem.hpp); clean the markers (mocap/cleaning.hpp);
/// solve every frame (ik/trial_solver.hpp); smooth the angles over time when asked
/// (ik/smoothing.hpp); compute the report once (report/solve_report.hpp),
/// with the simulator's truth when TRIAL.truth.csv sits next to the trial; write angles.csv,
/// residuals.csv, summary.json and the chosen animation files, each once and atomically.

#include <optional>
#include <string>
#include <vector>

#include "rameno/anatomy/joint_model.hpp"
#include "rameno/core/result.hpp"
#include "rameno/ik/problem.hpp"
#include "rameno/ik/smoothing.hpp"
#include "rameno/ik/trial_solver.hpp"
#include "rameno/io/marker_file.hpp"
#include "rameno/mocap/cleaning.hpp"
#include "rameno/report/export.hpp"
#include "rameno/report/solve_report.hpp"

namespace rameno::pipeline {

struct SolveJob {
  std::string trial_path, model_path, set_path;
  std::string chains_path;              ///< a chain file (docs/CHAINS.md); empty: the automatic plan
  /// A joint description file (docs/SHOULDER.md); empty: rameno's default joint model
  /// (anatomy::default_joint_model_set).
  std::string joints_path;
  std::string stiffness_name = "none";  ///< how the user named the joint model (for the settings)
  io::MarkerFileOptions read;
  ik::ProblemOptions problem;           ///< chains and primary bases come from chains_path
  ik::TrialSolveOptions solve;
  mocap::CleaningOptions cleaning;
  /// Temporal smoothing of the solved angles (ik/smoothing.hpp; `rameno solve --rts`), after the
  /// solve and before the report; none: off. Its `limits` is set from the solve's.
  std::optional<ik::TrialSmoothingOptions> smoothing;
  report::ExportOptions exports;        ///< csv among the formats: angles.csv, residuals.csv, summary.json
  std::string frames_text = ":";        ///< the frame selection as given, for the settings
  std::string outdir;
};

struct SolveOutcome {
  ik::SolveProblem problem;
  mocap::CleaningReport cleaning;
  ik::TrialSolution solution;           ///< smoothed when the job asked for it
  report::SolveSettings settings;       ///< settings.smoothing: what the smoother did
  report::SolveReport report;
  report::ExportReport exports;
  std::vector<std::string> written;     ///< angles.csv, residuals.csv, summary.json when written

  [[nodiscard]] report::SolveRecord record() const;
};

/// Runs the job. Warnings (reader remarks, untracked markers, joints that keep their default
/// frames, cleaning) are appended to `warnings` as they are found, also when the job then fails.
/// Fails, writing nothing, for an input that cannot be read, a problem that cannot be assembled, a
/// frame selection that picks no frame, and a trial in which no frame could be placed.
Result<SolveOutcome> run_solve(const SolveJob& job, std::vector<Warning>& warnings, const ik::Progress& progress = {});

/// What `rameno solve` prints after the solve: the frames with the largest marker error (every
/// frame when `every_frame` or at most 50 frames), the cleaning, the truth and realism lines, the
/// summary, the chains, a warning when the model does not seem to match the subject, what was
/// written.
[[nodiscard]] std::string format_outcome(const SolveOutcome& outcome, bool every_frame);

}  // namespace rameno::pipeline
