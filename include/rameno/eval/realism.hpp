#pragma once
/// \file
/// Posture realism of the shoulder girdle, measured (thesis §10.2.4, SPEC §14 "Beyond";
/// docs/EXPERIMENTS.md). The thesis judged the scapula of each solved posture by eye (§9.3.1); this
/// evaluator scores every solved frame with numbers:
///
///  - **Orientation against the published rhythm.** The ISB scapula (from the posed AA, TS, AI
///    Sites) and clavicle relative to the ISB thorax (anatomy/isb_frames.hpp), as clinical angles
///    (anatomy/rhythm.hpp), minus what the scapulohumeral rhythm predicts for the same
///    humerothoracic elevation and plane of elevation (de Groot & Brand 2001, Ludewig et al. 2009;
///    anatomy::ShoulderRhythm, counted from the model's own rest girdle exactly as the simulator
///    counts it, so the simulator's truth scores zero).
///  - **Positions against the rhythm.** Where TS and AI would be with the rhythm's clavicle and
///    scapula about the model's SC and AC centres, and how far the solved TS and AI are from there.
///  - **The scapula on the thorax.** Signed distance of TS and AI from an ellipsoid fitted to the
///    thorax (ThoraxEllipsoid; positive = off the thorax, negative = inside it), as the Delft
///    shoulder model keeps them on one (van der Helm 1994, J Biomech 27:551–569).
///  - **AI and the spine.** The distance of AI from the line of the spinous processes (C7–T8), the
///    quantity of the lateral scapular slide test (Kibler 1998, Am J Sports Med 26:325–337), against
///    the range the rhythm predicts for that frame ± Kibler's clinical threshold of 1.5 cm.
///  - **Against the truth**, when a synthetic trial's truth is given: the same angles and the TS,
///    AI positions minus the true ones.
///
/// Every quantity is in the thorax segment's frame, so the root placement does not enter. The
/// thorax is the segment of the sternum (the parent joint of r_sternoclavicular); its ISB frame is
/// built at rest from IJ, PX, C7, T8 and carried by that segment (C7 and T8 sit on other vertebrae
/// that a spine chain may move; a bent spine must not enter the girdle's angles). Units: radians
/// and metres inside; the JSON of io/ reports degrees and millimetres.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "rameno/anatomy/dof_model.hpp"
#include "rameno/anatomy/isb_frames.hpp"
#include "rameno/anatomy/rhythm.hpp"
#include "rameno/ik/trial_solver.hpp"
#include "rameno/sim/ground_truth.hpp"
#include "rameno/mocap/marker_trial.hpp"
#include "rameno/model/pose.hpp"
#include "rameno/model/skeleton.hpp"

