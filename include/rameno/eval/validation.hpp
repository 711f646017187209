#pragma once
/// \file
/// Validation against held-out markers (`rameno validate`, docs/VALIDATION.md): markers measured in
/// the trial but left out of the solve (ik::ProblemOptions::excluded_markers) say how far the
/// solved model is from the subject where nothing pulled it. For each held-out marker, the
/// distance from its model Site per frame; when the held-out markers include the scapula's three
/// ISB landmarks (the markers bound to the Sites r_angulus_acromialis, r_trigonum_spinae and
/// r_angulus_inferior: AA, TS, AI), the ISB scapulothoracic angles of the measured scapula (its
/// frame built from the three markers, anatomy/isb_frames.hpp) and of the solved one (from the
/// solved Sites), both relative to the solved thorax's ISB frame, per frame (Wu et al. 2005, Y–X–Z:
/// internal rotation, upward rotation, posterior tilt; anatomy/rhythm.hpp's signs). Everything
/// also per 30° bin of humerothoracic elevation (the solved humerus relative to the solved
/// thorax). Radians and metres inside.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "rameno/anatomy/rhythm.hpp"
#include "rameno/ik/problem.hpp"
#include "rameno/ik/trial_solver.hpp"

namespace rameno::eval {

/// Statistics of a non-negative error (a distance) or of a signed difference (an angle: rms and
/// mean, max of the absolute value).
struct ValidationStats {
  std::size_t frames = 0;
  double rms = 0.0, mean = 0.0, median = 0.0, max = 0.0;
};
[[nodiscard]] ValidationStats validation_stats(std::vector<double> values);

struct HeldOutMarker {
  std::string name;          ///< the trial's marker
  std::string site;          ///< its model Site
  ValidationStats error_m;        ///< distance from the Site over the frames where it was measured
  /// The rigid floor, when three or more held-out markers have their Sites on this marker's
  /// segment (the model's: a Site the model puts on the scapula counts with the scapula's, whatever
  /// its marker's name): per frame, the Sites' geometry fitted rigidly (least squares) to the
  /// group's measured markers (those measured in the frame, at least three), and this marker's
  /// distance from its fitted Site. What is left is the markers moving against each other (skin
  /// over a bone sliding), which no pose of the segment follows: the group's sum of squared
  /// floors is a lower bound of its sum of squared errors for any pose, a marker's own floor is
  /// not one of its error. nullopt for a marker without such a group or without a fitted frame.
  std::optional<ValidationStats> rigid_floor_m;
};

/// The measured and the solved scapula of one frame, relative to the solved thorax.
struct ScapulaFrame {
  std::int64_t frame = 0;
  double elevation = 0.0;    ///< humerothoracic elevation (solved), radians
  double plane = 0.0;        ///< humerothoracic plane of elevation (solved), radians
  anatomy::ScapulaAngles measured, solved;
};

struct ScapulaValidation {
  std::string aa, ts, ai;    ///< the held-out markers taken as AA, TS, AI
  std::vector<ScapulaFrame> frames;  ///< frames where all three were measured and the root placed
  /// solved − measured, radians.
  ValidationStats internal_rotation, upward_rotation, posterior_tilt;
};

/// One bin of humerothoracic elevation [from, to).
struct ElevationBin {
  double from = 0.0, to = 0.0;       ///< radians
  std::size_t frames = 0;            ///< solved frames whose elevation falls in the bin
  std::vector<ValidationStats> held_out;  ///< per held-out marker, as ValidationReport::held_out
  std::vector<std::optional<ValidationStats>> rigid_floor;  ///< per held-out marker, as HeldOutMarker::rigid_floor_m
  std::optional<ValidationStats> internal_rotation, upward_rotation, posterior_tilt;  ///< with a scapula
};

struct ValidationReport {
  std::vector<HeldOutMarker> held_out;
  std::optional<ScapulaValidation> scapula;
  std::vector<ElevationBin> bins;    ///< 30° bins from 0 up to the largest elevation solved
  std::string no_elevation;          ///< why there are no bins (a model without the ISB shoulder landmarks)
};

/// The validation of a solved problem. Frames whose root was not placed are left out. Throws
/// std::invalid_argument when the problem has no excluded marker.
[[nodiscard]] ValidationReport validate_held_out(const ik::SolveProblem& problem, const ik::TrialSolution& solution);

}  // namespace rameno::eval
