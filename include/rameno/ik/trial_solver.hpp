#pragma once
/// \file
/// Solving a whole trial frame by frame (thesis §7.3, SPEC §11): place the root, then solve the
/// plan's chains in order. The model (skeleton, DOF model, plan) is shared read-only; each thread
/// owns a FrameWorkspace. Frames that start from the rest pose (as the thesis did) are independent
/// and may be solved in parallel; a warm start (`previous`) solves them in order.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "rameno/anatomy/dof_model.hpp"
#include "rameno/ik/ccd.hpp"
#include "rameno/ik/dls.hpp"
#include "rameno/ik/plan.hpp"
#include "rameno/ik/problem.hpp"
#include "rameno/ik/solver_options.hpp"
#include "rameno/ik/whole_body.hpp"
#include "rameno/mocap/marker_trial.hpp"
#include "rameno/mocap/placement.hpp"
#include "rameno/model/pose.hpp"

namespace rameno::ik {

/// Inclusive selection of frame numbers (as the file numbers them): start:stop:step.
struct FrameSelection {
  std::int64_t start = 0, stop = 0, step = 1;
  /// "80:1200:10", "80:1200", "80:" (to the end), ":" (all). Returns nullopt and *why on error.
  static std::optional<FrameSelection> parse(std::string_view text, std::string* why = nullptr);
  /// Indices into the trial's frames that the selection picks (frame numbers need not start at 1).
  [[nodiscard]] std::vector<std::size_t> pick(const mocap::MarkerTrial& trial) const;
  bool open_start = false, open_stop = false;
};

enum class StartPose {
  rest,      ///< each frame from the rest pose (thesis)
  /// Each frame from the solution of the last frame that converged (FrameResult::converged), the
  /// rest pose until one has: a frame that failed — a marker out of reach, a tolerance below the
  /// noise — does not hand its posture on, so one bad frame cannot lead the next ones astray
  /// (docs/SOLVERS.md, "Convergence").
  previous,
};

struct TrialSolveOptions {
  /// Which solver moves the chains (ik/ccd.hpp, ik/dls.hpp).
  SolverKind solver = SolverKind::ccd;
  /// Convergence test and its tolerances, iteration cap, limits, stiffness, weights: every solver.
  SolverOptions common;
  CcdOptions ccd;                         ///< read with SolverKind::ccd
  /// Read with SolverKind::dls and jt; the kind, not dls.transpose, chooses the method (effective_dls_options).
  /// Also the chain-by-chain warm start of SolverKind::lm.
  DlsOptions dls;
  WholeBodyOptions lm;                    ///< read with SolverKind::lm
  /// The regression the rhythm follows (solver dls with dls.rhythm_weight > 0, lm with lm.rhythm_weight > 0).
  anatomy::RhythmModel rhythm_model = anatomy::RhythmModel::combined;
  StartPose start = StartPose::rest;
  std::optional<FrameSelection> frames;   ///< none = every frame
  /// Threads: frames in parallel with StartPose::rest, chunks of frames with StartPose::previous.
  int threads = 1;
  /// The warm start (StartPose::previous) in chunks of this many frames, each warm within itself
  /// from `chunk_overlap` frames before it, solved in parallel and stitched in order (solve_trial);
  /// 0: one path through the whole trial. The answer does not depend on `threads`.
  std::size_t chunk_frames = 1000;
  std::size_t chunk_overlap = 25;
};

/// The names of the choices above and of plan.hpp's, as `rameno solve` and summary.json spell them:
/// "averaging", "sequential", "state", "least-squares"; "rest", "previous"; "rigid", "thesis",
/// "none". parse_* return nullopt for any other name.
[[nodiscard]] std::string_view multi_effector_name(MultiEffector m);
[[nodiscard]] std::optional<MultiEffector> parse_multi_effector(std::string_view name);
[[nodiscard]] std::string_view start_pose_name(StartPose s);
[[nodiscard]] std::optional<StartPose> parse_start_pose(std::string_view name);
[[nodiscard]] std::string_view placement_method_name(PlacementMethod p);
[[nodiscard]] std::optional<PlacementMethod> parse_placement_method(std::string_view name);

/// Everything a thread needs to solve frames; sized once.
struct FrameWorkspace {
  CcdWorkspace ccd;
  DlsWorkspace dls;
  model::KinematicsWorkspace fk;
  model::Pose pose;
  std::vector<Target> targets;
  std::vector<Eigen::Vector3d> model_points, measured_points;
  std::vector<double> weights;
  bool has_placement = false;                    ///< a frame was placed with this workspace (pose has its root)
  std::optional<WholeBodyWorkspace> whole_body;  ///< with a WholeBody problem (SolverKind::lm)
  std::vector<Eigen::Vector3d> whole_body_targets;
  FrameWorkspace() = default;
  FrameWorkspace(const model::Skeleton& s, const anatomy::DofModel& dm, const Plan& plan,
                 const WholeBody* whole_body = nullptr);
};

/// The result of one frame. Chain reports are stored per frame in TrialSolution::chain_reports.
struct FrameResult {
  std::int64_t frame = 0;     ///< frame number as the file numbers it
  double time = 0.0;          ///< seconds
  bool converged = false;     ///< every chain converged (lm: the whole-body solve converged)
  /// What ended the solve. lm: the whole-body criterion. The chain solvers: when a chain did not
  /// converge, the first such chain's (iterations, stalled); when every chain converged, the
  /// criterion of the chain that converged least strictly (the largest: tolerance, then cost, step,
  /// gradient) among the chains that had active markers. A chain without any is converged with
  /// nothing to solve (ChainReport) and does not count; when no chain had one, no_data (with
  /// converged true). A frame whose root could not be placed: no_data, not converged.
  StopCriterion criterion = StopCriterion::iterations;
  int iterations = 0;         ///< sum over the chains (lm: the joint solve's, plus its warm start's)
  bool placed = false;        ///< the root was placed (from its markers, or held: below)
  /// Fewer than three root markers, so (warm start only) the root kept the orientation of the
  /// frame solved before it (the next frame, for frames before the first with three) and its
  /// translation was refitted to the root markers seen. A frame without any root marker is not placed.
  bool placement_held = false;
  double placement_rms_m = 0.0;
};

struct TrialSolution {
  std::vector<FrameResult> frames;
  std::size_t dof_count = 0;
  std::vector<double> q;                        ///< frames × dof_count, radians
  std::vector<mocap::RigidTransform> placement; ///< per frame
  std::size_t chain_count = 0;
  std::vector<ChainReport> chain_reports;       ///< frames × chain_count
  std::size_t marker_count = 0;                 ///< = plan.markers.size()
  /// frames × marker_count: distance of each bound marker from its Site after the solve (m), NaN
  /// when the marker is missing in that frame.
  std::vector<double> marker_error_m;
  /// The marker errors at the solver's optimum when marker_error_m was recomputed for a changed
  /// motion (ik::smooth_trial, ik/smoothing.hpp); empty otherwise (they are marker_error_m).
  std::vector<double> solver_marker_error_m;
  double solve_seconds = 0.0;                   ///< solving only, not file I/O

