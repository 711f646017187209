#pragma once
/// \file
/// Animation curves of a Motion (thesis §2.2.4, §7.2.3, §7.4; SPEC §13): zero-lag smoothing of
/// its rotation curves, the key-reduced keyframes that the X3D and VRML writers turn into
/// interpolators, and continuous Euler angles for BVH channels.
///
/// Frames and units as model::Motion: world = the trial's lab in model axes, metres, radians.

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "rameno/math/euler.hpp"
#include "rameno/model/motion.hpp"
#include "rameno/model/skeleton.hpp"

namespace rameno::model {

/// What smooth_motion did.
struct SmoothingReport {
  bool applied = false;       ///< false when the motion has fewer than 4 frames (left as it was)
  double cutoff_hz = 0.0;
  double rate_hz = 0.0;       ///< the motion's frame rate (1 / its time step)
  std::size_t pad_frames = 0; ///< odd-reflection padding at each end
  /// Largest change of any joint or root rotation (rad) and of the root translation (m).
  double max_rotation_change_rad = 0.0;
  double max_translation_change_m = 0.0;
  /// Where the largest rotation change is: the joint (none: the root's rotation) and the frame
  /// index into the motion.
  std::optional<JointId> max_rotation_joint;
  std::size_t max_rotation_frame = 0;
};

/// Zero-lag low-pass filtering of the animation (thesis §7.4, §10.3.1: "clean the curves so the
/// motion is smooth"): the second-order Butterworth section of math/butterworth.hpp run forward and
/// backward (4th order, −3 dB exactly at cutoff_hz, Winter 2009 §3.4.4) over each component of
/// every sign-continuous quaternion curve (joints and root), each result renormalised, and over
/// each coordinate of the root translation. Sign continuity first is what keeps a curve from
/// being averaged across a q / −q flip. Ends are padded by odd reflection over 3 periods of the
/// cut-off. Markers are measurements and are not touched.
/// Throws std::invalid_argument when the frames are not evenly spaced in time (within 1 % of the
/// mean step: a frame selection start:stop:step is) or cutoff_hz is not in (0, rate / 2).
SmoothingReport smooth_motion(Motion& motion, double cutoff_hz);

/// Thresholds of the Douglas–Peucker key reduction (math/douglas_peucker.hpp); none = keep every
/// frame as a key.
struct KeyReduction {
  std::optional<double> position_m;    ///< root translation and measured marker trajectories
  std::optional<double> rotation_rad;  ///< joint and root rotation curves (geodesic angle)
};

/// Keys kept against samples, summed over curves.
struct ReductionStats {
  std::size_t curves = 0, samples = 0, keys = 0;
  /// keys / samples (1 without reduction; 0 with no curve).
  [[nodiscard]] double kept_fraction() const {
    return samples ? static_cast<double>(keys) / static_cast<double>(samples) : 0.0;
  }
};

struct PositionKeys {
  std::vector<double> keys;               ///< in [0, 1]: (t − t_first) / duration
  std::vector<Eigen::Vector3d> values;
  std::size_t samples = 0;
};

struct RotationKeys {
  JointId joint;
  std::vector<double> keys;
  std::vector<Eigen::Quaterniond> values;  ///< sign-continuous
  std::size_t samples = 0;
};

/// Everything an X3D or VRML file needs to replay a Motion with interpolators (SPEC §13): one
/// position curve on the root joint, one rotation curve per moving joint, keys in [0, 1] and a
/// cycle time.
///
/// The root. A Joint is a Transform with its pivot at `center` c: x ↦ t + c + R (x − c). The
/// placement (T, P) of the whole figure and the root joint's own rotation R_0 combine into the root
/// joint's fields: rotation R = P · R_0 and translation t = T + P c − c, so that the humanoid
/// itself stays at rest and the file is an ordinary H-Anim animation.
struct Keyframes {
  double cycle_interval_s = 1.0;       ///< the motion's duration; 1 for a single frame
  PositionKeys root_translation;       ///< the root joint's `translation`
  std::vector<RotationKeys> rotations; ///< the root joint first, then every other joint that moves
  /// Measured marker trajectories (gaps skipped: the interpolator glides across them); markers with
  /// no sample at all are left out.
  std::vector<std::pair<std::string, PositionKeys>> markers;
  ReductionStats position_stats, rotation_stats;
};

/// Builds the keyframes, reducing each curve by Douglas–Peucker with the time-synchronised
/// distance, so that the interpolators reproduce every frame within the thresholds. A joint
/// "moves" when its rotation leaves the identity by more than 1e-9 rad in some frame.
/// Throws std::invalid_argument when the motion does not fit the skeleton or has no frame.
[[nodiscard]] Keyframes make_keyframes(const Skeleton& skeleton, const Motion& motion,
                                       const KeyReduction& reduction);

/// Intrinsic Euler angles (radians, in sequence order: R = R_a1 R_a2 R_a3, the BVH channel
/// convention) of a rotation curve, continuous from frame to frame: each frame takes, of its two
/// equivalent solutions shifted by multiples of 2π, the one nearest to the previous frame's
/// (math::euler_closest), so a curve never jumps by 360° or flips branch between frames.
[[nodiscard]] std::vector<Eigen::Vector3d> continuous_euler(std::span<const Eigen::Quaterniond> curve,
                                                            math::EulerSequence sequence);

}  // namespace rameno::model