namespace rameno::eval {

/// Kibler's clinical threshold for the lateral scapular slide test: 1.5 cm (Kibler 1998).
inline constexpr double kScapularSlideThreshold_m = 0.015;

/// An ellipsoid with its axes along the ISB thorax axes (X forward, Y up, Z right), in the
/// thorax's ISB coordinates at rest (origin IJ, metres).
///
/// Fitted by linear least squares to the thorax's surface points of the model at rest: IJ, PX,
/// C7, T8, the T1 spinous process (Site vt1), the right sternoclavicular Site, and the right TS and
/// AI (the scapula rests on the thorax, as in the Delft model), with the mirror image of every
/// lateral point. The ellipsoid is symmetric about the mid-sagittal plane and its centre is at the
/// height of the midpoint of PX and T8 (the landmarks span too little of the thorax's height to
/// fit that too); with x̄ the points' mean depth, A (x − x̄)² + B (y − y_c)² + C z² + D (x − x̄) = 1
/// gives the centre (x̄ − D/2A, y_c, 0) and radii √(g/A), √(g/B), √(g/C), g = 1 + D²/4A.
struct ThoraxEllipsoid {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< ISB thorax coordinates at rest, metres
  Eigen::Vector3d radii = Eigen::Vector3d::Zero();   ///< along ISB X, Y, Z, metres
  double fit_rms_m = 0.0;                            ///< RMS signed distance of the fitted points
  std::vector<std::string> points;                   ///< the Sites fitted (mirror images not listed)
};

/// Fits the ellipsoid to a skeleton at rest. nullopt, with *why, when a Site is missing or the
/// fit is not an ellipsoid (a coefficient A, B, C not positive).
std::optional<ThoraxEllipsoid> fit_thorax_ellipsoid(const model::Skeleton& skeleton, const anatomy::IsbShoulderFrames& isb,
                                                    std::string* why = nullptr);

/// Signed Euclidean distance of point p (same coordinates as the ellipsoid) from the surface:
/// positive outside, negative inside. The closest point is found by bisection on the Lagrange
/// multiplier (Eberly, "Distance from a point to an ellipse, an ellipsoid, or a hyperellipsoid",
/// 2013), to 1e-12 m.
[[nodiscard]] double signed_distance(const ThoraxEllipsoid& e, const Eigen::Vector3d& p);

struct RealismOptions {
  anatomy::RhythmModel rhythm = anatomy::RhythmModel::combined;
  double slide_tolerance_m = kScapularSlideThreshold_m;  ///< half-width of the AI–spine range
};

/// The girdle angle errors of one frame, solved minus reference, radians (wrapped to (−π, π]).
struct GirdleErrors {
  double scapula_protraction = 0.0;      ///< ISB internal rotation of the scapula (protraction +)
  double scapula_upward_rotation = 0.0;
  double scapula_posterior_tilt = 0.0;
  double clavicle_elevation = 0.0;
  double clavicle_retraction = 0.0;
};

/// Everything measured on one solved frame.
struct FrameRealism {
  std::int64_t frame = 0;
  anatomy::HumerothoracicAngles humerothoracic;  ///< direction angles of the humerus (axial 0)
  anatomy::GirdleAngles solved;                  ///< clavicle and scapula relative to the thorax
  anatomy::GirdleAngles reference;               ///< the rhythm at the same elevation and plane
  GirdleErrors rhythm_error;                     ///< solved − reference
  double ts_from_rhythm_m = 0.0, ai_from_rhythm_m = 0.0;  ///< distance from the rhythm's TS, AI
  /// Signed distance from the thorax ellipsoid (NaN without one).
  double ts_off_thorax_m = 0.0, ai_off_thorax_m = 0.0;
  double ai_spine_m = 0.0;                    ///< AI from the line C7–T8
  double ai_spine_reference_m = 0.0;          ///< the same for the rhythm's AI
  bool ai_spine_in_range = true;              ///< |ai_spine − reference| ≤ slide tolerance
  /// Against the truth (nullopt without one, or when the truth lacks this frame).
  std::optional<GirdleErrors> truth_error;
  double ts_truth_m = 0.0, ai_truth_m = 0.0;  ///< distance from the true TS, AI (with truth_error)
};

/// Evaluates solved postures of one model. Built once; evaluate() allocates nothing.
class RealismEvaluator {
 public:
  /// nullopt, with *why, when the model lacks the ISB landmarks or the shoulder chain.
  static std::optional<RealismEvaluator> make(const model::Skeleton& skeleton, const RealismOptions& options = {},
                                              std::string* why = nullptr);

  /// Scores the posture whose forward kinematics is in `fk` (world frame, any root placement).
  /// `truth`, when given, is the true posture of this frame in the same world frame: the girdle
  /// angles and the true TS and AI positions (`to_world` maps the truth's positions, e.g. between
  /// lab-axes conventions).
  [[nodiscard]] FrameRealism evaluate(const model::KinematicsWorkspace& fk, std::int64_t frame,
                                      const sim::TruthFrame* truth = nullptr,
                                      const Eigen::Matrix3d& to_world = Eigen::Matrix3d::Identity()) const;

  [[nodiscard]] const std::optional<ThoraxEllipsoid>& ellipsoid() const { return ellipsoid_; }
  [[nodiscard]] const anatomy::ShoulderRhythm& rhythm() const { return rhythm_; }
  [[nodiscard]] const anatomy::IsbShoulderFrames& frames() const { return isb_; }
  [[nodiscard]] const RealismOptions& options() const { return options_; }

