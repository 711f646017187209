#pragma once
/// \file
/// One solve from files to files — what `rameno solve` runs, and what every other front end (the
/// Python binding, batch processing) runs the same way: read the model, the marker set and the
/// trial; assemble the problem once (ik/problem.hpp); clean the markers (mocap/cleaning.hpp);
/// solve every frame (ik/trial_solver.hpp); smooth the angles over time when asked
/// (ik/smoothing.hpp); compute the report once (report/solve_report.hpp),
/// with the simulator's truth when TRIAL.truth.csv sits next to the trial; write angles.csv,
/// residuals.csv, summary.json and the chosen animation files, each once and atomically.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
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

/// A --tolerance above this (metres) draws a warning: it is a length in metres, and 0.1 m is
/// already far beyond any marker's error; 20 was meant as 20 mm.
inline constexpr double kToleranceWarning_m = 0.1;

/// The two ways rameno solves a trial when nothing else is said (docs/SOLVERS.md, "Defaults and
/// the thesis's protocol"):
/// - `recommended` (rameno's default): the whole-body least-squares solve (ik::SolverKind::lm) to
///   the optimum, each frame warm-started from the previous one, the shoulder rhythm as a cost term
///   (σ = 5 cm of marker error per radian), a Huber loss of scale 1 cm, the root placed by rigid
///   least squares, and the markers cleaned first (outliers made gaps, gaps up to 10 frames filled
///   by spline);
/// - `thesis` (§9, what `rameno experiment` runs): CCD over the thesis's chain hierarchy until every
///   end effector is within 2 cm, at most 1000 iterations, each frame from the rest pose, the
///   markers as measured.
enum class Protocol : std::uint8_t { recommended, thesis };
/// "recommended", "thesis"; parse returns nullopt otherwise.
[[nodiscard]] std::string_view protocol_name(Protocol p);
[[nodiscard]] std::optional<Protocol> parse_protocol(std::string_view name);

/// The solver settings, placement and cleaning of a protocol (the rest of a SolveJob is the same).
[[nodiscard]] ik::TrialSolveOptions protocol_solve_options(Protocol p);
[[nodiscard]] ik::PlacementMethod protocol_placement(Protocol p);
[[nodiscard]] mocap::CleaningOptions protocol_cleaning(Protocol p);

/// A default-constructed job solves with the recommended protocol; set_protocol switches the
/// solver settings, the placement and the cleaning to another.
struct SolveJob {
  std::string trial_path, model_path, set_path;
  /// A trial already in memory (the Python module's arrays): solved instead of reading trial_path,
  /// which then only names it in messages and the settings. No truth file is looked for.
  std::optional<mocap::MarkerTrial> trial;
  std::string chains_path;              ///< a chain file (docs/CHAINS.md); empty: the automatic plan
  /// A joint description file (docs/SHOULDER.md); empty: rameno's default joint model
  /// (anatomy::default_joint_model_set).
  std::string joints_path;
  std::string stiffness_name = "none";  ///< how the user named the joint model (for the settings)
  io::MarkerFileOptions read;
  ik::ProblemOptions problem = [] {     ///< chains and primary bases come from chains_path
    ik::ProblemOptions p;
    p.placement = protocol_placement(Protocol::recommended);
    return p;
  }();
  Protocol protocol = Protocol::recommended;  ///< what the settings started from (for summary.json)
  ik::TrialSolveOptions solve = protocol_solve_options(Protocol::recommended);
  /// The model lacks the ISB shoulder landmarks the rhythm needs: true solves without the rhythm
  /// (a warning says so), false fails. True when the rhythm came from the protocol, not the user.
  bool rhythm_if_available = true;
  mocap::CleaningOptions cleaning = protocol_cleaning(Protocol::recommended);
  /// Temporal smoothing of the solved angles (ik/smoothing.hpp; `rameno solve --rts`), after the
  /// solve and before the report; none: off. Its `limits` is set from the solve's.
  std::optional<ik::TrialSmoothingOptions> smoothing;
  report::ExportOptions exports;        ///< csv among the formats: angles.csv, residuals.csv, summary.json
  int angle_decimals = 4;               ///< decimals of angles.csv (0 to 17)
  std::string frames_text = ":";        ///< the frame selection as given, for the settings
  /// A DOF turning faster than this between two solved frames is flagged `jump` in angles.csv
  /// (report::AngleQuality; `rameno solve --max-angular-velocity`).
  double max_angular_velocity_deg_s = report::kDefaultMaxAngularVelocityDegS;
  std::string outdir;                   ///< empty: nothing is written (the outcome holds everything)
  /// Warnings the front end found in the settings (e.g. an option it overrode): the run's first
  /// warnings, kept in summary.json with the others.
  std::vector<Warning> notes;

  /// Sets protocol, solve, problem.placement, cleaning and rhythm_if_available to the protocol's.
  void set_protocol(Protocol p);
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

/// summary.json's text for an outcome (report::format_summary_json of its record, report and settings).
[[nodiscard]] std::string summary_json(const SolveOutcome& outcome);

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
