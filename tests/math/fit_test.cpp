// The least-squares sphere and axis fits of math/fit.hpp: exact points, noisy points, degenerate input.
#include "rameno/math/fit.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

namespace rameno::math {
namespace {

// Points on a sphere about c with radius r, at directions spanning a cap of `half_angle` about
// `axis` (a functional trial sees only part of the sphere).
std::vector<Eigen::Vector3d> cap(const Eigen::Vector3d& c, double r, double half_angle, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < n; ++i) {
    const double polar = half_angle * std::sqrt(u(rng)), az = 2.0 * M_PI * u(rng);
    const Eigen::Vector3d d(std::sin(polar) * std::cos(az), -std::cos(polar), std::sin(polar) * std::sin(az));
    out.push_back(c + r * d);
  }
  return out;
}

TEST(SphereFit, ExactPointsGiveTheCentreAndRadius) {
  const Eigen::Vector3d c(-0.18, 1.43, -0.1);
  const auto pts = cap(c, 0.27, 1.0, 50, 1);
  std::string why;
  const auto fit = fit_sphere(std::span<const Eigen::Vector3d>(pts), &why);
  ASSERT_TRUE(fit) << why;
  EXPECT_LT((fit->center - c).norm(), 1e-9);
  EXPECT_NEAR(fit->radii[0], 0.27, 1e-9);
  EXPECT_LT(fit->rms_m, 1e-9);
  EXPECT_EQ(fit->points, 50u);
}

TEST(SphereFit, SeveralMarkersShareOneCentre) {
  const Eigen::Vector3d c(0.1, -0.2, 0.3);
  std::vector<std::vector<Eigen::Vector3d>> groups{cap(c, 0.12, 0.8, 40, 2), cap(c, 0.27, 0.8, 40, 3), cap(c, 0.26, 0.8, 40, 4)};
  const auto fit = fit_sphere(groups);
  ASSERT_TRUE(fit);
  EXPECT_LT((fit->center - c).norm(), 1e-9);
  ASSERT_EQ(fit->radii.size(), 3u);
  EXPECT_NEAR(fit->radii[0], 0.12, 1e-9);
  EXPECT_NEAR(fit->radii[1], 0.27, 1e-9);
  EXPECT_NEAR(fit->radii[2], 0.26, 1e-9);
}

TEST(SphereFit, NoisyPointsOnACapStayWithinAFewMillimetres) {
  // 1 mm Gaussian noise on 3 × 300 points over a ±60° cap: the geometric fit's centre error is of
  // the order of noise / sqrt(n) amplified by the cap's conditioning — well under 3 mm — and its
  // residual RMS estimates the noise (the radial part of 1 mm per axis: about 1 mm).
  const Eigen::Vector3d c(-0.18, 1.43, -0.1);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.001);
  std::vector<std::vector<Eigen::Vector3d>> groups{cap(c, 0.12, 1.05, 300, 5), cap(c, 0.27, 1.05, 300, 6),
                                                   cap(c, 0.27, 1.05, 300, 8)};
  for (auto& g : groups)
    for (auto& p : g)
      for (int k = 0; k < 3; ++k) p[k] += noise(rng);
  const auto fit = fit_sphere(groups);
  ASSERT_TRUE(fit);
  EXPECT_LT((fit->center - c).norm(), 0.003);
  EXPECT_NEAR(fit->rms_m, 0.001, 0.0002);
  EXPECT_GE(fit->iterations, 1);
}

TEST(SphereFit, DegenerateInputIsRefusedWithAReason) {
  std::string why;
  // Too few points.
  std::vector<Eigen::Vector3d> few{{0, 0, 1}, {0, 1, 0}, {1, 0, 0}};
  EXPECT_FALSE(fit_sphere(std::span<const Eigen::Vector3d>(few), &why));
  EXPECT_NE(why.find("need at least"), std::string::npos) << why;
  // Points on a line: no centre.
  std::vector<Eigen::Vector3d> line;
  for (int i = 0; i < 20; ++i) line.emplace_back(0.01 * i, 0.0, 0.0);
  why.clear();
  EXPECT_FALSE(fit_sphere(std::span<const Eigen::Vector3d>(line), &why));
  EXPECT_NE(why.find("plane or a line"), std::string::npos) << why;
  // A circle (points on a plane): the centre is anywhere on the circle's axis.
  std::vector<Eigen::Vector3d> circle;
  for (int i = 0; i < 30; ++i) circle.emplace_back(std::cos(0.2 * i), std::sin(0.2 * i), 0.0);
  why.clear();
  EXPECT_FALSE(fit_sphere(std::span<const Eigen::Vector3d>(circle), &why));
  EXPECT_FALSE(why.empty());
  // Gaps (NaN) are skipped, not fatal.
  auto pts = cap(Eigen::Vector3d(1, 2, 3), 0.2, 1.0, 30, 9);
  pts[4] = Eigen::Vector3d::Constant(std::nan(""));
  const auto fit = fit_sphere(std::span<const Eigen::Vector3d>(pts));
  ASSERT_TRUE(fit);
  EXPECT_EQ(fit->points, 29u);
  EXPECT_LT((fit->center - Eigen::Vector3d(1, 2, 3)).norm(), 1e-9);
}

