#pragma once
/// \file
/// motion.json: everything the web viewer (viewer/, `rameno view`) shows of a solve, in one file.
///
/// Layout (format "rameno-motion", version 1; world = the trial's lab in model axes, +Y up,
/// metres; quaternions as [w, x, y, z]; flat arrays are frame-major):
///   title, source, rate_hz, smoothing_hz (null when not smoothed), frames (numbers), times (s),
///   skeleton: joints [{name, parent (index or -1), center}], sites [{name, joint, position,
///             kind: "marker" | "scapula" | "site"}] (rest pose, model space),
///   root: translation (frames × 3: the root joint's centre in the world), rotation (frames × 4:
///         the root joint's orientation, placement included),
///   rotations: {joints: [indices], values: frames × joints × 4} for every other joint that moves,
///   markers: {names, sites (index of the bound Site or -1), positions: frames × markers × 3 with
///             null for a gap} — the measured markers,
///   errors: {rms_mm, max_mm (per frame), per_marker_mm: frames × markers, null where missing},
///   iterations, converged (per frame), angles: {labels, degrees: one curve per DOF},
///   quality: angles.csv's per-frame quality flags (report::angle_quality: "ok", "filled",
///            "not_converged+jump", …),
///   isb: {labels, degrees: one curve per column of angles-isb.csv (report::isb_angle_table, the
///        same computation), null where a frame has no value} — absent when the model lacks the
///        ISB landmarks,
///   untracked: {names, sites (the model Site of the same name, prefix stripped, or -1),
///               positions: frames × untracked × 3, null for a gap} — the trial's markers the
///               solve did not use,
///   summary: {trial, solver, protocol, model, marker_set (as the solve was told them; empty when
///            unknown), frames, converged, failed, marker_rms_mm, marker_max_mm, worst_marker,
///            worst_marker_rms_mm, filled_frames} (report::solve_stats).
/// Numbers are rounded to 1e-6 (µm, µrad) to keep the file small.

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "rameno/report/solve_report.hpp"
#include "rameno/model/motion.hpp"

namespace rameno::report {

/// What the viewer's summary header names: the solve's settings as the user gave them
/// (report::SolveSettings), filled in by the pipeline; empty fields are shown as unknown.
struct MotionJsonSettings {
  std::string solver, protocol, model, marker_set;
  /// The jump threshold of angles.csv's quality flags (`--max-angular-velocity`), so that
  /// motion.json's flags are angles.csv's.
  double max_angular_velocity_deg_s = kDefaultMaxAngularVelocityDegS;
};

struct MotionJsonOptions {
  std::string title;
  MotionJsonSettings settings;
  std::optional<double> smoothing_hz;   ///< the cut-off the motion was smoothed with, if it was
  std::vector<std::string> scapula;     ///< Site names shown as the scapula (io::scapula_sites)
};

/// The text of motion.json. `motion` is the solve's (possibly smoothed) motion with its markers
/// (report::motion_from_solve); `q` the DOF angles of the same frames (frames × DOFs, radians)
/// whose curves are plotted. Throws std::invalid_argument for sizes that do not match the record.
[[nodiscard]] std::string format_motion_json(const SolveRecord& record, const model::Motion& motion,
                                         std::span<const double> q, const MotionJsonOptions& options = {});

}  // namespace rameno::report
