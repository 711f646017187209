#include "rameno/sim/arm_motion.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <stdexcept>

#include "rameno/math/angle.hpp"

namespace rameno::sim {
namespace {

using math::deg_to_rad;

// Timing of every built-in motion, as fractions of the trial: rest until kStart, the movement to
// its extreme until kPeak0, a hold until kPeak1, back to rest by kEnd, rest. With the thesis's
// 7 s, 1400 frames the extreme lies around frame 700 and the protocol's frames 80..1200 (§9.1)
// cover the whole movement.
constexpr double kStart = 0.06, kPeak0 = 0.47, kPeak1 = 0.53, kEnd = 0.94;

// Minimum-jerk blend 0 -> 1 over x in [0, 1] (zero velocity and acceleration at both ends).
double min_jerk(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * x * (10.0 + x * (-15.0 + 6.0 * x));
}

// Out-and-back profile: 0 at rest, 1 at the extreme.
double out_and_back(double u) {
  if (u <= kPeak0) return min_jerk((u - kStart) / (kPeak0 - kStart));
  if (u <= kPeak1) return 1.0;
  return 1.0 - min_jerk((u - kPeak1) / (kEnd - kPeak1));
}

// The distal joints "move a little" (§9.1 measured the whole arm): the elbow bends from 10° to
// 25°, the forearm pronates 10°, the wrist flexes 6° and deviates 4°, all with the main profile.
void distal(ArmPosture& a, double s) {
  a.elbow_flexion = deg_to_rad(10.0 + 15.0 * s);
  a.pronation = deg_to_rad(10.0 * s);
  a.wrist_flexion = deg_to_rad(6.0 * s);
  a.wrist_deviation = deg_to_rad(4.0 * s);
}

// A key posture of a circuit motion: time fraction, plane, elevation, twist (degrees).
struct Key {
  double u, plane, elevation, twist;
};

// EX: from rest backwards into hyperextension, out to the side, up to full elevation, forwards into
// flexion and across the body into horizontal adduction, back to rest; the humerus rotating
// externally (negative twist) on the way. IN: the reverse circuit with internal rotation (the
// hand ends behind the back in hyperextension). Planes sweep monotonically, so the humerus circles.
constexpr std::array<Key, 9> kExternal{{{0.00, -90, 0, 0},
                                        {kStart, -90, 0, 0},
                                        {0.20, -90, 50, -20},
                                        {0.34, 0, 95, -50},
                                        {0.50, 50, 150, -70},
                                        {0.64, 95, 110, -40},
                                        {0.78, 135, 80, -20},
                                        {kEnd, 135, 0, 0},
                                        {1.00, 135, 0, 0}}};
constexpr std::array<Key, 9> kInternal{{{0.00, 135, 0, 0},
                                        {kStart, 135, 0, 0},
                                        {0.20, 135, 80, 30},
                                        {0.34, 95, 110, 45},
                                        {0.50, 50, 140, 40},
                                        {0.64, 0, 95, 55},
                                        {0.78, -90, 50, 70},
                                        {kEnd, -90, 0, 0},
                                        {1.00, -90, 0, 0}}};

// Cubic Hermite through the keys with finite-difference (Catmull–Rom) tangents, zero at the rest
// keys: continuous velocity, no stop at the intermediate postures.
template <std::size_t N>
ArmPosture circuit(const std::array<Key, N>& keys, double u) {
  std::size_t i = 0;
  while (i + 2 < N && u > keys[i + 1].u) ++i;
  const Key& a = keys[i];
  const Key& b = keys[i + 1];
  auto tangent = [&](std::size_t k, double Key::*field) {
    if (k == 0 || k + 1 >= N || keys[k].elevation == 0.0) return 0.0;
    return (keys[k + 1].*field - keys[k - 1].*field) / (keys[k + 1].u - keys[k - 1].u);
  };
  const double h = b.u - a.u, t = std::clamp((u - a.u) / h, 0.0, 1.0);
  const double t2 = t * t, t3 = t2 * t;
  const double h00 = 2 * t3 - 3 * t2 + 1, h10 = t3 - 2 * t2 + t, h01 = -2 * t3 + 3 * t2, h11 = t3 - t2;
  auto interp = [&](double Key::*field) {
    return h00 * (a.*field) + h10 * h * tangent(i, field) + h01 * (b.*field) + h11 * h * tangent(i + 1, field);
  };
  ArmPosture p;
  p.plane_of_elevation = deg_to_rad(interp(&Key::plane));
  p.elevation = deg_to_rad(std::max(0.0, interp(&Key::elevation)));
  p.twist = deg_to_rad(interp(&Key::twist));
  // The distal joints follow how far the arm is from rest.
  distal(p, std::clamp(p.elevation / deg_to_rad(150.0), 0.0, 1.0));
  return p;
}

// STATIC: the anatomical position held, with the small involuntary motion of a standing subject:
// the arm swings up to 2° from the side and the trunk rocks ±0.5° (a few slow cycles, no random
// stream, so that the motion is the same for every seed).
ArmPosture static_pose(double u) {
  ArmPosture p;
  p.elevation = deg_to_rad(1.0) * (1.0 - std::cos(math::kTwoPi * 2.0 * u));
  p.plane_of_elevation = deg_to_rad(20.0) * std::sin(math::kTwoPi * 1.5 * u);
  p.trunk_flexion = deg_to_rad(0.5) * std::sin(math::kTwoPi * 3.0 * u);
  p.trunk_lateral_bending = deg_to_rad(0.3) * std::sin(math::kTwoPi * 2.5 * u);
  return p;
}

// CIRCUMDUCTION: from rest the arm rises into a circle of the humerus about a centre direction at
// 45° of elevation (±25° of elevation, ±35° of plane), four circles while the centre's plane moves
// from −20° (behind the frontal plane) to 100° (past the sagittal plane), then back to rest. The
// elevation stays below 70°, where the acromion marker does not yet slide (simulate.hpp), and the
// elbow, forearm and wrist are still (15° of elbow flexion), so only the glenohumeral joint and the
// girdle move: a functional trial for the GH centre.
ArmPosture circumduction(double u) {
  constexpr double kCircles = 4.0;
  const double x = std::clamp((u - kStart) / (kEnd - kStart), 0.0, 1.0);
  // Envelope: in over the first eighth, out over the last.
  const double envelope = min_jerk(x * 8.0) * (1.0 - min_jerk((x - 0.875) * 8.0));
  const double phase = math::kTwoPi * kCircles * x;
  ArmPosture p;
  p.elevation = envelope * deg_to_rad(45.0 + 25.0 * std::sin(phase));
  p.plane_of_elevation = deg_to_rad(-20.0 + 120.0 * x + 35.0 * std::cos(phase));
  p.elbow_flexion = deg_to_rad(15.0);
  return p;
}

// ELBOWFLEX: the arm hangs still at the side while the elbow flexes from 10° to 130° and back,
// twice, the forearm pronating with the flexion (0° -> 30°) and the wrist still: a functional trial
// for the elbow's flexion axis (ik/calibrate.hpp). The pronation makes the forearm markers leave
// pure circles about the flexion axis, as a real forearm does.
ArmPosture elbow_flexion(double u) {
  const double x = std::clamp((u - kStart) / (kEnd - kStart), 0.0, 1.0);
  // Two out-and-back cycles, each a minimum-jerk rise and fall.
  const double c = std::fmod(2.0 * x, 1.0) + (x >= 1.0 ? 1.0 : 0.0);
  const double s = c <= 0.5 ? min_jerk(2.0 * c) : 1.0 - min_jerk(2.0 * c - 1.0);
  ArmPosture p;
  p.elbow_flexion = deg_to_rad(10.0 + 120.0 * s);
  p.pronation = deg_to_rad(30.0 * s);
  return p;
}

}  // namespace

std::optional<Motion> parse_motion(std::string_view code) {
  std::string up;
  for (char c : code) up += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (up == "ABD") return Motion::abduction;
  if (up == "FLX") return Motion::flexion;
  if (up == "EX") return Motion::external_rotation;
  if (up == "IN") return Motion::internal_rotation;
  if (up == "SCAPTION") return Motion::scaption;
  if (up == "STATIC") return Motion::static_pose;
  if (up == "CIRCUMDUCTION") return Motion::circumduction;
  if (up == "ELBOWFLEX") return Motion::elbow_flexion;
  return std::nullopt;
}

std::string_view motion_code(Motion m) {
  switch (m) {
    case Motion::abduction: return "ABD";
    case Motion::flexion: return "FLX";
    case Motion::external_rotation: return "EX";
    case Motion::internal_rotation: return "IN";
    case Motion::scaption: return "SCAPTION";
    case Motion::static_pose: return "STATIC";
    case Motion::circumduction: return "CIRCUMDUCTION";
    case Motion::elbow_flexion: return "ELBOWFLEX";
  }
  return "?";
}

ArmPosture builtin_arm_motion(Motion m, double u) {
  u = std::clamp(u, 0.0, 1.0);
  if (m == Motion::external_rotation) return circuit(kExternal, u);
  if (m == Motion::internal_rotation) return circuit(kInternal, u);
  if (m == Motion::static_pose) return static_pose(u);
  if (m == Motion::circumduction) return circumduction(u);
  if (m == Motion::elbow_flexion) return elbow_flexion(u);
  const double s = out_and_back(u);
  ArmPosture p;
  // Full elevation: 165° humerothoracic in abduction and flexion, 160° in the scapular plane. Frontal
  // abduction needs external rotation of the humerus to clear the greater tuberosity under the
  // acromion; flexion and scaption need less.
  switch (m) {
    case Motion::abduction:
      p.plane_of_elevation = 0.0;
      p.elevation = deg_to_rad(165.0) * s;
      p.twist = deg_to_rad(-45.0) * s;
      break;
    case Motion::flexion:
      p.plane_of_elevation = deg_to_rad(90.0);
      p.elevation = deg_to_rad(165.0) * s;
      p.twist = deg_to_rad(-10.0) * s;
      break;
    default:  // scaption
      p.plane_of_elevation = deg_to_rad(40.0);
      p.elevation = deg_to_rad(160.0) * s;
      p.twist = deg_to_rad(-25.0) * s;
      break;
  }
  distal(p, s);
  return p;
}

std::optional<std::string> MotionCurves::invalid_reason() const {
  if (time_s.empty()) return "the motion curves have no sample";
  if (time_s.size() != postures.size()) return "the motion curves have different numbers of times and postures";
  for (std::size_t i = 0; i < time_s.size(); ++i) {
    if (!std::isfinite(time_s[i])) return "a time of the motion curves is not finite";
    if (i > 0 && !(time_s[i] > time_s[i - 1])) return "the times of the motion curves do not increase";
  }
  return std::nullopt;
}

ArmPosture MotionCurves::at(double t) const {
  if (time_s.empty() || time_s.size() != postures.size())
    throw std::invalid_argument("MotionCurves: no samples, or times and postures differ in count");
  if (t <= time_s.front()) return postures.front();
  if (t >= time_s.back()) return postures.back();
  const auto it = std::upper_bound(time_s.begin(), time_s.end(), t);
  const std::size_t i = static_cast<std::size_t>(it - time_s.begin()) - 1;
  const double w = (t - time_s[i]) / (time_s[i + 1] - time_s[i]);
  const ArmPosture& a = postures[i];
  const ArmPosture& b = postures[i + 1];
  auto mix = [&](double ArmPosture::*f) { return (1.0 - w) * (a.*f) + w * (b.*f); };
  ArmPosture p;
  for (double ArmPosture::*f :
       {&ArmPosture::plane_of_elevation, &ArmPosture::elevation, &ArmPosture::twist, &ArmPosture::elbow_flexion,
        &ArmPosture::pronation, &ArmPosture::wrist_flexion, &ArmPosture::wrist_deviation, &ArmPosture::trunk_flexion,
        &ArmPosture::trunk_lateral_bending, &ArmPosture::trunk_axial_rotation})
    p.*f = mix(f);
  return p;
}

}  // namespace rameno::sim