 private:
  RealismEvaluator(anatomy::IsbShoulderFrames isb, anatomy::ShoulderRhythm rhythm, RealismOptions options)
      : isb_(std::move(isb)), rhythm_(std::move(rhythm)), options_(options) {}
  anatomy::IsbShoulderFrames isb_;
  anatomy::ShoulderRhythm rhythm_;
  RealismOptions options_;
  std::optional<ThoraxEllipsoid> ellipsoid_;
  model::SiteId aa_, ts_, ai_;
  Eigen::Vector3d ij_rest_, thorax_centre_; ///< IJ and the thorax joint's centre, model space at rest
  Eigen::Vector3d c7_, t8_;                 ///< ISB thorax coordinates at rest
  Eigen::Vector3d sc_centre_, ac_centre_;   ///< joint centres, ISB thorax coordinates at rest
  Eigen::Vector3d ts_rest_, ai_rest_;       ///< ISB thorax coordinates at rest
};

/// Mean (signed), RMS and largest magnitude of a quantity over frames.
struct Summary {
  double mean = 0.0, rms = 0.0, max = 0.0;
  std::size_t count = 0;
};

/// Below this humerothoracic elevation the rhythm says nothing reliable about the scapula (its
/// "setting phase", Inman 1944; the regressions are fitted from about 30° up): a trial whose humerus
/// never reaches it has its realism reported as "n/a" (radians).
inline constexpr double kRealismMinElevation = 30.0 * 3.14159265358979323846 / 180.0;

struct RealismSummary {
  std::size_t frames = 0;
  /// Frames with the humerus elevated at least kRealismMinElevation, and the largest elevation
  /// (radians). No elevated frame: the figures against the rhythm are not meaningful ("n/a").
  std::size_t elevated_frames = 0;
  double max_elevation = 0.0;
  [[nodiscard]] bool applicable() const { return elevated_frames > 0; }
  anatomy::RhythmModel rhythm = anatomy::RhythmModel::combined;
  Summary scapula_protraction, scapula_upward_rotation, scapula_posterior_tilt, clavicle_elevation,
      clavicle_retraction;                            ///< errors against the rhythm, radians
  Summary ts_from_rhythm, ai_from_rhythm;             ///< metres
  std::optional<Summary> ts_off_thorax, ai_off_thorax;  ///< metres, signed (nullopt: no ellipsoid)
  Summary ai_spine;                                   ///< metres (the distance itself)
  double ai_spine_min = 0.0;                          ///< smallest AI–spine distance, metres
  std::size_t ai_spine_out_of_range = 0;              ///< frames outside the rhythm ± tolerance
  /// Against the truth (frames that had one).
  std::size_t truth_frames = 0;
  std::optional<Summary> truth_scapula_protraction, truth_scapula_upward_rotation, truth_scapula_posterior_tilt,
      truth_clavicle_elevation, truth_clavicle_retraction, truth_ts, truth_ai;
};

struct RealismReport {
  std::vector<FrameRealism> frames;  ///< one per solved frame, in solution order
  RealismSummary summary;
  std::optional<ThoraxEllipsoid> ellipsoid;
};

[[nodiscard]] RealismSummary summarize(const std::vector<FrameRealism>& frames, anatomy::RhythmModel rhythm);

/// Scores every frame of a solution (skeleton `s`, DOF model `dm`, placements from the solution).
/// `truth` (optional) is matched by frame number; its positions are mapped into the trial's model
/// space through both lab-axes conventions, as eval::compare_with_truth does. Returns nullopt, with
/// *why, when the model cannot be evaluated (no ISB landmarks).
[[nodiscard]] std::optional<RealismReport> evaluate_realism(const model::Skeleton& s, const anatomy::DofModel& dm,
                                                            const mocap::MarkerTrial& trial,
                                                            const ik::TrialSolution& solution,
                                                            const sim::GroundTruth* truth = nullptr,
                                                            const RealismOptions& options = {},
                                                            std::string* why = nullptr);

}  // namespace rameno::eval
