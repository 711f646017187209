#include "rameno/math/fit.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "rameno/math/angle.hpp"

namespace rameno::math {
namespace {

// ---- spheres and circles with a common centre ----------------------------------------------------

// The sphere fit (D = 3) and the axis fit's circles in the plane (D = 2) are one least-squares
// problem: groups of points about a common centre c, one radius r_k per group.
template <int D>
using Point = Eigen::Matrix<double, D, 1>;
template <int D>
using Groups = std::vector<std::vector<Point<D>>>;

// Algebraically (Kåsa's fit, one radius per group): every point q of group k gives
// 2 q·c + e_k = |q|², and r_k² = e_k + |c|². False when the points do not determine the centre (on
// a plane or a line, or a group of a single point). Every point must be finite.
template <int D>
bool algebraic_fit(const Groups<D>& q, Point<D>& c, std::vector<double>& r) {
  const std::size_t g = q.size();
  std::size_t n = 0;
  for (const auto& qk : q) n += qk.size();
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(D + g));
  Eigen::VectorXd rhs(static_cast<Eigen::Index>(n));
  Eigen::Index row = 0;
  for (std::size_t k = 0; k < g; ++k)
    for (const auto& d : q[k]) {
      a.template block<1, D>(row, 0) = 2.0 * d.transpose();
      a(row, static_cast<Eigen::Index>(D + k)) = 1.0;
      rhs[row] = d.squaredNorm();
      ++row;
    }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const auto& sv = svd.singularValues();
  if (!(sv[sv.size() - 1] > 1e-9 * sv[0])) return false;
  const Eigen::VectorXd x = svd.solve(rhs);
  c = x.template head<D>();
  r.assign(g, 0.0);
  for (std::size_t k = 0; k < g; ++k)
    r[k] = std::sqrt(std::max(x[static_cast<Eigen::Index>(D + k)] + c.squaredNorm(), 0.0));
  return true;
}

// Geometrically: Gauss-Newton on Σ (|q − c| − r_k)² from the algebraic fit; unknowns c and r_k.
// Non-finite points are skipped. Returns the number of steps taken.
template <int D>
int refine_fit(const Groups<D>& q, Point<D>& c, std::vector<double>& r) {
  const std::size_t g = q.size();
  const Eigen::Index cols = static_cast<Eigen::Index>(D + g);
  int steps = 0;
  for (int it = 0; it < 100; ++it) {
    Eigen::MatrixXd jtj = Eigen::MatrixXd::Zero(cols, cols);
    Eigen::VectorXd jtr = Eigen::VectorXd::Zero(cols);
    Eigen::VectorXd row(cols);
    for (std::size_t k = 0; k < g; ++k)
      for (const auto& p : q[k]) {
        if (!p.allFinite()) continue;
        const Point<D> d = p - c;
        const double len = d.norm();
        if (!(len > 1e-12)) continue;
        row.setZero();
        row.template head<D>() = -d / len;
        row[static_cast<Eigen::Index>(D + k)] = -1.0;
        jtj.noalias() += row * row.transpose();
        jtr.noalias() += row * (len - r[k]);
      }
    const Eigen::VectorXd step = jtj.ldlt().solve(-jtr);
    if (!step.allFinite()) break;
    c += step.template head<D>();
    for (std::size_t k = 0; k < g; ++k) r[k] += step[static_cast<Eigen::Index>(D + k)];
    steps = it + 1;
    if (step.norm() < 1e-12) break;
  }
  return steps;
}

// RMS of |q − c| − r_k over the n finite points.
template <int D>
double fit_rms(const Groups<D>& q, const Point<D>& c, const std::vector<double>& r, std::size_t n) {
  double s2 = 0.0;
  for (std::size_t k = 0; k < q.size(); ++k)
    for (const auto& p : q[k])
      if (p.allFinite()) s2 += std::pow((p - c).norm() - r[k], 2);
  return std::sqrt(s2 / static_cast<double>(n));
}

// ---- axis fit -----------------------------------------------------------------------------------

// The scatter of the trajectories about their own means (each group about its mean), the mean of
// all their points, and how many there are (finite ones only).
struct Scatter {
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  std::size_t n = 0;
};

Scatter trajectory_scatter(const std::vector<std::vector<Eigen::Vector3d>>& groups) {
  Scatter s;
  for (const auto& grp : groups) {
    Eigen::Vector3d m = Eigen::Vector3d::Zero();
    std::size_t k = 0;
    for (const auto& p : grp)
      if (p.allFinite()) {
        m += p;
        ++k;
      }
    if (k == 0) continue;
    m /= static_cast<double>(k);
    for (const auto& p : grp)
      if (p.allFinite()) s.scatter.noalias() += (p - m) * (p - m).transpose();
    s.mean += m * static_cast<double>(k);
    s.n += k;
  }
  if (s.n > 0) s.mean /= static_cast<double>(s.n);
  return s;
}

// The rotation swept by the widest circle (of two points or more): its points' angles about the
// centre, unwrapped in frame order, range over [lo, hi] from the first point's 0.
struct Sweep {
  std::size_t widest = 0;
  double lo = 0.0, hi = 0.0;
};

Sweep sweep_of(const Groups<2>& q, const Eigen::Vector2d& c, const std::vector<double>& r) {
  Sweep s;
  for (std::size_t k = 1; k < q.size(); ++k)
    if (q[k].size() >= 2 && (q[s.widest].size() < 2 || r[k] > r[s.widest])) s.widest = k;
  double angle = 0.0;
  const auto& w = q[s.widest];
  for (std::size_t i = 1; i < w.size(); ++i) {
    const Eigen::Vector2d d0 = w[i - 1] - c, d1 = w[i] - c;
    angle += std::atan2(d0.x() * d1.y() - d0.y() * d1.x(), d0.dot(d1));
    s.lo = std::min(s.lo, angle);
    s.hi = std::max(s.hi, angle);
  }
  return s;
}

// Why circles that sweep `fit.swept_rad` at `radius` with scatter `fit.rms_m` are not a rotation
// about one axis: too little rotation, or motion that is not about one fixed axis.
std::string not_an_axis(const AxisFit& fit, double radius, double arc, double min_swept_rad) {
  char buf[240];
  std::snprintf(buf, sizeof buf, "swept %.1f deg (need %.0f), an arc of %.1f mm at radius %.1f mm, circle RMS %.1f mm",
                rad_to_deg(fit.swept_rad), rad_to_deg(min_swept_rad), arc * 1e3, radius * 1e3,
                fit.rms_m * 1e3);
  const bool swept_enough = fit.swept_rad >= min_swept_rad;
  return std::string("axis fit: the markers do not circle about an axis (") + buf + "): " +
         (swept_enough ? "the segment turns, but not about one fixed axis relative to the frame segment (the "
                         "markers leave their circles: a second rotation such as forearm pronation, or markers "
                         "sliding on the skin)"
                       : "the trial does not flex the joint through a range of motion");
}

}  // namespace

