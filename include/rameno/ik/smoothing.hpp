#pragma once
/// \file
/// Temporal smoothing of a solved trial (docs/SOLVERS.md, "Temporal smoothing (RTS)"): the solved
/// motion over the frames, smoothed by the Rauch–Tung–Striebel smoother of math/kalman.hpp, each
/// series with its own noise by maximum likelihood. A frame solves its pose from that frame's
/// markers alone, so 1 mm of marker noise on markers a few centimetres apart is about a degree of
/// angle noise in every frame; only time can average it away.
///
/// What is smoothed, one scalar series at a time:
/// - **A joint with three DOFs**: its rotation, as the four components of its quaternion (signs
///   made continuous), normalised afterwards and decomposed back into the joint's DOF angles (the
///   Euler solution nearest the solver's angles, anatomy::joint_euler_frame). Its Euler angles
///   themselves would not do: near gimbal lock (GH at the top of an abduction) two of them swing by
///   tens of degrees from frame to frame while the rotation hardly moves, and smoothing them one by
///   one moves the arm.
/// - **A joint with one or two DOFs**: each DOF's angle, unwrapped (2π steps removed).
/// - **The root placement** (a rigid registration of the root markers in every frame, as noisy as
///   the angles), unless `root` is off: the path of the root joint's centre per coordinate and the
///   rotation's quaternion per component. Left as solved, its noise stays in the world pose of
///   every segment, since the DOFs, which absorbed it frame by frame to fit the markers, no longer
///   do once smoothed (docs/SOLVERS.md measures both).
///
/// And what it does to a TrialSolution:
/// - **Measurements**: a joint's angles in a frame count only if the frame's root was placed, the
///   frame had data (FrameResult::criterion is not no_data) and a chain that moves the joint had a
///   measured effector (a finite ChainReport residual); the root's, if the root was placed. Other
///   frames are gaps: between two measured frames the smoother bridges them; before the first and
///   after the last they keep the solver's values. A series measured in fewer than
///   math::kMinNoiseEstimateMeasurements frames is left as solved.
/// - **Limits**: with limits on, every smoothed angle is clamped into its DOF model range
///   (anatomy::DofModel::clamp, the second-swing rule included), so a smoothed curve never leaves
///   the ranges the solve kept.
/// - **Marker errors** (TrialSolution::marker_error_m) are recomputed from the smoothed poses (the
///   same routine as solve_frame's, ik::marker_errors), so residuals.csv and summary.json describe
///   the motion that is exported; the solver's own are kept in solver_marker_error_m. FrameResult
///   and the chain reports stay the solver's (iterations, convergence, effector residuals).

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "rameno/anatomy/dof_model.hpp"
#include "rameno/ik/plan.hpp"
#include "rameno/ik/problem.hpp"
#include "rameno/ik/trial_solver.hpp"
#include "rameno/math/kalman.hpp"
#include "rameno/mocap/marker_trial.hpp"
#include "rameno/model/skeleton.hpp"

namespace rameno::ik {

struct TrialSmoothingOptions {
  /// The state model of every series; none: per series, whichever of constant velocity and
  /// constant acceleration has the larger maximum likelihood (both have two noise parameters).
  std::optional<math::KalmanModel> model;
  /// Clamp the smoothed angles into the DOF model's ranges (set it as the solve ran: box limits
  /// in force and SolverOptions::limits).
  bool limits = true;
  /// Smooth the root placement too.
  bool root = true;
};

/// One smoothed quantity and the fit of its components. Radians, metres, seconds.
struct SeriesSmoothing {
  enum class Kind {
    angle,     ///< one DOF's angle (one component)
    rotation,  ///< a joint's or the root's rotation (four components: the quaternion's w, x, y, z)
    position,  ///< the root joint centre's path (three components: x, y, z in the lab)
  };
  std::string label;                        ///< "r_elbow.x", "r_shoulder", "root.rotation", "root.position"
  Kind kind = Kind::angle;
  bool smoothed = false;                    ///< false: too few measured frames, left as solved
  /// Per component: the state model and the maximum-likelihood noise (r in units², q in units²/s³
  /// for constant velocity, units²/s⁵ for constant acceleration; a quaternion component has no unit).
  std::vector<math::KalmanModel> models;
  std::vector<math::KalmanNoise> noise;
  bool at_bound = false;                    ///< a component's ratio q/r ended on a bound of the search
  /// The measurement noise, as an SD: an angle's √r (rad); a rotation's per axis, √(4/3 Σ r) over
  /// its quaternion (a rotation noise of σ per axis gives its unit quaternion a variance of 3σ²/4
  /// in all); a position's per coordinate, √(Σ r / 3) (m).
  double noise_sd = 0.0;
  double smoothed_sd = 0.0;                 ///< the smoother's own error SD in the same terms (RMS over measured frames)
  double change_rms = 0.0;                  ///< RMS over measured frames of the change: angle, rotation angle (rad), distance (m)
  std::size_t measured_frames = 0;
  std::size_t bridged_frames = 0;           ///< frames without a measurement between measured ones
};

/// What the smoother did to one DOF (radians).
struct DofSmoothing {
  anatomy::DofIndex dof;
  std::string label;                        ///< DofModel::label
  std::size_t series = 0;                   ///< the index in TrialSmoothingReport::series of its angle or its joint's rotation
  bool smoothed = false;
  double change_rms_rad = 0.0;              ///< RMS over the measured frames of smoothed (and clamped) − solved
  std::size_t clamped_frames = 0;           ///< frames in which the limits moved the smoothed angle
};

struct TrialSmoothingReport {
  std::optional<math::KalmanModel> model;   ///< as asked (none: chosen per component)
  bool limits = true;
  bool root = true;
  double sample_interval_s = 0.0;           ///< the frames' spacing, as the series were sampled
  /// The joints (in pre-order: rotations of three-DOF joints, angles of the others), then the
  /// root's position and rotation when `root`.
  std::vector<SeriesSmoothing> series;
  std::vector<DofSmoothing> dofs;           ///< every DOF a chain of the plan moves, in DofIndex order
  double seconds = 0.0;                     ///< smoothing and recomputing the marker errors
};

/// Smooths `solution` (solved on `plan` and `trial`) in place as described above. Frames are
/// placed on the grid of their frame numbers (a frame missing from a selection of every k-th frame
/// is a gap); the sample interval is the grid step over trial.rate_hz (the frames' times when the
/// rate is unknown). Throws std::invalid_argument when `solution` was not solved on this model and
/// plan (sizes), or holds a frame the trial does not.
TrialSmoothingReport smooth_trial(const model::Skeleton& s, const anatomy::DofModel& dm, const Plan& plan,
                                  const mocap::MarkerTrial& trial, TrialSolution& solution,
                                  const TrialSmoothingOptions& options = {});

/// The same for an assembled problem (ik/problem.hpp).
TrialSmoothingReport smooth_trial(const SolveProblem& problem, TrialSolution& solution,
                                  const TrialSmoothingOptions& options = {});

}  // namespace rameno::ik
