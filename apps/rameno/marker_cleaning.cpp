#include "marker_cleaning.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "command.hpp"
#include "common.hpp"

namespace rameno::cli {

void add_cleaning_options(CLI::App& sub, CleaningArgs& a, bool rigid_group_option) {
  sub.add_option("--fill", a.fill,
                 "Gap filling before use: none, linear, spline (not-a-knot cubic through the samples around the gap), "
                 "rigid (from three or more other markers on the same segment); never past the trial's ends")
      ->capture_default_str();
  sub.add_option("--max-gap", a.max_gap, "Longest gap filled, frames (longer gaps stay gaps)")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1000000}))
      ->capture_default_str();
  sub.add_option("--lowpass", a.lowpass_hz,
                 "Zero-lag 4th-order Butterworth on the markers, cut-off in Hz (6 is common; default off), per "
                 "continuous segment between gaps, after filling");
  if (rigid_group_option)
    sub.add_option("--rigid-group", a.rigid_groups,
                   "Markers on one rigid segment for --fill rigid, comma-separated (at least four); repeat for "
                   "several segments")
        ->allow_extra_args(false);  // one list per --rigid-group, so IN and OUT are never taken for one
}

namespace {

mocap::FillMethod parse_fill(const std::string& s) {
  if (s == "none") return mocap::FillMethod::none;
  if (s == "linear") return mocap::FillMethod::linear;
  if (s == "spline") return mocap::FillMethod::spline;
  if (s == "rigid") return mocap::FillMethod::rigid;
  throw UsageError("--fill must be none, linear, spline or rigid, not \"" + s + "\"");
}

}  // namespace

const char* const kCleanFlagHelp =
    "Before anything else, find suspect marker samples — absurd coordinates, ghost jumps faster than a human "
    "moves, markers breaking their segment's rigidity, swapped labels — and make them gaps (swaps are swapped "
    "back), with rameno clean's defaults (docs/CLEANING.md); --fill then fills them";

mocap::CleaningOptions cleaning_options(const CleaningArgs& a) {
  mocap::CleaningOptions o;
  if (a.outliers) o.outliers = mocap::OutlierOptions{};
  o.fill.method = parse_fill(a.fill);
  if (a.max_gap < 1) throw UsageError("--max-gap must be at least 1 frame");
  o.fill.max_gap = a.max_gap;
  if (!(a.lowpass_hz >= 0.0) || !std::isfinite(a.lowpass_hz))
    throw UsageError("--lowpass must be a positive cut-off frequency in Hz");
  if (a.lowpass_hz > 0.0) o.lowpass_hz = a.lowpass_hz;
  return o;
}

mocap::CleaningReport clean_with_rigid_groups(mocap::MarkerTrial& trial, const CleaningArgs& a, bool quiet) {
  const mocap::CleaningOptions o = cleaning_options(a);
  std::vector<mocap::RigidGroup> groups;
  for (const auto& text : a.rigid_groups) {
    mocap::RigidGroup g;
    g.markers = split_list(text);
    for (const auto& name : g.markers)
      if (!trial.find_marker(name)) throw UsageError("--rigid-group: \"" + name + "\" is not a marker of " + trial.source_path);
    if (g.markers.size() < 4)
      throw UsageError("--rigid-group " + text + ": a rigid group needs at least four markers (three donors besides the one missing)");
    groups.push_back(std::move(g));
  }
  std::vector<Warning> warnings;
  auto r = mocap::clean_markers(trial, o, std::move(groups), &warnings);
  if (!quiet) print_warnings(warnings);
  if (!r.ok()) throw_error(r.error());
  return std::move(r).value();
}

}  // namespace rameno::cli