std::optional<SphereFit> fit_sphere(const std::vector<std::vector<Eigen::Vector3d>>& groups, std::string* why) {
  auto fail = [&](std::string m) -> std::optional<SphereFit> {
    if (why) *why = std::move(m);
    return std::nullopt;
  };
  const std::size_t g = groups.size();
  if (g == 0) return fail("sphere fit: no group of points");
  std::size_t n = 0;
  for (const auto& grp : groups)
    for (const auto& p : grp) n += p.allFinite() ? 1 : 0;
  if (n < 4 + g) return fail("sphere fit: " + std::to_string(n) + " points cannot determine a centre and " +
                             std::to_string(g) + " radii (need at least " + std::to_string(4 + g) + ")");
  // Algebraic fit, centred for conditioning: 2 (p − m)·c' + e_k = |p − m|², c = m + c'.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& grp : groups)
    for (const auto& p : grp)
      if (p.allFinite()) mean += p;
  mean /= static_cast<double>(n);
  Groups<3> centred(g);
  for (std::size_t k = 0; k < g; ++k)
    for (const auto& p : groups[k])
      if (p.allFinite()) centred[k].push_back(p - mean);
  SphereFit fit;
  Eigen::Vector3d c;
  if (!algebraic_fit(centred, c, fit.radii))
    return fail("sphere fit: the points lie on a plane or a line (or a group has a single point): the centre is not "
                "determined; the motion must rotate the segment about more than one axis");
  fit.center = mean + c;
  fit.iterations = refine_fit(groups, fit.center, fit.radii);
  fit.points = n;
  fit.rms_m = fit_rms(groups, fit.center, fit.radii, n);
  if (!fit.center.allFinite()) return fail("sphere fit: the fit did not converge");
  return fit;
}

