#pragma once
// The animation-output options of `rameno solve` (docs/EXPORT.md), kept apart from solve.cpp so
// that the solve command stays about solving: --format, --reduce-position, --reduce-rotation,
// --smooth, --show-sites, --x3d-motion, --bvh-order, --mot-names.
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "rameno/report/export.hpp"

namespace rameno::cli {

struct ExportArgs {
  std::string formats = "csv";
  double reduce_position_m = -1.0;   ///< < 0: no reduction
  double reduce_rotation_deg = -1.0;
  double smooth_hz = 0.0;            ///< 0: no smoothing
  double smooth_max_change_deg = report::kDefaultSmoothMaxChangeDeg;
  std::string show_sites = "markers";
  std::string x3d_motion = "interpolators";
  std::string bvh_order = "zxy";
  std::string mot_names = "rameno";
};

void add_export_options(CLI::App& sub, ExportArgs& a);

/// The parsed options; throws UsageError for a bad value.
report::ExportOptions export_options(const ExportArgs& a, const std::string& title);

}  // namespace rameno::cli
