// The least-squares sphere fit of ik/calibrate.hpp: exact points, noisy points, degenerate input.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "rameno/ik/calibrate.hpp"

namespace rameno::ik {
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

}  // namespace
}  // namespace rameno::ik