std::optional<SphereFit> fit_sphere(std::span<const Eigen::Vector3d> points, std::string* why) {
  return fit_sphere(Groups<3>{std::vector<Eigen::Vector3d>(points.begin(), points.end())}, why);
}

std::optional<AxisFit> fit_axis(const std::vector<std::vector<Eigen::Vector3d>>& groups, const Eigen::Vector3d& near,
                                std::string* why, double min_swept_rad) {
  auto fail = [&](std::string m) -> std::optional<AxisFit> {
    if (why) *why = std::move(m);
    return std::nullopt;
  };
  const std::size_t g = groups.size();
  if (g == 0) return fail("axis fit: no group of points");
  // Direction: the least-variance direction of the trajectories about their own means.
  const Scatter sc = trajectory_scatter(groups);
  const std::size_t n = sc.n;
  if (n < 3 + g)
    return fail("axis fit: " + std::to_string(n) + " points cannot determine an axis and " + std::to_string(g) +
                " radii (need at least " + std::to_string(3 + g) + ")");
  const Eigen::Vector3d& mean = sc.mean;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(sc.scatter);
  Eigen::Vector3d dir = eig.eigenvectors().col(0).normalized();
  Eigen::Vector3d u = eig.eigenvectors().col(2).normalized();
  Eigen::Vector3d w = dir.cross(u);
  // Circles with a common centre in the plane (u, w): 2 q·c + e_k = |q|², then Gauss-Newton.
  Groups<2> q(g);
  for (std::size_t k = 0; k < g; ++k)
    for (const auto& p : groups[k])
      if (p.allFinite()) q[k].emplace_back(u.dot(p - mean), w.dot(p - mean));
  Eigen::Vector2d c;
  std::vector<double> r;
  if (!algebraic_fit(q, c, r))
    return fail("axis fit: the points lie on a line (or a group has a single point): no rotation about an axis; the "
                "trial must flex the joint");
  refine_fit(q, c, r);
  AxisFit fit;
  fit.points = n;
  fit.radii = r;
  fit.rms_m = fit_rms(q, c, r, n);
  // The direction is turned so that the motion from the first point of the widest circle to the
  // farthest one is positive about it.
  const Sweep sweep = sweep_of(q, c, r);
  fit.swept_rad = sweep.hi - sweep.lo;
  if (-sweep.lo > sweep.hi) {
    dir = -dir;
    w = -w;
    c.y() = -c.y();
  }
  // A still segment's noise also fits some circle: the arc travelled must also stand well above
  // the scatter about the circles.
  const double radius = r[sweep.widest];
  const double arc = fit.swept_rad * radius;
  if (!(fit.swept_rad >= min_swept_rad) || !(fit.rms_m <= 0.1 * radius) || !(arc >= 20.0 * fit.rms_m))
    return fail(not_an_axis(fit, radius, arc, min_swept_rad));
  fit.direction = dir;
  const Eigen::Vector3d on_axis = mean + c.x() * u + c.y() * w;
  fit.point = on_axis + dir * dir.dot(near - on_axis);
  if (!fit.point.allFinite()) return fail("axis fit: the fit did not converge");
  return fit;
}

}  // namespace rameno::math
