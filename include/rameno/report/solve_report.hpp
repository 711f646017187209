#pragma once
/// \file
/// The report of one solve, computed once and serialised once: statistics of the marker errors
/// (OpenSim-style, per frame and per marker), the errors against the simulator's truth when the
/// trial has one (eval/truth_errors.hpp), and the scapula's posture realism (eval/realism.hpp).
/// The files `rameno solve` writes from it (all atomically): angles.csv (degrees), residuals.csv
/// (millimetres, OpenSim-style per-frame marker errors), summary.json; and the lines for people.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "rameno/anatomy/dof_model.hpp"
#include "rameno/core/result.hpp"
#include "rameno/eval/marker_errors.hpp"
#include "rameno/eval/realism.hpp"
#include "rameno/eval/truth_errors.hpp"
#include "rameno/ik/problem.hpp"
#include "rameno/ik/smoothing.hpp"
#include "rameno/ik/trial_solver.hpp"
#include "rameno/mocap/cleaning.hpp"
#include "rameno/sim/ground_truth.hpp"
#include "rameno/mocap/marker_trial.hpp"
#include "rameno/model/motion.hpp"
#include "rameno/model/skeleton.hpp"

namespace rameno::report {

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
  /// Every DOF's physical range by DofIndex (anatomy::BuiltJointModel::key_ranges): the window
  /// angles are reported in (anatomy::wrap_angles_to_ranges); null: unknown.
  const std::vector<anatomy::Range>* ranges = nullptr;
};

/// The record of a solved problem.
[[nodiscard]] SolveRecord record_of(const ik::SolveProblem& problem, const ik::TrialSolution& solution,
                                    bool report_filled = false);

/// Summary statistics, as summary.json reports them.
struct SolveStats {
  std::size_t frames = 0, converged = 0, failed = 0;
  std::size_t placements_held = 0;    ///< frames whose root kept a neighbour's orientation (FrameResult::placement_held)
  double iterations_mean = 0.0;
  int iterations_min = 0, iterations_max = 0;
  double marker_rms_m = 0.0, marker_max_m = 0.0;
  /// The same RMS at the solver's optimum (TrialSolution::solver_marker_error_m when the motion was
  /// smoothed afterwards, else marker_rms_m): summary.json's convergence.marker_rms_m.
  double solver_marker_rms_m = 0.0;
  std::string worst_marker;           ///< the marker with the largest RMS error
  double worst_marker_rms_m = 0.0;
  std::int64_t worst_frame = 0;       ///< the frame with the largest single marker error
  double median_marker_error_m = 0.0;
  double solve_seconds = 0.0, frames_per_second = 0.0;
  bool any_placed = false;            ///< some frame had its root placed
};

/// Statistics over the tracked markers (not the excluded ones).
[[nodiscard]] SolveStats solve_stats(const SolveRecord& r);

/// What the solve was asked, for summary.json's "settings" block (the names and values a user
/// gave; degrees where angles are shown).
struct SolveSettings {
  std::string protocol = "recommended";  ///< pipeline::Protocol the settings started from
  std::string model, markers, chains = "auto", effectors, order, frames = ":", start, placement, stiffness = "none";
  std::string joints = "builtin:none", limits_option = "auto", lab_axes;
  int angle_decimals = 4;             ///< decimals of angles.csv (--decimals)
  std::vector<std::string> exclude_markers;
  ik::TrialSolveOptions options;      ///< tolerance, iteration cap, threads, solver and its settings
  bool limits = false;                ///< box limits in force
  mocap::CleaningReport cleaning;     ///< what gap filling and low-pass did
  std::optional<ik::TrialSmoothingReport> smoothing;  ///< what the temporal smoother did (ik/smoothing.hpp)
};

/// A DOF of angles.csv that turns faster than this between two solved frames is a jump (deg/s):
/// well above what a shoulder or an arm reaches in the tasks labs record (a few hundred deg/s;
/// the fastest throws, ~7000 deg/s of humeral axial rotation, are the exception to raise it for).
inline constexpr double kDefaultMaxAngularVelocityDegS = 2000.0;

