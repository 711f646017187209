#pragma once
/// \file
/// Angle-curve files for `rameno simulate curves:FILE` (docs/SIMULATOR.md): a CSV whose header
/// names the columns, one row per sample, the arm's anatomical angles in degrees
/// (sim/arm_motion.hpp):
///
///     time_s,plane_of_elevation_deg,elevation_deg,twist_deg,elbow_flexion_deg
///     0,0,0,0,10
///     3.5,0,150,-40,20
///     7,0,0,0,10
///
/// Columns (any order, any subset but time_s, which is required): time_s, plane_of_elevation_deg,
/// elevation_deg, twist_deg, elbow_flexion_deg, pronation_deg, wrist_flexion_deg,
/// wrist_deviation_deg, trunk_flexion_deg, trunk_lateral_bending_deg, trunk_axial_rotation_deg.
/// A missing column is 0 throughout. Lines starting with '#' and blank lines are skipped.
///
/// Errors (ParseError with file, line, column): an unknown or repeated column name, no time_s
/// column, a row with another number of fields, a field that is not a finite number, a negative
/// elevation, times that do not increase, no data row.

#include <string>
#include <string_view>

#include "rameno/io/result.hpp"
#include "rameno/sim/arm_motion.hpp"

namespace rameno::io {

Result<sim::MotionCurves> parse_motion_curves(std::string_view text, const std::string& file);
Result<sim::MotionCurves> read_motion_curves(const std::string& path);

}  // namespace rameno::io
