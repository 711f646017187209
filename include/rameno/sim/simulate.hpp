#pragma once
/// \file
/// Synthetic ground-truth trials (SPEC §14, thesis §9.1; docs/SIMULATOR.md): a subject performs an
/// arm motion, its posture is known in every frame, and the thesis's markers are "measured" with
/// noise, soft-tissue artefact and gaps. What `rameno simulate` writes.
///
/// Per frame: the motion gives the humerus relative to the thorax (sim/arm_motion.hpp); the
/// clavicle and scapula follow from the humerus's elevation and plane of elevation through a
/// published scapulohumeral rhythm (anatomy/rhythm.hpp), each relative to the subject's own rest
/// posture; the glenohumeral joint carries the rest of the humerothoracic motion; the elbow and
/// wrist rotate about axes from the subject's landmarks; the trunk may sway. Joint rotations are
/// composed from these segment orientations, the Sites follow by forward kinematics, and the
/// markers are the Sites plus artefact and noise. The truth (sim/ground_truth.hpp) records the
/// same posture. Deterministic for a seed on every platform (std::mt19937_64 with the transforms
/// written out, never the implementation-defined std distributions).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "rameno/anatomy/dof_model.hpp"
#include "rameno/anatomy/rhythm.hpp"
#include "rameno/sim/arm_motion.hpp"
#include "rameno/sim/ground_truth.hpp"
#include "rameno/mocap/lab_axes.hpp"
#include "rameno/mocap/marker_trial.hpp"
#include "rameno/model/skeleton.hpp"

namespace rameno::sim {

/// The thesis's right-arm marker set (SPEC §4, §7.2.1), in the order of its TSV files.
[[nodiscard]] const std::vector<std::string>& thesis_arm_markers();

/// Soft-tissue artefact: skin markers do not follow the bone exactly. Amplitudes at scale 1.
struct ArtefactOptions {
  double scale = 1.0;  ///< multiplies every amplitude below (`--sta`); 0 switches the artefact off
  /// The acromion marker slides under the skin at high elevation (thesis §7.2.1, §10.1.2): it moves
  /// relative to the scapula, medially and backwards along the spine of the scapula, by this much
  /// (metres) at 150° of elevation and beyond, blending in from 60° (smoothstep).
  double acromion_slide_m = 0.015;
  /// Skin over the humerus lags its axial rotation: the deltoid marker turns about the humerus's
  /// long axis by only (1 − lag) of the humerus's twist from rest (ArmPosture::twist).
  double deltoid_twist_lag = 0.3;
  /// The same for the epicondyle markers (bony landmarks under thin skin: little lag).
  double epicondyle_twist_lag = 0.1;
};

struct SimulationOptions {
  std::size_t frames = 1400;        ///< thesis §9.1: 7 s at 200 Hz
  double rate_hz = 200.0;
  std::uint64_t seed = 1;
  double noise_sd_m = 0.001;        ///< Gaussian noise per coordinate (1 mm)
  ArtefactOptions artefact;
  std::size_t gaps = 0;             ///< number of gaps, each in one marker
  std::size_t gap_min_frames = 5, gap_max_frames = 40;
  /// Markers that may have gaps; empty = every marker except the pelvis triangle (which places
  /// the root: a gap there would lose the whole frame, not one marker).
  std::vector<std::string> gap_markers;
  double sway_rad = 0.0;            ///< amplitude of a slow trunk sway (flexion; less bending, twist); 0 = still
  anatomy::RhythmModel rhythm = anatomy::RhythmModel::combined;
  std::vector<std::string> markers = thesis_arm_markers();  ///< Sites to measure, in column order
  mocap::LabAxes lab_axes = mocap::LabAxes::z_up();         ///< Qualisys: +Z up
  Eigen::Vector3d position = Eigen::Vector3d::Zero();       ///< the subject's root offset, model space (m)
  double heading_rad = 0.0;                                 ///< the subject's turn about the vertical
  int cameras = 6;                                          ///< header NO_OF_CAMERAS (thesis §9.1)
};

/// Where the motion comes from: a built-in motion over the whole trial, or curves in seconds.
struct MotionSource {
  std::string name;               ///< "ABD", … or the curve file's name (written to the truth header)
  std::optional<Motion> builtin;  ///< when empty, `curves` is played
  MotionCurves curves;

  static MotionSource of(Motion m);
  static MotionSource from_curves(std::string name, MotionCurves curves);
  /// The posture at frame `frame` of `frames` at `rate_hz`: a built-in motion spans the trial
  /// (first frame u = 0, last u = 1), curves are sampled at t = frame / rate.
  [[nodiscard]] ArmPosture at(std::size_t frame, std::size_t frames, double rate_hz) const;
};

struct SimulatedTrial {
  mocap::MarkerTrial markers;  ///< format "synthetic", positions in model space (lab_axes to write them back)
  GroundTruth truth;
};

/// Simulates `motion` performed by `subject`. `dofs` is the DOF model the truth's angles are
/// expressed in (build it as `rameno solve` does, on the subject, so that the columns match
/// angles.csv). Throws std::invalid_argument naming what is wrong: the subject lacks the ISB
/// landmarks of anatomy/isb_frames.hpp, a marker Site, the r_elbow or r_wrist joints; `dofs` was
/// not built for it; frames, rate or amplitudes out of range.
[[nodiscard]] SimulatedTrial simulate(const model::Skeleton& subject, const anatomy::DofModel& dofs,
                                      const MotionSource& motion, const SimulationOptions& options);

/// The DOF angles (radians) of a joint rotation in `dofs`'s terms for joint j: exact for a joint
/// with three DOFs (its Euler decomposition about the joint frame, innermost first: the solution
/// nearest to `reference`, for continuous curves, except within 15° of gimbal lock or without a
/// reference, where it is the one with the smaller angles);
/// for fewer DOFs the rotation is decomposed with the missing axes outermost and those dropped
/// (each angle unwrapped towards `reference`). Returns one angle per DOF of the joint, in DofModel
/// order.
[[nodiscard]] std::vector<double> joint_dof_angles(const anatomy::DofModel& dofs, model::JointId j,
                                                   const Eigen::Quaterniond& rotation,
                                                   const std::vector<double>* reference = nullptr);

}  // namespace rameno::sim
