#pragma once
/// \file
/// The files `rameno solve` writes (all atomically): angles.csv (degrees), residuals.csv
/// (millimetres, OpenSim-style per-frame marker errors), summary.json; and the short human summary.

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "rameno/anatomy/dof_model.hpp"
#include "rameno/ik/trial_solver.hpp"
#include "rameno/mocap/marker_trial.hpp"
#include "rameno/model/skeleton.hpp"

namespace rameno::io {

/// Everything a report is made from.
struct SolveRecord {
  const model::Skeleton& skeleton;
  const anatomy::DofModel& dofs;
  const ik::Plan& plan;
  const mocap::MarkerTrial& trial;
  const ik::TrialSolution& solution;
  /// Indices into plan.markers that were left out of the solve (--exclude-markers): their errors
  /// validate the model's prediction and are reported apart.
  std::vector<std::size_t> excluded;
  /// Gap filling was asked for (`--fill`, docs/LABFILES.md): residuals.csv then gains a `filled`
  /// column (tracked markers filled in the frame) and one `NAME_filled` flag per marker (1 = the
  /// position was gap-filled, mocap::MarkerTrial::filled). Counts of filled samples are reported
  /// in summary.json and the frame lines whenever the trial has any.
  bool report_filled = false;
};

/// Summary statistics, as summary.json reports them.
struct SolveStats {
  std::size_t frames = 0, converged = 0, failed = 0;
  double iterations_mean = 0.0;
  int iterations_min = 0, iterations_max = 0;
  double marker_rms_m = 0.0, marker_max_m = 0.0;
  std::string worst_marker;           ///< the marker with the largest RMS error
  double worst_marker_rms_m = 0.0;
  std::int64_t worst_frame = 0;       ///< the frame with the largest single marker error
  double median_marker_error_m = 0.0;
  double solve_seconds = 0.0, frames_per_second = 0.0;
};

/// Statistics over the tracked markers (not the excluded ones).
SolveStats solve_stats(const SolveRecord& r);

/// The DOFs that the plan's chains move, in chain order — the columns of angles.csv.
std::vector<anatomy::DofIndex> solved_dofs(const SolveRecord& r);

std::string format_angles_csv(const SolveRecord& r);
std::string format_residuals_csv(const SolveRecord& r);
nlohmann::json summary_json(const SolveRecord& r, const nlohmann::json& settings);

/// Writes angles.csv, residuals.csv and summary.json into `outdir` (created when missing).
/// Returns an error message, or nullopt.
std::optional<std::string> write_solve_outputs(const std::string& outdir, const SolveRecord& r,
                                               const nlohmann::json& settings,
                                               const std::vector<std::string>& inputs);

/// A few lines for people: frames solved, convergence, marker RMS and max, the worst marker.
std::string format_solve_summary(const SolveRecord& r);

/// One line per frame as OpenSim's IK prints them: marker error RMS and max with the worst
/// marker, iterations, convergence. `only_worst` > 0 keeps the frames with the largest max error.
std::string format_frame_lines(const SolveRecord& r, std::size_t only_worst = 0);

}  // namespace rameno::io
