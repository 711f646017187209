#pragma once
/// \file
/// What `rameno info` says of a model or a marker trial: a few lines for people, or one JSON
/// object (`--json`).
///
/// Model JSON: kind "model", file, name, version, loa, joints, sites, segments, root; with the
/// tree, also tree [{name, parent (null for the root), center_m}]; with the tree or the sites,
/// site_list [{name, segment, joint, position_m, position_segment_m}]: position_m in model space
/// at rest, position_segment_m in the frame of the segment that carries the Site (its joint's
/// centre as origin, the model's axes: every H-Anim joint rotation is identity at rest), metres;
/// segment the segment the file attaches the Site to, else the one its joint moves, else null.
/// Trial JSON: kind "trial", file, format, frames, rate_hz, duration_s, first_frame, last_frame,
/// units_in_file, lab_axes, markers [{name, gap_frames, gaps, longest_gap, percent_missing}], and
/// with the outlier checks' findings "suspects" (the block of summary.json's settings.outliers).

#include <string>

#include "rameno/mocap/marker_trial.hpp"
#include "rameno/mocap/outliers.hpp"
#include "rameno/model/skeleton.hpp"

namespace rameno::report {

/// The model read from `path`: name, H-Anim version, level of articulation, counts, extent; with
/// `tree`, the joint tree with centres and Sites.
/// With `sites`, one line per Site: its name, segment, joint and position in the segment's frame
/// (`rameno info MODEL --sites`, what a marker set's "site" may name).
[[nodiscard]] std::string format_model_info(const model::Skeleton& skeleton, const std::string& path, bool tree,
                                            bool sites = false);
[[nodiscard]] std::string format_model_info_json(const model::Skeleton& skeleton, const std::string& path, bool tree,
                                                 bool sites = false);

/// The trial read from `path`: format, frames, rate, units, lab axes, each marker's gaps, and with
/// `suspects` (the outlier checks run on a copy of it) their summary and the first runs.
[[nodiscard]] std::string format_trial_info(const mocap::MarkerTrial& trial, const std::string& path,
                                            const mocap::OutlierReport* suspects = nullptr);
[[nodiscard]] std::string format_trial_info_json(const mocap::MarkerTrial& trial, const std::string& path,
                                                 const mocap::OutlierReport* suspects = nullptr);

}  // namespace rameno::report
