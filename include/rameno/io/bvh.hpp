#pragma once
/// \file
/// Biovision BVH motion files (thesis §2.2.5, SPEC §13): reading, writing, and conversion from and
/// to a rameno skeleton and Motion.
///
/// The format. HIERARCHY: ROOT name { OFFSET x y z  CHANNELS n c1 … cn  JOINT … { … }  End Site
/// { OFFSET x y z } }; MOTION: `Frames: N`, `Frame Time: dt` (seconds), then one line of values per
/// frame, the channels of every joint in the order of the hierarchy. Channel names are Xposition,
/// Yposition, Zposition, Xrotation, Yrotation, Zrotation (degrees; any order, each at most once).
/// Semantics, as Blender's and three.js's importers read it: a joint's frame is its parent's moved
/// by OFFSET, or by the position channels where it has them (they replace the OFFSET, so a root's
/// position channels are its position in the world); its rotation channels compose in the listed
/// order, R = R_c1 · R_c2 · R_c3 (e.g. "Zrotation Xrotation Yrotation": R = Rz Rx Ry, thesis §2.2.5);
/// at rest every joint frame is parallel to the world's. Lengths are in the file's unit, which BVH
/// does not state (rameno writes centimetres by default); the conversions take it as a scale.
///
/// Errors (ParseError with file, line and column): not text, a missing or misspelt keyword, a
/// CHANNELS count that does not match its names or an unknown or repeated channel, a bad number,
/// unbalanced braces, nesting deeper than max_depth, more joints than max_joints, a frame line
/// with the wrong number of values, fewer frames than `Frames:` says, a frame count that the file
/// is too short to hold (checked before anything is allocated for it). Warnings: frames beyond
/// the `Frames:` count (ignored).

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rameno/io/result.hpp"
#include "rameno/math/euler.hpp"
#include "rameno/model/motion.hpp"
#include "rameno/model/skeleton.hpp"

namespace rameno::io {

enum class BvhChannel : std::uint8_t { x_position, y_position, z_position, x_rotation, y_rotation, z_rotation };

/// "Xposition" … "Zrotation".
[[nodiscard]] std::string_view bvh_channel_name(BvhChannel c);

struct BvhJoint {
  std::string name;
  std::optional<std::size_t> parent;     ///< index into Bvh::joints; none for the root
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< from the parent's frame, file units
  std::vector<BvhChannel> channels;
  std::optional<Eigen::Vector3d> end_site;           ///< End Site OFFSET, file units
  std::size_t first_channel = 0;         ///< column of its first channel in a frame's values
  bool operator==(const BvhJoint&) const = default;
};

struct Bvh {
  std::vector<BvhJoint> joints;          ///< depth-first pre-order, as in the file
  std::size_t frame_count = 0;
  double frame_time_s = 0.0;
  std::vector<double> values;            ///< frame_count × channel_count(), as written (degrees, file units)

  [[nodiscard]] std::size_t channel_count() const;
  [[nodiscard]] const double* frame(std::size_t f) const { return values.data() + f * channel_count(); }
  bool operator==(const Bvh&) const = default;
};

struct BvhReadOptions {
  std::size_t max_depth = 256;
  std::size_t max_joints = 100000;
};

Result<Bvh> read_bvh(const std::string& path, const BvhReadOptions& options = {}, std::vector<Warning>* warnings = nullptr);
Result<Bvh> parse_bvh(std::string_view text, const std::string& file, const BvhReadOptions& options = {},
                      std::vector<Warning>* warnings = nullptr);

/// BVH text; values with `decimals` digits after the point (6: 1e-6 degree, 1e-6 file units).
[[nodiscard]] std::string format_bvh(const Bvh& bvh, int decimals = 6);

struct BvhWriteOptions {
  /// Metres per file unit: 0.01 writes centimetres (MotionBuilder, Maya, CMU-like sizes).
  double unit_m = 0.01;
  /// Rotation channel order of every joint. With auto_order, each joint instead gets the
  /// Tait–Bryan order whose middle angle stays farthest from gimbal lock over the motion.
  math::EulerSequence order = math::kZXY;
  bool auto_order = false;
};

/// The BVH of a rameno motion: every joint of the skeleton (so the hierarchy is the model's), OFFSET
/// = its rest centre minus its parent's (the root's: its rest centre), the root with six channels
/// (its world position, then rotations), every other joint with three rotation channels, End Site
/// at the farthest Site of a joint without children (zero offset when it carries none). Angles are
/// continuous from frame to frame (model::continuous_euler). Frame Time is the mean time step (1/30 s
/// for a single frame); BVH has no room for uneven steps. Throws std::invalid_argument when the
/// motion does not fit the skeleton or unit_m is not positive.
[[nodiscard]] Bvh bvh_from_motion(const model::Skeleton& skeleton, const model::Motion& motion,
                                  const BvhWriteOptions& options = {});

/// A skeleton from a BVH hierarchy: one joint per ROOT/JOINT with centre = the sum of OFFSETs down
/// to it, times unit_m (metres); End Sites become Sites named "<joint>_end". Throws
/// std::invalid_argument for duplicate joint names (SkeletonBuilder).
[[nodiscard]] model::Skeleton skeleton_from_bvh(const Bvh& bvh, double unit_m);

/// The motion of a BVH on that skeleton (same joint order): per frame, each joint's rotation from
/// its channels; the root's placement from its position and rotation channels (a position
/// channel replaces that coordinate of the root's OFFSET; without any the root stays at its OFFSET). Non-root position channels move a joint away from
/// its rest offset, which a rameno Motion cannot hold: they are ignored, with a warning.
[[nodiscard]] model::Motion motion_from_bvh(const Bvh& bvh, const model::Skeleton& skeleton, double unit_m,
                                            std::vector<Warning>* warnings = nullptr);

}  // namespace rameno::io
