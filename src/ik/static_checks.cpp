#include "rameno/ik/static_checks.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <array>

namespace rameno::ik {
namespace {

double median_of(std::vector<double> v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  if (v.size() % 2 == 1) return *mid;
  return 0.5 * (*mid + *std::max_element(v.begin(), mid));
}

}  // namespace

std::vector<RejectedSample> reject_static_outliers(mocap::MarkerTrial& trial, const std::vector<std::size_t>& frames,
                                                   const std::vector<std::size_t>& columns,
                                                   const StaticRejection& o) {
  std::vector<RejectedSample> out;
  std::vector<std::size_t> seen;
  for (const std::size_t col : columns) {
    if (col >= trial.marker_count() || std::find(seen.begin(), seen.end(), col) != seen.end()) continue;
    seen.push_back(col);
    std::array<std::vector<double>, 3> xyz;
    std::vector<std::size_t> measured;
    for (const std::size_t f : frames) {
      if (f >= trial.frame_count() || trial.is_gap(f, col)) continue;
      const Eigen::Vector3d& p = trial.at(f, col);
      for (int k = 0; k < 3; ++k) xyz[static_cast<std::size_t>(k)].push_back(p[k]);
      measured.push_back(f);
    }
    if (measured.size() < 3) continue;
    // The component-wise median resists up to half of the samples being far away.
    const Eigen::Vector3d centre(median_of(xyz[0]), median_of(xyz[1]), median_of(xyz[2]));
    std::vector<double> dist;
    dist.reserve(measured.size());
    for (const std::size_t f : measured) dist.push_back((trial.at(f, col) - centre).norm());
    const double bound = std::max(o.min_distance_m, o.mad_factor * 1.4826 * median_of(dist));
    const auto beyond = static_cast<std::size_t>(std::count_if(dist.begin(), dist.end(), [&](double d) { return d > bound; }));
    if (beyond == 0 || static_cast<double>(beyond) > o.max_share * static_cast<double>(measured.size())) continue;
    for (std::size_t i = 0; i < measured.size(); ++i) {
      if (dist[i] <= bound) continue;
      out.push_back({trial.marker_names[col], trial.frame_numbers[measured[i]], dist[i]});
      trial.at(measured[i], col) = mocap::MarkerTrial::gap();
    }
  }
  return out;
}

}  // namespace rameno::ik
