#pragma once
/// \file
/// Plane angles. rameno works in radians everywhere inside; degrees appear only at the edges
/// (files, CLI, reports), converted with these helpers.

#include <numbers>

namespace rameno::math {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kTwoPi = 2.0 * std::numbers::pi;
inline constexpr double kHalfPi = 0.5 * std::numbers::pi;
/// Degrees in one radian (180/π), for the conversions at the edges.
inline constexpr double kDegPerRad = 180.0 / kPi;

/// Degrees -> radians.
[[nodiscard]] constexpr double deg_to_rad(double degrees) noexcept { return degrees * (kPi / 180.0); }

/// Radians -> degrees.
[[nodiscard]] constexpr double rad_to_deg(double radians) noexcept { return radians * (180.0 / kPi); }

/// The angle congruent to `radians` modulo 2π in (−π, π]. A non-finite input is returned unchanged
/// (NaN stays NaN), so that a caller's own finiteness check still sees it.
[[nodiscard]] double wrap_angle(double radians) noexcept;

/// `radians` shifted by a multiple of 2π to lie within π of `reference` (the representative nearest
/// to it), for continuous angle curves.
[[nodiscard]] double unwrap_angle(double radians, double reference) noexcept;

}  // namespace rameno::math
