#pragma once
/// \file
/// A synthetic subject for simulated trials (docs/SIMULATOR.md, SPEC §3 "subject model", thesis
/// §7.1.1): a base humanoid scaled to a stature, with its shoulder and arm proportions and joint
/// centres perturbed within anatomical variation, deterministically from a seed. Solving a trial
/// with this subject is the thesis's matched model; solving it with the base humanoid is a
/// mismatched one, as with a real subject.
///
/// What changes (both sides, each drawn independently, Gaussian truncated at ±truncation_sd):
///  1. Everything scales uniformly about the model origin (the floor between the feet) by
///     height / base stature; segment masses by its cube.
///  2. Clavicle, upper arm and forearm lengths: each segment is stretched along its axis (SC → AC,
///     GH → elbow, elbow → wrist) by a factor 1 + N(0, length_sd); the points it carries stretch
///     with it and everything distal shifts.
///  3. The SC, AC and GH rotation centres move relative to their bones by N(0, sd) per axis (the
///     landmarks on the bones stay): where a joint centre lies is what a model most often gets
///     wrong (the thesis re-estimated all three, §7.1). The Site `<side>_glenohumeral_site`, which
///     marks the GH centre, moves with it.
/// The result depends only on the base model and these options (never on a motion), so several
/// motions of one subject can be simulated separately.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>

#include "rameno/model/skeleton.hpp"

namespace rameno::sim {

struct SubjectOptions {
  double height_m = 1.75;          ///< stature of the subject, metres
  std::uint64_t seed = 1;
  bool perturb = true;             ///< false: only the scaling
  double length_sd = 0.03;         ///< relative SD of the clavicle, upper-arm and forearm lengths
  double sc_sd_m = 0.003;          ///< per-axis SD of the SC centre, metres
  double ac_sd_m = 0.003;          ///< per-axis SD of the AC centre
  double gh_sd_m = 0.005;          ///< per-axis SD of the GH centre (its estimation error in practice)
  double truncation_sd = 2.0;      ///< draws beyond this many SDs are redrawn
};

/// What was drawn, per side (index 0 = right, 1 = left).
struct SubjectReport {
  double scale = 1.0;
  std::array<double, 2> clavicle_factor{1.0, 1.0}, upper_arm_factor{1.0, 1.0}, forearm_factor{1.0, 1.0};
  std::array<Eigen::Vector3d, 2> sc_shift{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::array<Eigen::Vector3d, 2> ac_shift{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::array<Eigen::Vector3d, 2> gh_shift{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
};

/// The stature of a model: its Humanoid `info` entry `height=…` (metres) when present and positive,
/// else the height of the Site skull_tip, else the highest joint centre or site.
[[nodiscard]] double skeleton_stature(const model::Skeleton& skeleton);

/// The subject built from `base`. Joints a side lacks are left alone. The Humanoid's name becomes
/// "rameno_subject_<seed>", its info `height` the new stature, `weight` (when given) scales with
/// the masses, and `description` says how the subject was made. Throws std::invalid_argument for a
/// height that is not positive or SDs that are negative.
[[nodiscard]] model::Skeleton make_subject(const model::Skeleton& base, const SubjectOptions& options,
                                           SubjectReport* report = nullptr);

}  // namespace rameno::sim
