#include "marker_cleaning.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>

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

std::vector<mocap::RigidGroup> rigid_groups_of(const io::MarkerBinding& bound, const model::Skeleton& skeleton) {
  std::map<std::int32_t, mocap::RigidGroup> by_joint;
  std::vector<std::int32_t> order;
  for (const auto& bm : bound.markers) {
    const std::int32_t j = skeleton.site(bm.site).joint.value;
    if (!by_joint.count(j)) order.push_back(j);
    by_joint[j].markers.push_back(bm.name);
  }
  std::vector<mocap::RigidGroup> out;
  for (auto j : order)
    if (by_joint[j].markers.size() >= 4) out.push_back(by_joint[j]);
  return out;
}

namespace {

mocap::FillMethod parse_fill(const std::string& s) {
  if (s == "none") return mocap::FillMethod::none;
  if (s == "linear") return mocap::FillMethod::linear;
  if (s == "spline") return mocap::FillMethod::spline;
  if (s == "rigid") return mocap::FillMethod::rigid;
  throw UsageError("--fill must be none, linear, spline or rigid, not \"" + s + "\"");
}

nlohmann::json counts_json(const mocap::GapFillCounts& c) {
  return {{"gaps_filled", c.gaps_filled},
          {"frames_filled", c.frames_filled},
          {"gaps_too_long", c.gaps_too_long},
          {"gaps_at_ends", c.gaps_at_ends},
          {"gaps_unsupported", c.gaps_unsupported}};
}

std::string plural(std::size_t n, const char* one, const char* many) {
  return fmt::format("{} {}", n, n == 1 ? one : many);
}

}  // namespace

CleaningReport clean_trial(mocap::MarkerTrial& trial, const CleaningArgs& a, std::vector<mocap::RigidGroup> groups,
                           bool quiet) {
  CleaningReport r;
  r.fill_options.method = parse_fill(a.fill);
  if (a.max_gap < 1) throw UsageError("--max-gap must be at least 1 frame");
  r.fill_options.max_gap = a.max_gap;
  if (!(a.lowpass_hz >= 0.0) || !std::isfinite(a.lowpass_hz))
    throw UsageError("--lowpass must be a positive cut-off frequency in Hz");
  if (a.lowpass_hz > 0.0) {
    if (!(trial.rate_hz > 0.0))
      throw Failure(trial.source_path + ": the trial states no frame rate, so it cannot be low-pass filtered");
    if (!(a.lowpass_hz < trial.rate_hz / 2.0))
      throw UsageError(fmt::format("--lowpass {} Hz is not below the Nyquist frequency of {} ({} Hz at {} Hz)", a.lowpass_hz,
                                   trial.source_path, trial.rate_hz / 2.0, trial.rate_hz));
    r.lowpass_options.cutoff_hz = a.lowpass_hz;
  }
  if (groups.empty()) {
    for (const auto& text : a.rigid_groups) {
      mocap::RigidGroup g;
      g.markers = split_list(text);
      for (const auto& name : g.markers)
        if (!trial.find_marker(name))
          throw UsageError("--rigid-group: \"" + name + "\" is not a marker of " + trial.source_path);
      if (g.markers.size() < 4)
        throw UsageError("--rigid-group " + text +
                         ": a rigid group needs at least four markers (three donors besides the one missing)");
      groups.push_back(std::move(g));
    }
  }
  if (r.fill_options.method == mocap::FillMethod::rigid) {
    r.groups = groups;
    if (groups.empty() && !quiet)
      std::cerr << "warning: --fill rigid: no segment carries four or more markers of " << trial.source_path
                << " (three donors besides the missing marker are needed), so no gap can be filled rigidly\n";
  }
  r.fill = mocap::fill_gaps(trial, r.fill_options, r.groups);
  if (r.lowpass_options.cutoff_hz) r.lowpass = mocap::lowpass_filter(trial, r.lowpass_options);
  return r;
}

nlohmann::json fill_json(const CleaningReport& r, const mocap::MarkerTrial& trial) {
  nlohmann::json j = counts_json(r.fill.total);
  j["method"] = mocap::to_string(r.fill_options.method);
  j["max_gap_frames"] = r.fill_options.max_gap;
  if (r.fill_options.method == mocap::FillMethod::spline) j["spline_window"] = r.fill_options.spline_window;
  if (r.fill_options.method == mocap::FillMethod::rigid) {
    nlohmann::json gs = nlohmann::json::array();
    for (const auto& g : r.groups) gs.push_back(g.markers);
    j["rigid_groups"] = gs;
  }
  nlohmann::json per = nlohmann::json::object();
  for (std::size_t m = 0; m < r.fill.per_marker.size() && m < trial.marker_count(); ++m) {
    const auto& c = r.fill.per_marker[m];
    if (c == mocap::GapFillCounts{}) continue;
    per[trial.marker_names[m]] = counts_json(c);
  }
  j["per_marker"] = per;
  return j;
}

nlohmann::json lowpass_json(const CleaningReport& r) {
  nlohmann::json j;
  j["cutoff_hz"] = r.lowpass_options.cutoff_hz ? nlohmann::json(*r.lowpass_options.cutoff_hz) : nlohmann::json(nullptr);
  if (r.lowpass.applied) {
    j["order"] = 4;
    j["zero_lag"] = true;
    j["segments_filtered"] = r.lowpass.segments_filtered;
    j["segments_too_short"] = r.lowpass.segments_too_short;
    j["frames_unfiltered"] = r.lowpass.frames_unfiltered;
  }
  return j;
}

std::string format_cleaning_summary(const CleaningReport& r) {
  std::string s;
  if (r.fill_requested()) {
    const auto& t = r.fill.total;
    s += fmt::format("gap fill ({}, --max-gap {}): filled {} ({})", mocap::to_string(r.fill_options.method),
                     r.fill_options.max_gap, plural(t.gaps_filled, "gap", "gaps"),
                     plural(t.frames_filled, "marker frame", "marker frames"));
    std::vector<std::string> open;
    if (t.gaps_too_long) open.push_back(plural(t.gaps_too_long, "longer than --max-gap", "longer than --max-gap"));
    if (t.gaps_at_ends) open.push_back(plural(t.gaps_at_ends, "at the trial's ends", "at the trial's ends"));
    if (t.gaps_unsupported)
      open.push_back(plural(t.gaps_unsupported, "without the samples or donors the method needs",
                            "without the samples or donors the method needs"));
    if (!open.empty()) {
      s += "; left open:";
      for (std::size_t i = 0; i < open.size(); ++i) s += (i ? ", " : " ") + open[i];
    }
    s += "\n";
  }
  if (r.lowpass.applied)
    s += fmt::format("low-pass {} Hz (4th order, zero lag): {} filtered, {} too short left as they were\n",
                     r.lowpass.cutoff_hz, plural(r.lowpass.segments_filtered, "segment", "segments"),
                     r.lowpass.segments_too_short);
  return s;
}

}  // namespace rameno::cli
