#include "rameno/sim/ground_truth.hpp"

#include <algorithm>

namespace rameno::sim {

std::string_view truth_point_name(TruthPoint p) {
  switch (p) {
    case TruthPoint::trigonum_spinae: return "TS";
    case TruthPoint::angulus_inferior: return "AI";
    case TruthPoint::angulus_acromialis: return "AA";
    case TruthPoint::glenohumeral: return "GH";
    case TruthPoint::acromioclavicular: return "AC";
    case TruthPoint::sternoclavicular: return "SC";
  }
  return "?";
}

namespace {
bool same(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) { return a.coeffs() == b.coeffs(); }
bool same(const anatomy::HumerothoracicAngles& a, const anatomy::HumerothoracicAngles& b) {
  return a.plane_of_elevation == b.plane_of_elevation && a.elevation == b.elevation && a.axial_rotation == b.axial_rotation;
}
bool same(const anatomy::GirdleAngles& a, const anatomy::GirdleAngles& b) {
  return a.clavicle.retraction == b.clavicle.retraction && a.clavicle.elevation == b.clavicle.elevation &&
         a.clavicle.posterior_rotation == b.clavicle.posterior_rotation &&
         a.scapula.internal_rotation == b.scapula.internal_rotation &&
         a.scapula.upward_rotation == b.scapula.upward_rotation && a.scapula.posterior_tilt == b.scapula.posterior_tilt;
}
}  // namespace

bool TruthFrame::operator==(const TruthFrame& o) const {
  if (root_translation != o.root_translation || !same(root_rotation, o.root_rotation) ||
      !same(humerothoracic, o.humerothoracic) || !same(humerothoracic_rotation, o.humerothoracic_rotation) ||
      !same(girdle, o.girdle) || points != o.points)
    return false;
  for (std::size_t j = 0; j < joint_rotations.size(); ++j)
    if (!same(joint_rotations[j], o.joint_rotations[j])) return false;
  return true;
}

std::optional<std::size_t> GroundTruth::find_frame(std::int64_t frame_number) const {
  // Frame numbers increase (the reader checks it): binary search.
  const auto it = std::lower_bound(frame_numbers.begin(), frame_numbers.end(), frame_number);
  if (it == frame_numbers.end() || *it != frame_number) return std::nullopt;
  return static_cast<std::size_t>(it - frame_numbers.begin());
}

std::optional<std::string> GroundTruth::inconsistency() const {
  const std::size_t n = frames.size();
  if (frame_numbers.size() != n) return "frame numbers and frames differ in count";
  if (times.size() != n) return "times and frames differ in count";
  if (dof_angles.size() != n * dof_labels.size()) return "DOF angles are not frames x DOF labels";
  if (!std::is_sorted(frame_numbers.begin(), frame_numbers.end()) ||
      std::adjacent_find(frame_numbers.begin(), frame_numbers.end()) != frame_numbers.end())
    return "frame numbers do not increase";
  return std::nullopt;
}

bool GroundTruth::operator==(const GroundTruth& o) const {
  return rate_hz == o.rate_hz && frame_numbers == o.frame_numbers && times == o.times && lab_axes == o.lab_axes &&
         metadata == o.metadata && dof_labels == o.dof_labels && dof_angles == o.dof_angles && frames == o.frames;
}

}  // namespace rameno::sim
