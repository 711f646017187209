#pragma once
/// \file
/// A full-body simulated trial (docs/PERFORMANCE.md, "Full body"): the humanoid driven by a
/// recorded motion of another skeleton (a BVH, e.g. CMU's, read with io/bvh.hpp and turned into a
/// model::Motion by io::motion_from_bvh), measured with the 39 markers of Vicon's Plug-in Gait full
/// body set (data/markersets/plug-in-gait-full-body.json) and Gaussian noise.
///
/// Retargeting. Both skeletons have every joint frame parallel to the world's at rest (H-Anim and
/// BVH alike), and the same axes (+Y up, +X the subject's left). Each humanoid joint named in the
/// mapping takes the world orientation of its source joint; a humanoid joint between two mapped
/// ones (the vertebrae between the source's few spine joints, the sacroiliac, the toes) stays at
/// rest relative to its parent, so its local rotation is the source's rotation between the two
/// mapped joints. The root follows the source root's orientation and its displacement from the
/// first frame, scaled by the ratio of the humanoid's leg length to the source's (hip to ankle);
/// the humanoid starts where it stands at rest. Joint rotations are taken as they are: the truth
/// may pass a joint model's limits, as a real subject's motion may.
///
/// Markers. The Sites the humanoid lacks for the set (head, T10, back, upper arm, forearm, posterior
/// iliac spines, thigh, knee, tibia, ankle, heel, toe) are added by with_full_body_sites at the
/// places Plug-in Gait puts them, relative to the humanoid's joint centres and Sites; each marker
/// is its Site plus independent N(0, σ²) noise per coordinate (std::mt19937_64 with Box–Muller
/// written out: the same numbers on every platform for a seed).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "rameno/mocap/marker_trial.hpp"
#include "rameno/model/motion.hpp"
#include "rameno/model/skeleton.hpp"

namespace rameno::sim {

/// Pairs (humanoid joint, source joint) for the CMU motion-capture database's skeleton (the BVH
/// conversions of its ASF/AMC files: root, lowerback … head, l/r clavicle, humerus, radius, wrist,
/// femur, tibia, foot).
[[nodiscard]] const std::vector<std::pair<std::string, std::string>>& cmu_joint_map();

/// The 39 Plug-in Gait full-body markers, in the order of the set's file, and the humanoid Site
/// each one measures (with_full_body_sites adds those the humanoid lacks).
[[nodiscard]] const std::vector<std::pair<std::string, std::string>>& plug_in_gait_full_body_sites();

/// The humanoid with the Sites of plug_in_gait_full_body_sites() it lacks. Throws
/// std::invalid_argument when it lacks a joint or Site they are placed from (an H-Anim LOA 3
/// humanoid with the Sites of data/models/rameno-humanoid.x3d has them all).
[[nodiscard]] model::Skeleton with_full_body_sites(const model::Skeleton& humanoid);

struct FullBodyOptions {
  std::uint64_t seed = 1;
  double noise_sd_m = 0.001;  ///< per coordinate
  /// Humanoid joint ← source joint; a name missing on either side throws.
  std::vector<std::pair<std::string, std::string>> joint_map = cmu_joint_map();
};

struct FullBodyTrial {
  mocap::MarkerTrial markers;   ///< format "synthetic", model space, the set's marker names
  model::Motion truth;          ///< the humanoid's posture per frame (without markers)
};

/// Drives `humanoid` (with its full-body Sites: with_full_body_sites) by `source_motion` of
/// `source` (rate from the motion's times) and measures the markers. Throws std::invalid_argument
/// naming a joint of the map or a Site that is missing, or for a motion of fewer than two frames or
/// with a negative or non-finite noise.
[[nodiscard]] FullBodyTrial simulate_full_body(const model::Skeleton& humanoid, const model::Skeleton& source,
                                               const model::Motion& source_motion, const FullBodyOptions& options = {});

}  // namespace rameno::sim
