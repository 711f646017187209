#pragma once
// Cleaning marker data before it is solved or converted (docs/LABFILES.md): the options --fill,
// --max-gap, --lowpass (and, for `rameno convert`, --rigid-group), shared by `rameno solve` and
// `rameno convert` so that both clean a trial the same way. Gaps are filled first (mocap/gaps),
// then every marker is low-pass filtered per continuous segment (mocap/filter): a filled gap joins
// the segments on both sides, a gap left open splits them.
#include <CLI/CLI.hpp>
#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "rameno/io/marker_set.hpp"
#include "rameno/mocap/filter.hpp"
#include "rameno/mocap/gaps.hpp"
#include "rameno/mocap/marker_trial.hpp"
#include "rameno/model/skeleton.hpp"

namespace rameno::cli {

struct CleaningArgs {
  std::string fill = "none";
  std::size_t max_gap = 10;
  double lowpass_hz = 0.0;                 ///< 0 = off
  std::vector<std::string> rigid_groups;   ///< --rigid-group A,B,C,D (convert only)
};

/// Adds --fill, --max-gap, --lowpass; with `rigid_group_option` also --rigid-group (for a command
/// that has no marker set to tell which markers share a segment).
void add_cleaning_options(CLI::App& sub, CleaningArgs& a, bool rigid_group_option);

/// Markers that share a segment, from a marker-set binding: the bound markers whose Sites hang on
/// the same joint (they move rigidly with it), in trial order. Only groups of four or more are
/// returned: rigid fill needs three donors seen besides the missing marker.
std::vector<mocap::RigidGroup> rigid_groups_of(const io::MarkerBinding& bound, const model::Skeleton& skeleton);

struct CleaningReport {
  mocap::FillOptions fill_options;
  mocap::FillReport fill;
  std::vector<mocap::RigidGroup> groups;   ///< the groups rigid fill could use
  mocap::LowPassOptions lowpass_options;
  mocap::LowPassReport lowpass;
  [[nodiscard]] bool fill_requested() const { return fill_options.method != mocap::FillMethod::none; }
};

/// Checks the options (UsageError for a bad value, including a cut-off not below the trial's
/// Nyquist frequency), fills the gaps and low-pass filters `trial` in place. `groups` are the rigid
/// groups (from rigid_groups_of, or the --rigid-group lists when `groups` is empty). Prints
/// warnings (e.g. rigid fill without a usable group) to stderr unless `quiet`.
CleaningReport clean_trial(mocap::MarkerTrial& trial, const CleaningArgs& a, std::vector<mocap::RigidGroup> groups,
                           bool quiet);

/// {"method", "max_gap_frames", "spline_window", "rigid_groups", "gaps_filled", "frames_filled",
///  "gaps_too_long", "gaps_at_ends", "gaps_unsupported", "per_marker": {name: {...}}} and
/// {"cutoff_hz" (null when off), "segments_filtered", "segments_too_short", "frames_unfiltered"}.
nlohmann::json fill_json(const CleaningReport& r, const mocap::MarkerTrial& trial);
nlohmann::json lowpass_json(const CleaningReport& r);

/// One or two lines for people ("filled 4 gaps (37 frames) by spline; 1 gap longer than
/// --max-gap 10 and 1 at the trial's ends left open"), empty when nothing was asked.
std::string format_cleaning_summary(const CleaningReport& r);

}  // namespace rameno::cli
