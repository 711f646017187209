#pragma once
/// \file
/// Least-squares fits of a rotation centre and a rotation axis to point trajectories: what
/// functional calibration (ik/calibrate.hpp, docs/CALIBRATION.md; thesis §7.1) fits to the markers
/// of a segment expressed in the frame of the segment proximal to it. A ball joint's markers lie
/// on spheres about its centre (fit_sphere), a hinge's on circles about its axis (fit_axis); each
/// marker keeps its own radius. Pure geometry: the points, in metres, come from whatever posed
/// the proximal frame.
///
/// Both fits start algebraically (linear least squares, Kåsa's circle fit extended to one radius
/// per group) and refine geometrically (Gauss-Newton on the distances from the spheres or
/// circles), as the least-squares sphere fit of Halvorsen 2003 (J Biomech 36:999–1008). Non-finite
/// points (gaps) are skipped. A fit that the points cannot determine returns nullopt and says why.

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace rameno::math {

/// A least-squares sphere fit with one centre and one radius per group of points.
struct SphereFit {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  std::vector<double> radii;   ///< one per group
  double rms_m = 0.0;          ///< RMS of |p − c| − r over every point
  std::size_t points = 0;
  int iterations = 0;          ///< Gauss-Newton steps of the geometric refinement
};

/// Fits spheres with a common centre to groups of points (each group: one marker's positions),
/// first algebraically (linear least squares in c and r_k² − |c|²: 2 p·c + e_k = p·p), then
/// geometrically (Gauss-Newton on Σ (|p − c| − r_k)², started from the algebraic fit). Non-finite
/// points are skipped. nullopt (and *why) when the points cannot determine a centre: fewer than
/// 4 + groups usable points, or all on a plane or a line.
[[nodiscard]] std::optional<SphereFit> fit_sphere(const std::vector<std::vector<Eigen::Vector3d>>& groups,
                                                  std::string* why = nullptr);
/// One group.
[[nodiscard]] std::optional<SphereFit> fit_sphere(std::span<const Eigen::Vector3d> points, std::string* why = nullptr);

/// A least-squares fit of a fixed rotation axis to groups of points (each group: one marker's
/// positions, in frame order, in the proximal segment's frame): a point and a unit direction.
struct AxisFit {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();      ///< the axis point nearest to `near` (fit_axis)
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX(); ///< unit; the motion turns positively about it
  std::vector<double> radii;   ///< one per group: the radius of its circle
  double rms_m = 0.0;          ///< RMS of the points' distances from their circles
  double swept_rad = 0.0;      ///< the angle the widest-circling group swept about the axis
  std::size_t points = 0;
};

/// Fits circles about one axis to groups of points: the axis direction is the direction in which
/// the trajectories vary least (the smallest eigenvector of the sum of the groups' scatter
/// matrices about their own means, i.e. the common normal of the circles' planes); the axis point
/// is the common centre of the circles (one radius per group) fitted in the plane perpendicular to
/// it, algebraically then by Gauss-Newton on Σ (|q − c| − r_k)². The returned point is the axis
/// point nearest to `near`. Non-finite points are skipped. nullopt (and *why) when the points do
/// not determine an axis: too few points, or no rotation (the widest circle swept less than
/// `min_swept_rad`, its arc is shorter than 20 times the RMS scatter about the circles, or that
/// scatter exceeds a tenth of its radius).
[[nodiscard]] std::optional<AxisFit> fit_axis(const std::vector<std::vector<Eigen::Vector3d>>& groups,
                                              const Eigen::Vector3d& near, std::string* why = nullptr,
                                              double min_swept_rad = 0.35);

}  // namespace rameno::math