/// angles.csv's per-frame `quality` column (docs/EXPORT.md, "The quality column"): `ok`, or the
/// flags that apply joined by `+`, in this order: `not_converged` (the solve of the frame did not
/// converge, or its root could not be placed), `filled` (a tracked marker of the frame was
/// gap-filled), `jump` (a DOF turned faster than max_velocity_deg_s since the previous solved
/// frame), `wrapped` (a DOF's reported angle stepped by 360° since the previous frame, as it passed
/// 180° from the middle of its range: the same rotation, a different number).
struct AngleQuality {
  std::vector<std::string> flags;     ///< per solved frame
  std::size_t ok = 0, not_converged = 0, filled = 0, jump = 0, wrapped = 0;  ///< frames with each flag
  double max_velocity_deg_s = kDefaultMaxAngularVelocityDegS;
  std::string worst_dof;              ///< the largest jump: its DOF, its change and the frame it lands on
  double worst_jump_deg = 0.0;
  std::int64_t worst_frame = 0;
};

/// The flags of every solved frame (AngleQuality), a jump being a DOF that turns faster than
/// `max_velocity_deg_s` between consecutive solved frames.
[[nodiscard]] AngleQuality angle_quality(const SolveRecord& r, double max_velocity_deg_s = kDefaultMaxAngularVelocityDegS);

/// The report: computed once from the record, then written and printed.
struct SolveReport {
  AngleQuality quality;
  SolveStats stats;
  /// Per solved frame, the tracked markers' errors (eval/marker_errors.hpp).
  std::vector<eval::FrameMarkerErrors> frame_errors;
  std::optional<eval::TruthErrors> truth;
  std::string truth_path;
  std::optional<eval::RealismReport> realism;
  std::string realism_unavailable;    ///< why there is no realism (a model without the ISB landmarks)
  double slide_tolerance_m = 0.0;
  /// Every warning of the run, in the order found (readers, problem, cleaning, solve, quality):
  /// summary.json's `warnings`, all of them, whatever the console showed.
  std::vector<Warning> warnings;
};

/// Computes the report. `truth` (with the file it was read from) adds the errors against it, and
/// realism against it as well as against the published rhythm.
[[nodiscard]] SolveReport make_solve_report(const SolveRecord& record, const sim::GroundTruth* truth = nullptr,
                                            const std::string& truth_path = {},
                                            double max_velocity_deg_s = kDefaultMaxAngularVelocityDegS);

/// The trial row (MarkerTrial frame index) of each solved frame (the solution holds frame numbers).
[[nodiscard]] std::vector<std::size_t> trial_rows(const SolveRecord& r);

/// The DOFs that the plan's chains move, in chain order — the columns of angles.csv.
[[nodiscard]] std::vector<anatomy::DofIndex> solved_dofs(const SolveRecord& r);

/// angles.csv: frame, time, one column per solved DOF (degrees, `decimals` decimals: `rameno solve
/// --decimals`, 4 by default, 0.0001 deg), then `quality` (AngleQuality; computed from the record
/// when not given).
[[nodiscard]] std::string format_angles_csv(const SolveRecord& r, const AngleQuality* quality = nullptr, int decimals = 4);
[[nodiscard]] std::string format_residuals_csv(const SolveRecord& r, const SolveReport& report);
/// summary.json's text: statistics, chains, markers, settings, and the truth and realism blocks.
[[nodiscard]] std::string format_summary_json(const SolveRecord& r, const SolveReport& report,
                                              const SolveSettings& settings);

/// Writes angles.csv, residuals.csv, angles-isb.csv (when the model has the ISB shoulder
/// landmarks, report/isb_angles.hpp) and summary.json into `outdir` (created when missing), never
/// over a path in `inputs`.
Result<void> write_solve_outputs(const std::string& outdir, const SolveRecord& r, const SolveReport& report,
                                 const SolveSettings& settings, const std::vector<std::string>& inputs);

/// A few lines for people: frames solved, convergence, marker RMS and max, the worst marker.
[[nodiscard]] std::string format_solve_summary(const SolveReport& report);

/// One line per frame as OpenSim's IK prints them: marker error RMS and max with the worst
/// marker, iterations, convergence. `only_worst` > 0 keeps the frames with the largest max error.
[[nodiscard]] std::string format_frame_lines(const SolveRecord& r, const SolveReport& report, std::size_t only_worst = 0);

/// "truth (N frames): humerothoracic … deg RMS; …" — empty without a truth.
[[nodiscard]] std::string format_truth_line(const SolveReport& report);
/// "realism (N frames, against the … rhythm): …" — empty without realism.
[[nodiscard]] std::string format_realism_line(const SolveReport& report);
/// "smoothing: RTS over N DOFs (cv …, ca …), measurement noise median … deg (max …), … " (ik/smoothing.hpp).
[[nodiscard]] std::string format_smoothing_line(const ik::TrialSmoothingReport& smoothing);
/// "chains: shoulder [EL,EM,D] -> …".
[[nodiscard]] std::string format_chains_line(const ik::Plan& plan);

}  // namespace rameno::report
