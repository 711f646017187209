#pragma once
/// \file
/// Placement of the humanoid in the scene (thesis §7.3.2, SPEC §5): the rigid transform that maps
/// model-space points (rest pose) onto their measured positions. world = rotation * model + translation.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <span>

namespace rameno::mocap {

struct RigidTransform {
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();   ///< metres
  [[nodiscard]] Eigen::Vector3d apply(const Eigen::Vector3d& p) const { return rotation * p + translation; }
};

struct PlacementResult {
  RigidTransform transform;
  double rms_residual_m = 0.0;  ///< RMS distance of the transformed model points from the measured ones
  double max_residual_m = 0.0;
  int points_used = 0;
  int points_dropped = 0;       ///< register_rigid_robust: points left out as outliers
};

/// Weighted least-squares rigid registration (Kabsch / Horn): minimises Σ w_i |R m_i + t − x_i|².
/// Points whose measurement is not finite are left out. Needs three non-collinear points (two give
/// the rotation about their line arbitrarily: then nullopt). Never mirrors (det R = +1).
/// `model` and `measured` must have the same size; `weights` empty means all 1.
std::optional<PlacementResult> register_rigid(std::span<const Eigen::Vector3d> model,
                                              std::span<const Eigen::Vector3d> measured,
                                              std::span<const double> weights = {});

struct RobustPlacementOptions {
  /// A point farther than this from where the fit puts it is an outlier, metres. Skin markers of
  /// the pelvis and thorax move 1–2 cm against each other (soft-tissue artefact); a ghost or a
  /// swapped label moves one by far more.
  double outlier_threshold_m = 0.03;
  /// Most points dropped; at least three always remain, and a point is dropped only from four or
  /// more.
  int max_dropped = 2;
};

/// register_rigid made robust to a bad point ("drop the worst"). With four or more points, each is
/// left out in turn; the point whose leaving out gives the smallest RMS is the worst, and it is
/// dropped when the fit of the others puts it more than outlier_threshold_m from where it was
/// measured; again, up to max_dropped, until the remaining points all lie within the threshold of
/// their fit. Otherwise — no point that far off, fewer than four points, or the rest still not
/// agreeing — it is exactly register_rigid's fit of all points (points_dropped 0), bit for bit.
/// Only the first 64 points can be dropped. Allocates nothing.
std::optional<PlacementResult> register_rigid_robust(std::span<const Eigen::Vector3d> model,
                                                     std::span<const Eigen::Vector3d> measured,
                                                     std::span<const double> weights = {},
                                                     const RobustPlacementOptions& options = {});

/// The thesis's pelvis-triangle coefficients (eq. 7.1): X = V3·t + V2·s + V1·r + SA with
/// V1 = LP − SA, V2 = RP − SA, V3 = V2 × V1. The thesis's model gave t = 0.4299, s = r = 0.2368.
struct PelvisCoefficients {
  double t = 0.4299, s = 0.2368, r = 0.2368;
  /// Solves eq. 7.1 for t, s, r from the model's own points (what the thesis did for its model);
  /// nullopt when the triangle is degenerate.
  static std::optional<PelvisCoefficients> from_model(const Eigen::Vector3d& rp, const Eigen::Vector3d& lp,
                                                      const Eigen::Vector3d& sa, const Eigen::Vector3d& root);
  [[nodiscard]] Eigen::Vector3d point(const Eigen::Vector3d& rp, const Eigen::Vector3d& lp, const Eigen::Vector3d& sa) const;
};

/// The thesis's placement (§7.3.2): translation from eq. 7.1, rotation from the projections of the
/// three points, centred at the root, onto the xz, yz and xy planes (rotations about y, x and z,
/// found in that order, each from the signed angles between the projected model and measured
/// vectors — the cosine rule with its sign). Valid only for a roughly upright pelvis, as the thesis
/// says; kept for reproduction. Points: model rest pose and measured, in model-space axes.
std::optional<PlacementResult> place_pelvis_thesis(const Eigen::Vector3d& model_rp, const Eigen::Vector3d& model_lp,
                                                   const Eigen::Vector3d& model_sa, const Eigen::Vector3d& model_root,
                                                   const Eigen::Vector3d& rp, const Eigen::Vector3d& lp,
                                                   const Eigen::Vector3d& sa, const PelvisCoefficients& c);

}  // namespace rameno::mocap
