#pragma once
/// \file
/// The immutable H-Anim skeleton (SPEC §3, thesis §2.2.3, §7.1). Joints, segments and sites are
/// plain value structs linked by integer index; a Skeleton is built once (SkeletonBuilder, or the
/// H-Anim readers in io/hanim.hpp) and never changed by a solver.
///
/// Frames and units: every position is in model space at the rest pose (H-Anim: +Y up, faces +Z,
/// +X the humanoid's left; metres). As in H-Anim, a joint's `center` is given in model coordinates
/// and every joint rotation is identity at rest.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace rameno::model {

/// Strong index types: a joint index is never confused with a site index.
struct JointId {
  std::int32_t value = -1;
  constexpr bool operator==(const JointId&) const = default;
  constexpr auto operator<=>(const JointId&) const = default;
};
struct SiteId {
  std::int32_t value = -1;
  constexpr bool operator==(const SiteId&) const = default;
};
struct SegmentId {
  std::int32_t value = -1;
  constexpr bool operator==(const SegmentId&) const = default;
};

struct Joint {
  std::string name;                     ///< as written in the file (H-Anim 1.1 or ISO 19774 name)
  std::optional<JointId> parent;        ///< none for the root
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< model space, rest pose, metres
  /// H-Anim llimit/ulimit (radians, per local axis x, y, z); empty when the file gives none.
  std::vector<double> llimit, ulimit;
  /// H-Anim limitOrientation: orientation of the frame in which the limits apply.
  Eigen::Quaterniond limit_orientation = Eigen::Quaterniond::Identity();
  /// H-Anim stiffness per local axis, in H-Anim's meaning (0 = free, 1 = rigid). rameno's own
  /// dynamic stiffness (anatomy/) has the opposite meaning: s = 1 - h (SPEC §8).
  std::array<double, 3> stiffness{0.0, 0.0, 0.0};
  std::vector<JointId> children;
  bool operator==(const Joint&) const = default;
};

struct Segment {
  std::string name;
  JointId joint;                         ///< the joint that moves it
  double mass = 0.0;                     ///< kg, 0 when unknown
  Eigen::Vector3d center_of_mass = Eigen::Vector3d::Zero();  ///< model space, rest pose
  bool operator==(const Segment&) const = default;
};

struct Site {
  std::string name;
  JointId joint;                         ///< the joint whose motion carries it
  std::optional<SegmentId> segment;      ///< the segment it is attached to, when the file says
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< model space, rest pose, metres
  bool operator==(const Site&) const = default;
};

/// Humanoid-level information (H-Anim Humanoid node).
struct HumanoidInfo {
  std::string name;
  std::string version;                   ///< "1.1", "2.0"…
  int loa = -1;                          ///< Level of Articulation, -1 when unknown
  std::map<std::string, std::string> info;  ///< Humanoid `info` entries, "key=value"
  /// Humanoid-level placement (translation, rotation) found in the file, applied in the rest pose.
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  bool operator==(const HumanoidInfo&) const = default;
};

class SkeletonBuilder;

/// Immutable skeleton. Joints are stored in depth-first pre-order (children in file order): a
/// parent's index is always smaller than its children's, so forward kinematics is one pass, and
/// the subtree of joint j is the index range [j, subtree_end(j)).
class Skeleton {
 public:
  Skeleton() = default;

  [[nodiscard]] const HumanoidInfo& info() const { return info_; }
  [[nodiscard]] const std::vector<Joint>& joints() const { return joints_; }
  [[nodiscard]] const std::vector<Segment>& segments() const { return segments_; }
  [[nodiscard]] const std::vector<Site>& sites() const { return sites_; }
  [[nodiscard]] std::size_t joint_count() const { return joints_.size(); }
  [[nodiscard]] std::size_t site_count() const { return sites_.size(); }

  [[nodiscard]] const Joint& joint(JointId j) const { return joints_.at(static_cast<std::size_t>(j.value)); }
  [[nodiscard]] const Site& site(SiteId s) const { return sites_.at(static_cast<std::size_t>(s.value)); }
  [[nodiscard]] const Segment& segment(SegmentId s) const { return segments_.at(static_cast<std::size_t>(s.value)); }
  [[nodiscard]] JointId root() const { return JointId{0}; }

  /// Lookup by name; H-Anim 1.1 and ISO 19774 names are both accepted (model/names.hpp).
  [[nodiscard]] std::optional<JointId> find_joint(std::string_view name) const;
  [[nodiscard]] std::optional<SiteId> find_site(std::string_view name) const;
  [[nodiscard]] std::optional<SegmentId> find_segment(std::string_view name) const;
  /// As find_joint, but throws std::out_of_range naming the joint (a programming error / bad API use).
  [[nodiscard]] JointId joint_id(std::string_view name) const;
  [[nodiscard]] SiteId site_id(std::string_view name) const;

  /// True when `ancestor` is `j` or lies on the path from `j` to the root.
  [[nodiscard]] bool is_ancestor(JointId ancestor, JointId j) const;
  /// Joints from `from` (inclusive) up to, not including, `stop_at`; stop_at none = to the root.
  [[nodiscard]] std::vector<JointId> path_to_root(JointId from, std::optional<JointId> stop_at = {}) const;
  /// One past the last joint of j's subtree (pre-order range).
  [[nodiscard]] JointId subtree_end(JointId j) const { return JointId{subtree_end_.at(static_cast<std::size_t>(j.value))}; }
  /// Sites carried by joint j.
  [[nodiscard]] std::vector<SiteId> sites_of(JointId j) const;

  bool operator==(const Skeleton& o) const {
    return info_ == o.info_ && joints_ == o.joints_ && segments_ == o.segments_ && sites_ == o.sites_;
  }

 private:
  friend class SkeletonBuilder;
  HumanoidInfo info_;
  std::vector<Joint> joints_;
  std::vector<Segment> segments_;
  std::vector<Site> sites_;
  std::vector<std::int32_t> subtree_end_;
  std::unordered_map<std::string, std::int32_t> joint_index_, site_index_, segment_index_;
};

/// Builds a Skeleton; used by the readers and by tests. Joints may be added in any order as long as
/// every parent is added before its child; build() validates names and the tree.
class SkeletonBuilder {
 public:
  SkeletonBuilder& info(HumanoidInfo info);
  /// Adds a joint; parent empty for the root (exactly one root). Returns its id.
  JointId add_joint(Joint joint, std::optional<std::string_view> parent_name = std::nullopt);
  SegmentId add_segment(Segment segment, std::string_view joint_name);
  SiteId add_site(Site site, std::string_view joint_name);

  /// Validates (unique names, one root, finite numbers) and returns the skeleton, or throws
  /// std::invalid_argument with a message naming the offending element.
  [[nodiscard]] Skeleton build() &&;

 private:
  Skeleton s_;
};

}  // namespace rameno::model
