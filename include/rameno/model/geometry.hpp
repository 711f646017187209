#pragma once
/// \file
/// The editable geometry of a skeleton (SPEC §3 "subject model", thesis §7.1): what calibration and
/// the simulator's subjects change — joint centres and DOF axes, Sites, segment masses — while the
/// hierarchy, the names and the limits stay those of the base model. A Skeleton itself never
/// changes (skeleton.hpp); a new one is built from the edited geometry.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "rameno/model/skeleton.hpp"

namespace rameno::model {

/// The geometry of one skeleton, each vector indexed as that skeleton's joints, sites or segments
/// (model space at rest, metres, kg).
struct SkeletonGeometry {
  std::vector<Eigen::Vector3d> centers;                  ///< per joint: Joint::center
  std::vector<Eigen::Quaterniond> limit_orientations;    ///< per joint: Joint::limit_orientation
  std::vector<Eigen::Vector3d> site_positions;           ///< per site: Site::position
  std::vector<Eigen::Vector3d> centers_of_mass;          ///< per segment: Segment::center_of_mass
  std::vector<double> masses;                            ///< per segment: Segment::mass
  /// Sites the skeleton lacks, appended after its own; their `joint` is an id of that skeleton.
  std::vector<Site> extra_sites;
};

/// The geometry `skeleton` has (no extra sites).
[[nodiscard]] SkeletonGeometry geometry_of(const Skeleton& skeleton);

/// `base` with the geometry `geometry` and the Humanoid information `info`: the same joints (names,
/// hierarchy, limits, stiffness), segments and sites in the same order, with their centres,
/// limitOrientations, positions, centres of mass and masses taken from `geometry`, then its extra
/// sites. Throws std::invalid_argument when `geometry` does not fit `base` (a vector of the wrong
/// size, an extra site's joint out of range) or the result is invalid (SkeletonBuilder::build).
[[nodiscard]] Skeleton with_geometry(const Skeleton& base, const SkeletonGeometry& geometry, HumanoidInfo info);

}  // namespace rameno::model
