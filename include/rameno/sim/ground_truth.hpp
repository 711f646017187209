#pragma once
/// \file
/// The known truth of a synthetic trial (sim/simulate.hpp, file format io/truth.hpp): per frame
/// the subject's placement, its humerothoracic and shoulder-girdle angles (ISB), the rotations of
/// the three shoulder joints, the true positions of the scapular landmarks and joint centres, and
/// every moving DOF angle in the DOF model's own terms.
///
/// Frames and units as in MarkerTrial: positions in metres in model space (the trial's lab axes
/// mapped by `lab_axes`); angles in radians. Joint rotations are in their parent's frame (model
/// axes at rest), so they compare with any model whose rest pose is anatomically aligned; the
/// humerothoracic rotation is between the subject's ISB thorax and humerus frames.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rameno/anatomy/rhythm.hpp"
#include "rameno/mocap/lab_axes.hpp"

namespace rameno::sim {

/// The landmarks and centres whose true positions are recorded (right side).
enum class TruthPoint : std::uint8_t {
  trigonum_spinae,   ///< TS (Site r_trigonum_spinae)
  angulus_inferior,  ///< AI (r_angulus_inferior)
  angulus_acromialis,///< AA (r_angulus_acromialis)
  glenohumeral,      ///< GH centre (joint r_shoulder)
  acromioclavicular, ///< AC centre (joint r_acromioclavicular)
  sternoclavicular,  ///< SC centre (joint r_sternoclavicular)
};
inline constexpr std::size_t kTruthPointCount = 6;
/// "TS", "AI", "AA", "GH", "AC", "SC" (the column prefixes of the truth file).
[[nodiscard]] std::string_view truth_point_name(TruthPoint p);

/// The three joints whose rotations are recorded, in this order.
inline constexpr std::array<std::string_view, 3> kTruthJoints{"r_sternoclavicular", "r_acromioclavicular", "r_shoulder"};

struct TruthFrame {
  Eigen::Vector3d root_translation = Eigen::Vector3d::Zero();          ///< model space, metres
  Eigen::Quaterniond root_rotation = Eigen::Quaterniond::Identity();  ///< model -> world (model space)
  anatomy::HumerothoracicAngles humerothoracic;
  /// The humerus's ISB frame relative to the thorax's ISB frame (columns: humerus axes in thorax axes).
  Eigen::Quaterniond humerothoracic_rotation = Eigen::Quaterniond::Identity();
  anatomy::GirdleAngles girdle;
  /// Rotations of kTruthJoints (SC, AC, GH), each in its parent's frame.
  std::array<Eigen::Quaterniond, 3> joint_rotations{Eigen::Quaterniond::Identity(), Eigen::Quaterniond::Identity(),
                                                    Eigen::Quaterniond::Identity()};
  /// World positions (model space, metres) indexed by TruthPoint.
  std::array<Eigen::Vector3d, kTruthPointCount> points{};

  [[nodiscard]] const Eigen::Vector3d& point(TruthPoint p) const { return points[static_cast<std::size_t>(p)]; }
  bool operator==(const TruthFrame&) const;
};

struct GroundTruth {
  double rate_hz = 0.0;
  std::vector<std::int64_t> frame_numbers;   ///< as in the marker trial
  std::vector<double> times;                 ///< seconds
  mocap::LabAxes lab_axes;                   ///< axes of the files (the trial's)
  /// Provenance, written into the file header: motion, seed, height_m, noise_mm, sta, rhythm, …
  std::map<std::string, std::string> metadata;
  /// DOF labels as `rameno solve` writes them in angles.csv ("r_shoulder.x"): every DOF the
  /// simulation moves; every other DOF of the model is 0 throughout.
  std::vector<std::string> dof_labels;
  std::vector<double> dof_angles;            ///< frames × dof_labels, radians
  std::vector<TruthFrame> frames;

  [[nodiscard]] std::size_t frame_count() const { return frames.size(); }
  [[nodiscard]] double dof_angle(std::size_t frame, std::size_t dof) const { return dof_angles[frame * dof_labels.size() + dof]; }
  /// Index of the frame with this frame number.
  [[nodiscard]] std::optional<std::size_t> find_frame(std::int64_t frame_number) const;
  /// Why the sizes disagree (frames, times, angles), or nullopt when consistent.
  [[nodiscard]] std::optional<std::string> inconsistency() const;
  bool operator==(const GroundTruth&) const;
};

}  // namespace rameno::sim
