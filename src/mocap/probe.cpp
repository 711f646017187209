#include "rameno/mocap/probe.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "rameno/mocap/placement.hpp"

namespace rameno::mocap {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The seen markers of `columns` in frame f, paired with their reference points.
std::size_t gather(const MarkerTrial& t, std::size_t f, std::span<const std::size_t> columns,
                   std::span<const Eigen::Vector3d> reference, std::vector<Eigen::Vector3d>& ref_out,
                   std::vector<Eigen::Vector3d>& measured_out) {
  ref_out.clear();
  measured_out.clear();
  for (std::size_t k = 0; k < columns.size(); ++k) {
    const Eigen::Vector3d& m = t.at(f, columns[k]);
    if (!m.allFinite()) continue;
    ref_out.push_back(reference[k]);
    measured_out.push_back(m);
  }
  return ref_out.size();
}

}  // namespace

std::optional<ClusterShape> cluster_shape(const MarkerTrial& trial, std::span<const std::size_t> columns,
                                          std::span<const std::size_t> frames, std::string* why) {
  auto fail = [&](std::string m) -> std::optional<ClusterShape> {
    if (why) *why = std::move(m);
    return std::nullopt;
  };
  if (columns.size() < 3) return fail("a cluster needs three or more markers, found " + std::to_string(columns.size()));
  for (const std::size_t c : columns)
    if (c >= trial.marker_count()) return fail("cluster marker column " + std::to_string(c) + " is not in " + trial.source_path);
  ClusterShape s;
  s.columns.assign(columns.begin(), columns.end());
  s.reference.assign(columns.size(), Eigen::Vector3d::Zero());
  for (const std::size_t f : frames) {
    if (f >= trial.frame_count()) continue;
    bool all = true;
    for (const std::size_t c : columns) all = all && trial.at(f, c).allFinite();
    if (!all) continue;
    for (std::size_t k = 0; k < columns.size(); ++k) s.reference[k] += trial.at(f, columns[k]);
    ++s.frames;
  }
  if (s.frames == 0) {
    std::string names;
    for (const std::size_t c : columns) names += (names.empty() ? "" : ", ") + trial.marker_names[c];
    return fail("no frame of " + trial.source_path + " shows every marker of the cluster " + names);
  }
  for (auto& p : s.reference) p /= static_cast<double>(s.frames);
  return s;
}

std::optional<ProbedLandmark> probe_landmark(const ProbeDefinition& probe, const MarkerTrial& probing,
                                             std::span<const std::size_t> probe_columns,
                                             std::span<const std::size_t> cluster_columns, const ClusterShape& shape,
                                             std::string* why) {
  auto fail = [&](std::string m) -> std::optional<ProbedLandmark> {
    if (why) *why = std::move(m);
    return std::nullopt;
  };
  if (probe_columns.size() != probe.local.size())
    return fail("probe " + probe.name + ": " + std::to_string(probe_columns.size()) + " columns for " +
                std::to_string(probe.local.size()) + " probe markers");
  if (cluster_columns.size() != shape.reference.size())
    return fail("cluster: " + std::to_string(cluster_columns.size()) + " columns for a shape of " +
                std::to_string(shape.reference.size()) + " markers");
  std::vector<Eigen::Vector3d> ref, measured, tips;
  double probe2 = 0.0, cluster2 = 0.0;
  std::size_t probe_n = 0, cluster_n = 0, probe_frames = 0, cluster_frames = 0;
  for (std::size_t f = 0; f < probing.frame_count(); ++f)
    cluster_frames += gather(probing, f, cluster_columns, shape.reference, ref, measured) >= 3 ? 1 : 0;
  for (std::size_t f = 0; f < probing.frame_count(); ++f) {
    if (gather(probing, f, probe_columns, probe.local, ref, measured) < 3) continue;
    ++probe_frames;
    const auto p = register_rigid(ref, measured);
    if (!p) continue;
    const std::size_t pn = ref.size();
    const Eigen::Vector3d tip = p->transform.apply(probe.tip);
    if (gather(probing, f, cluster_columns, shape.reference, ref, measured) < 3) continue;
    const auto c = register_rigid(ref, measured);
    if (!c) continue;
    probe2 += p->rms_residual_m * p->rms_residual_m * static_cast<double>(pn);
    probe_n += pn;
    cluster2 += c->rms_residual_m * c->rms_residual_m * static_cast<double>(ref.size());
    cluster_n += ref.size();
    tips.push_back(c->transform.rotation.conjugate() * (tip - c->transform.translation));
  }
  if (tips.empty())
    return fail("no frame of " + probing.source_path + " shows three markers of the probe " + probe.name +
                " and three of the cluster at once (" + std::to_string(probe_frames) + " of " +
                std::to_string(probing.frame_count()) + " frames show the probe, " + std::to_string(cluster_frames) +
                " the cluster)" + (probe_frames == 0 ? ": the pointer is not in this trial" : ""));
  ProbedLandmark out;
  for (const auto& t : tips) out.in_cluster += t;
  out.in_cluster /= static_cast<double>(tips.size());
  double s2 = 0.0;
  for (const auto& t : tips) s2 += (t - out.in_cluster).squaredNorm();
  out.frames = tips.size();
  out.spread_m = std::sqrt(s2 / static_cast<double>(tips.size()));
  out.probe_rms_m = std::sqrt(probe2 / static_cast<double>(probe_n));
  out.cluster_rms_m = std::sqrt(cluster2 / static_cast<double>(cluster_n));
  return out;
}

std::size_t add_virtual_marker(MarkerTrial& trial, const std::string& name, const ClusterShape& shape,
                               const Eigen::Vector3d& in_cluster) {
  for (const auto& n : trial.marker_names)
    if (n == name) throw std::invalid_argument("add_virtual_marker: " + trial.source_path + " already has a marker \"" + name + "\"");
  const std::size_t old_m = trial.marker_count(), frames = trial.frame_count();
  std::vector<Eigen::Vector3d> pos;
  pos.reserve(frames * (old_m + 1));
  std::vector<std::uint8_t> filled;
  if (!trial.filled.empty()) filled.reserve(frames * (old_m + 1));
  std::vector<Eigen::Vector3d> ref, measured;
  std::size_t made = 0;
  for (std::size_t f = 0; f < frames; ++f) {
    for (std::size_t m = 0; m < old_m; ++m) {
      pos.push_back(trial.at(f, m));
      if (!trial.filled.empty()) filled.push_back(trial.filled[f * old_m + m]);
    }
    Eigen::Vector3d v(kNaN, kNaN, kNaN);
    if (gather(trial, f, shape.columns, shape.reference, ref, measured) >= 3)
      if (const auto c = register_rigid(ref, measured)) {
        v = c->transform.apply(in_cluster);
        ++made;
      }
    pos.push_back(v);
    if (!trial.filled.empty()) filled.push_back(0);
  }
  trial.marker_names.push_back(name);
  trial.positions = std::move(pos);
  if (!trial.filled.empty()) trial.filled = std::move(filled);
  return made;
}

}  // namespace rameno::mocap
