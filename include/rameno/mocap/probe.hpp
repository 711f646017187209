#pragma once
/// \file
/// Probed anatomical landmarks (docs/CALIBRATION.md, "Probed landmarks"): a calibrated pointer — a
/// rigid probe whose marker coordinates and tip are known in its own frame — touches a landmark
/// while a cluster of markers on the same segment is tracked. The tip, expressed in the cluster's
/// frame, is a point of that segment; in any later trial the cluster's pose reconstructs it as a
/// virtual marker. This is how labs that put clusters rather than skin markers on the arm obtain
/// the acromion, the epicondyles and the styloids (e.g. Cappozzo et al. 1995, Clin Biomech 10:171,
/// "calibrated anatomical system technique").

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "rameno/mocap/marker_trial.hpp"

namespace rameno::mocap {

/// A pointer's geometry: marker positions and the tip in the probe's own frame, metres.
struct ProbeDefinition {
  std::string name;
  std::vector<std::string> markers;          ///< marker names as the trials write them
  std::vector<Eigen::Vector3d> local;        ///< one per marker, probe frame
  Eigen::Vector3d tip = Eigen::Vector3d::Zero();
  std::string source_path;                   ///< for messages
};

/// A cluster's reference shape: its markers' mean positions over the frames in which all of them
/// were seen (model space of that trial). nullopt (and *why) when fewer than three markers, a
/// column is out of range, or no frame shows them all.
struct ClusterShape {
  std::vector<std::size_t> columns;          ///< trial columns of the cluster's markers
  std::vector<Eigen::Vector3d> reference;    ///< mean positions, one per column
  std::size_t frames = 0;                    ///< frames averaged
};
[[nodiscard]] std::optional<ClusterShape> cluster_shape(const MarkerTrial& trial, std::span<const std::size_t> columns,
                                                        std::span<const std::size_t> frames, std::string* why = nullptr);

/// A landmark found from a probing trial, in the cluster's reference frame (the coordinates of
/// the trial the ClusterShape came from).
struct ProbedLandmark {
  Eigen::Vector3d in_cluster = Eigen::Vector3d::Zero();
  std::size_t frames = 0;            ///< probing frames in which probe and cluster were both registered
  double spread_m = 0.0;             ///< RMS of the per-frame tip estimates about their mean (how still the probe was)
  double probe_rms_m = 0.0;          ///< RMS residual of the probe's rigid registration (how well the definition fits)
  double cluster_rms_m = 0.0;        ///< RMS residual of the cluster's rigid registration (skin or plate deformation)
};

/// The probe tip of every frame of `probing` expressed in the cluster's reference frame, averaged.
/// `cluster_columns` are the cluster's columns in `probing`, in the order of `shape.reference`;
/// `probe_columns` the probe's markers in `probing`, in the order of `probe.markers`. A frame
/// counts when three or more probe markers and three or more cluster markers are seen. nullopt
/// (and *why, naming the trial) when no frame counts.
[[nodiscard]] std::optional<ProbedLandmark> probe_landmark(const ProbeDefinition& probe, const MarkerTrial& probing,
                                                           std::span<const std::size_t> probe_columns,
                                                           std::span<const std::size_t> cluster_columns,
                                                           const ClusterShape& shape, std::string* why = nullptr);

/// Appends a marker column `name` to `trial`: in each frame the cluster's reference registered to
/// its markers (three or more seen), applied to `in_cluster`; a gap where fewer are seen. Returns
/// the number of frames reconstructed. Throws std::invalid_argument when `name` is already a
/// marker of the trial.
std::size_t add_virtual_marker(MarkerTrial& trial, const std::string& name, const ClusterShape& shape,
                               const Eigen::Vector3d& in_cluster);

}  // namespace rameno::mocap
