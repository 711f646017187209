#include "rameno/mocap/placement.hpp"

#include <Eigen/SVD>
#include <array>
#include <cmath>
#include <cstdint>

namespace rameno::mocap {

namespace {

// Weighted Kabsch over the points not in `skip` (bit i: point i, for the first 64 points).
std::optional<PlacementResult> kabsch(std::span<const Eigen::Vector3d> model, std::span<const Eigen::Vector3d> measured,
                                      std::span<const double> weights, std::uint64_t skip) {
  auto weight_of = [&](std::size_t i) {
    if (i < 64 && (skip >> i & 1u)) return 0.0;
    const double w = weights.empty() ? 1.0 : weights[i];
    return (w > 0.0 && measured[i].allFinite() && model[i].allFinite()) ? w : 0.0;
  };
  double wsum = 0.0;
  Eigen::Vector3d cm = Eigen::Vector3d::Zero(), cx = Eigen::Vector3d::Zero();
  int used = 0;
  for (std::size_t i = 0; i < model.size(); ++i) {
    const double w = weight_of(i);
    if (!(w > 0.0)) continue;
    wsum += w;
    cm += w * model[i];
    cx += w * measured[i];
    ++used;
  }
  if (used < 3 || wsum <= 0.0) return std::nullopt;
  cm /= wsum;
  cx /= wsum;
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < model.size(); ++i) {
    const double w = weight_of(i);
    if (!(w > 0.0)) continue;
    h += w * (model[i] - cm) * (measured[i] - cx).transpose();
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d sv = svd.singularValues();
  // Collinear (or coincident) points: the second singular value vanishes relative to the first.
  if (!(sv(1) > 1e-12 * std::max(1.0, sv(0)))) return std::nullopt;
  Eigen::Matrix3d v = svd.matrixV();
  const Eigen::Matrix3d u = svd.matrixU();
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  if ((v * u.transpose()).determinant() < 0.0) d(2, 2) = -1.0;  // never a mirror
  const Eigen::Matrix3d r = v * d * u.transpose();
  PlacementResult res;
  res.transform.rotation = Eigen::Quaterniond(r).normalized();
  res.transform.translation = cx - r * cm;
  res.points_used = used;
  double sq = 0.0;
  for (std::size_t i = 0; i < model.size(); ++i) {
    if (!(weight_of(i) > 0.0)) continue;
    const double e = (r * model[i] + res.transform.translation - measured[i]).norm();
    sq += e * e;
    res.max_residual_m = std::max(res.max_residual_m, e);
  }
  res.rms_residual_m = std::sqrt(sq / used);
  return res;
}

}  // namespace

std::optional<PlacementResult> register_rigid(std::span<const Eigen::Vector3d> model,
                                              std::span<const Eigen::Vector3d> measured,
                                              std::span<const double> weights) {
  if (model.size() != measured.size() || (!weights.empty() && weights.size() != model.size())) return std::nullopt;
  return kabsch(model, measured, weights, 0);
}

std::optional<PlacementResult> register_rigid_robust(std::span<const Eigen::Vector3d> model,
                                                     std::span<const Eigen::Vector3d> measured,
                                                     std::span<const double> weights,
                                                     const RobustPlacementOptions& options) {
  auto all = register_rigid(model, measured, weights);
  if (!all || all->points_used < 4) return all;
  const std::size_t n = std::min<std::size_t>(model.size(), 64);
  std::uint64_t skip = 0;
  std::optional<PlacementResult> current = all;
  for (int dropped = 0; dropped < options.max_dropped && current->points_used >= 4; ++dropped) {
    // Leave each point out in turn; the fit whose points agree best says which point is worst.
    std::optional<PlacementResult> best;
    std::size_t worst = n;
    for (std::size_t i = 0; i < n; ++i) {
      if (skip >> i & 1u) continue;
      auto fit = kabsch(model, measured, weights, skip | (std::uint64_t{1} << i));
      if (!fit || fit->points_used != current->points_used - 1) continue;  // i was not used anyway
      if (!best || fit->rms_residual_m < best->rms_residual_m) {
        best = fit;
        worst = i;
      }
    }
    // The worst point is an outlier only if the others put it farther than the threshold away.
    if (!best || !((best->transform.apply(model[worst]) - measured[worst]).norm() > options.outlier_threshold_m)) break;
    skip |= std::uint64_t{1} << worst;
    best->points_dropped = dropped + 1;
    current = best;
    if (!(current->max_residual_m > options.outlier_threshold_m)) return current;  // the rest agree
  }
  return all;  // no point is off, or dropping max_dropped does not make the rest agree: every point
}

std::optional<PelvisCoefficients> PelvisCoefficients::from_model(const Eigen::Vector3d& rp, const Eigen::Vector3d& lp,
                                                                 const Eigen::Vector3d& sa, const Eigen::Vector3d& root) {
  const Eigen::Vector3d v1 = lp - sa, v2 = rp - sa, v3 = v2.cross(v1);
  Eigen::Matrix3d a;
  a << v3, v2, v1;
  if (std::abs(a.determinant()) < 1e-15) return std::nullopt;
  const Eigen::Vector3d x = a.fullPivLu().solve(root - sa);
  return PelvisCoefficients{x(0), x(1), x(2)};
}

Eigen::Vector3d PelvisCoefficients::point(const Eigen::Vector3d& rp, const Eigen::Vector3d& lp, const Eigen::Vector3d& sa) const {
  const Eigen::Vector3d v1 = lp - sa, v2 = rp - sa, v3 = v2.cross(v1);
  return v3 * t + v2 * s + v1 * r + sa;
}

namespace {

// Signed angle about `axis` (0 = x, 1 = y, 2 = z) turning the projection of a onto the plane ⟂ axis
// into the projection of b, averaged over the points weighted by the projected lengths.
double plane_angle(const std::array<Eigen::Vector3d, 3>& a, const std::array<Eigen::Vector3d, 3>& b, int axis) {
  const int i = (axis + 1) % 3, j = (axis + 2) % 3;
  double s = 0.0, c = 0.0;
  for (std::size_t k = 0; k < 3; ++k) {
    const Eigen::Vector2d pa(a[k](i), a[k](j)), pb(b[k](i), b[k](j));
    // cos and sin of the angle between the projections times |pa||pb| (cosine rule with a sign).
    c += pa.dot(pb);
    s += pa.x() * pb.y() - pa.y() * pb.x();
  }
  return std::atan2(s, c);
}

}  // namespace

std::optional<PlacementResult> place_pelvis_thesis(const Eigen::Vector3d& model_rp, const Eigen::Vector3d& model_lp,
                                                   const Eigen::Vector3d& model_sa, const Eigen::Vector3d& model_root,
                                                   const Eigen::Vector3d& rp, const Eigen::Vector3d& lp,
                                                   const Eigen::Vector3d& sa, const PelvisCoefficients& c) {
  if (!rp.allFinite() || !lp.allFinite() || !sa.allFinite()) return std::nullopt;
  if ((rp - sa).cross(lp - sa).norm() < 1e-12) return std::nullopt;
  const Eigen::Vector3d xg = c.point(rp, lp, sa);
  std::array<Eigen::Vector3d, 3> m{model_rp - model_root, model_lp - model_root, model_sa - model_root};
  std::array<Eigen::Vector3d, 3> x{rp - xg, lp - xg, sa - xg};
  // Rotations about y (xz plane), then x (yz plane), then z (xy plane); after each partial
  // rotation the model points are turned by it before the next plane is looked at.
  Eigen::Quaterniond r = Eigen::Quaterniond::Identity();
  for (int axis : {1, 0, 2}) {
    const double ang = plane_angle(m, x, axis);
    const Eigen::Quaterniond step(Eigen::AngleAxisd(ang, Eigen::Vector3d::Unit(axis)));
    for (auto& p : m) p = step * p;
    r = step * r;
  }
  PlacementResult res;
  res.transform.rotation = r.normalized();
  // Rotation about the root (not the model origin between the feet): world = X_G + R (p − X_L).
  res.transform.translation = xg - res.transform.rotation * model_root;
  res.points_used = 3;
  double sq = 0.0;
  const std::array<std::pair<Eigen::Vector3d, Eigen::Vector3d>, 3> pairs{{{model_rp, rp}, {model_lp, lp}, {model_sa, sa}}};
  for (const auto& [mp, xp] : pairs) {
    const double e = (res.transform.apply(mp) - xp).norm();
    sq += e * e;
    res.max_residual_m = std::max(res.max_residual_m, e);
  }
  res.rms_residual_m = std::sqrt(sq / 3.0);
  return res;
}

}  // namespace rameno::mocap
