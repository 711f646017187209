#pragma once
/// \file
/// Motions of the right upper limb in anatomical terms, for synthetic trials (sim/simulate.hpp,
/// docs/SIMULATOR.md): the thesis's four test motions (§9.1) — abduction, flexion, and the two
/// "rotations" through extreme positions — plus scapular-plane elevation, and playback of
/// user-given angle curves.
///
/// The humerus is described relative to its rest orientation, in the axes of the subject's ISB
/// thorax frame (X forward, Y up, Z right): a twist τ about the thorax's vertical axis, then a swing
/// by the elevation e about the horizontal axis perpendicular to the plane of elevation p,
///     R = R_Y(p) · R_X(−e) · R_Y(−p) · R_Y(τ) = R_Y(p) · R_X(−e) · R_Y(τ − p).
/// At e = 0 the plane drops out (unlike ISB's own Y–X–Y angles, where plane and axial rotation
/// trade off), so a motion may start in any plane from rest. The true ISB humerothoracic angles of
/// the result are what the truth file reports. The shoulder girdle is not part of the motion: it
/// follows from the humerus through the scapulohumeral rhythm. Angles in radians.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rameno::sim {

/// The arm (and trunk) at one instant. Radians; zero everywhere is the model's rest pose.
struct ArmPosture {
  double plane_of_elevation = 0.0;  ///< 0 = frontal plane (abduction), +π/2 = flexion, −π/2 = extension
  double elevation = 0.0;           ///< swing of the humerus from its rest direction, ≥ 0
  double twist = 0.0;               ///< humeral axial rotation from rest, internal positive
  double elbow_flexion = 0.0;       ///< about the epicondyle axis
  double pronation = 0.0;           ///< forearm, about its long axis
  double wrist_flexion = 0.0;       ///< palmar flexion positive
  double wrist_deviation = 0.0;     ///< ulnar deviation positive
  double trunk_flexion = 0.0;           ///< forward positive, spread over the lumbar and thoracic spine
  double trunk_lateral_bending = 0.0;   ///< to the right positive
  double trunk_axial_rotation = 0.0;    ///< turning to the left positive
};

/// The built-in motions.
enum class Motion : std::uint8_t {
  abduction,          ///< ABD: frontal-plane abduction from rest to full elevation and back
  flexion,            ///< FLX: forward flexion to full elevation and back
  external_rotation,  ///< EX: a circuit through hyperextension, abduction, full elevation, flexion and
                      ///< adduction in front of the body, the humerus rotating externally
  internal_rotation,  ///< IN: the same circuit the other way round, the humerus rotating internally
  scaption,           ///< SCAPTION: elevation in the scapular plane (40° in front of the frontal plane)
  static_pose,        ///< STATIC: the anatomical position (arm at the side, elbow straight) with a
                      ///< small sway of the arm and trunk, for subject calibration (ik/calibrate.hpp)
  circumduction,      ///< CIRCUMDUCTION: a functional glenohumeral trial: four arm circles whose
                      ///< centre moves from the frontal to the sagittal plane, the elbow still
  elbow_flexion,      ///< ELBOWFLEX: a functional elbow trial: the arm still at the side, the elbow
                      ///< flexing 10° -> 130° and back twice, the forearm pronating up to 30° with it
};

/// "ABD", "FLX", "EX", "IN", "SCAPTION", "STATIC", "CIRCUMDUCTION", "ELBOWFLEX" (case-insensitive); nullopt otherwise.
[[nodiscard]] std::optional<Motion> parse_motion(std::string_view code);
[[nodiscard]] std::string_view motion_code(Motion m);

/// The built-in motion at normalised time u ∈ [0, 1] of the trial (clamped): a short rest, the
/// movement, a short hold at its extreme, the way back and a short rest (docs/SIMULATOR.md gives
/// the key postures). Smooth (continuous velocity).
[[nodiscard]] ArmPosture builtin_arm_motion(Motion m, double u);

/// Angle curves sampled at increasing times (seconds), played back by linear interpolation and
/// held constant before the first and after the last sample.
struct MotionCurves {
  std::vector<double> time_s;
  std::vector<ArmPosture> postures;
  /// Why the curves cannot be played (no sample, sizes differ, times not finite or not
  /// increasing), or nullopt.
  [[nodiscard]] std::optional<std::string> invalid_reason() const;
  /// The posture at time t (seconds). Requires valid curves (invalid_reason() empty); throws
  /// std::invalid_argument when there is no sample or the sizes differ.
  [[nodiscard]] ArmPosture at(double t) const;
};

}  // namespace rameno::sim