  [[nodiscard]] std::span<const double> q_of(std::size_t f) const { return {q.data() + f * dof_count, dof_count}; }
};

/// What solve_frame reports beyond its FrameResult, written into storage the caller owns (so that
/// a frame allocates nothing). Each part is optional: an empty span or a null pointer is not written.
struct FrameOutput {
  std::span<ChainReport> chain_reports;          ///< plan.chains.size(): each chain's report, in plan order
  /// plan.markers.size(): distance of each bound marker from its Site after the solve (m), NaN when
  /// the marker is missing in the frame.
  std::span<double> marker_errors_m;
  mocap::RigidTransform* placement = nullptr;    ///< the root placement (§7.3.2) the chains started from
};

/// Solves one frame of the trial in place with the solver chosen by `options` (CCD, DLS, the
/// transpose method or the whole-body solve): q holds the starting angles and receives the
/// solution. `rhythm` is the rhythm task of the DLS and whole-body solvers (null: none);
/// `whole_body` the joint problem SolverKind::lm needs (built once per plan, as `ws` must be).
/// Allocates nothing when `ws` was built for this model and plan. Throws std::invalid_argument
/// when a non-empty span of `out` has the wrong size, or lm is asked for without a problem.
FrameResult solve_frame(const model::Skeleton& s, const anatomy::DofModel& dm, const Plan& plan,
                        const mocap::MarkerTrial& trial, std::size_t frame_index, std::span<double> q,
                        const TrialSolveOptions& options, FrameWorkspace& ws, const FrameOutput& out = {},
                        const RhythmTask* rhythm = nullptr, const WholeBody* whole_body = nullptr);

/// Distance of each bound marker of `plan` from its Site (m) in row `frame_index` of `trial`, for
/// the posture `fk` holds; NaN for a marker missing in that row. What solve_frame reports in
/// FrameOutput::marker_errors_m. Throws std::invalid_argument unless errors_m has plan.markers.size().
void marker_errors(const Plan& plan, const mocap::MarkerTrial& trial, std::size_t frame_index,
                   const model::KinematicsWorkspace& fk, std::span<double> errors_m);

/// The options the Jacobian solvers run with for a trial: options.dls with the method its solver
/// kind names (the transpose method for SolverKind::jt, DLS otherwise).
DlsOptions effective_dls_options(const TrialSolveOptions& options);

/// Progress callback: frames done, frames in all. Called from the solving threads.
using Progress = std::function<void(std::size_t, std::size_t)>;

/// With SolverKind::dls and options.dls.rhythm_weight > 0 (lm: options.lm.rhythm_weight > 0) the
/// rhythm task is built from the skeleton's ISB landmarks; std::invalid_argument when it lacks them.
TrialSolution solve_trial(const model::Skeleton& s, const anatomy::DofModel& dm, const Plan& plan,
                          const mocap::MarkerTrial& trial, const TrialSolveOptions& options,
                          const Progress& progress = {});

/// The same for an assembled problem (ik/problem.hpp).
TrialSolution solve_trial(const SolveProblem& problem, const TrialSolveOptions& options, const Progress& progress = {});

}  // namespace rameno::ik