// Points of markers turning about the axis (c, n) by angles in [a0, a1], in frame order, each
// marker at its own offset from the axis (radius and position along it).
std::vector<std::vector<Eigen::Vector3d>> hinge(const Eigen::Vector3d& c, const Eigen::Vector3d& n,
                                                const std::vector<Eigen::Vector3d>& offsets, double a0, double a1,
                                                int frames) {
  std::vector<std::vector<Eigen::Vector3d>> g(offsets.size());
  for (int i = 0; i < frames; ++i) {
    const double a = a0 + (a1 - a0) * (0.5 - 0.5 * std::cos(2.0 * M_PI * i / (frames - 1)));  // out and back
    for (std::size_t k = 0; k < offsets.size(); ++k) g[k].push_back(c + Eigen::AngleAxisd(a, n) * offsets[k]);
  }
  return g;
}

TEST(AxisFit, ExactArcsGiveTheAxisAndTheNearestPointOnIt) {
  const Eigen::Vector3d c(-0.18, 1.15, -0.1), n = Eigen::Vector3d(1.0, 0.1, -0.2).normalized();
  // Offsets with components along the axis: the circles lie in different, parallel planes.
  const auto g = hinge(c, n, {Eigen::Vector3d(0.0, -0.27, 0.03), Eigen::Vector3d(0.02, -0.26, -0.04)}, 0.17, 2.27, 200);
  const Eigen::Vector3d near = c + Eigen::Vector3d(0.0, 0.01, 0.02);
  std::string why;
  const auto fit = fit_axis(g, near, &why);
  ASSERT_TRUE(fit) << why;
  // Positive about the axis: the motion starts by turning positively about n.
  EXPECT_LT((fit->direction - n).norm(), 1e-9);
  // The foot of the perpendicular from `near` onto the true axis.
  const Eigen::Vector3d foot = c + n * n.dot(near - c);
  EXPECT_LT((fit->point - foot).norm(), 1e-9);
  EXPECT_NEAR(fit->swept_rad, 2.1, 1e-3);
  EXPECT_LT(fit->rms_m, 1e-9);
  // The reverse motion gives the opposite direction, the same line.
  auto rev = hinge(c, n, {Eigen::Vector3d(0.0, -0.27, 0.03)}, -0.17, -2.27, 200);
  const auto back = fit_axis(rev, near);
  ASSERT_TRUE(back);
  EXPECT_LT((back->direction + n).norm(), 1e-9);
  EXPECT_LT((back->point - foot).norm(), 1e-9);
}

TEST(AxisFit, NoisyArcsStayWithinTheNoise) {
  const Eigen::Vector3d c(0.3, 1.0, 0.0), n = Eigen::Vector3d::UnitX();
  auto g = hinge(c, n, {Eigen::Vector3d(0.01, -0.25, 0.0), Eigen::Vector3d(-0.01, -0.25, 0.05)}, 0.17, 2.27, 400);
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.001);
  for (auto& grp : g)
    for (auto& p : grp) p += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
  const auto fit = fit_axis(g, c);
  ASSERT_TRUE(fit);
  EXPECT_LT(std::acos(std::min(1.0, fit->direction.dot(n))), 0.01);  // < 0.6°
  EXPECT_LT((fit->point - c).norm(), 0.002);
  EXPECT_NEAR(fit->rms_m, 0.001, 0.0005);  // of the order of the noise's in-plane part
}

TEST(AxisFit, NoRotationIsRefused) {
  // Markers that only jitter by 1 mm about fixed positions: no flexion.
  std::mt19937 rng(8);
  std::normal_distribution<double> noise(0.0, 0.001);
  std::vector<std::vector<Eigen::Vector3d>> still(2);
  for (int i = 0; i < 300; ++i) {
    still[0].push_back(Eigen::Vector3d(0.0, -0.27, 0.03) + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
    still[1].push_back(Eigen::Vector3d(0.02, -0.26, -0.04) + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  }
  std::string why;
  EXPECT_FALSE(fit_axis(still, Eigen::Vector3d::Zero(), &why));
  EXPECT_NE(why.find("do not circle about an axis"), std::string::npos) << why;
  // A small flexion (10°) is refused too: the default needs 20° of sweep.
  const auto small = hinge(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), {Eigen::Vector3d(0.0, -0.27, 0.0)}, 0.0, 0.17, 100);
  why.clear();
  EXPECT_FALSE(fit_axis(small, Eigen::Vector3d::Zero(), &why));
  EXPECT_NE(why.find("swept 9.7 deg"), std::string::npos) << why;
  // Too few points.
  why.clear();
  EXPECT_FALSE(fit_axis({{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX()}}, Eigen::Vector3d::Zero(), &why));
  EXPECT_NE(why.find("cannot determine an axis"), std::string::npos) << why;
}

}  // namespace
}  // namespace rameno::math
