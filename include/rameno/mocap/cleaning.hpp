#pragma once
/// \file
/// Cleaning marker data before it is solved or converted (docs/LABFILES.md), as `rameno solve` and
/// `rameno convert` do it alike: gaps are filled first (mocap/gaps.hpp), then every marker is
/// low-pass filtered per continuous segment (mocap/filter.hpp): a filled gap joins the segments on
/// both sides, a gap left open splits them.

#include <optional>
#include <string>
#include <vector>

#include "rameno/core/result.hpp"
#include "rameno/mocap/filter.hpp"
#include "rameno/mocap/gaps.hpp"
#include "rameno/mocap/marker_trial.hpp"

namespace rameno::mocap {

struct CleaningOptions {
  FillOptions fill;                    ///< method none: no filling
  std::optional<double> lowpass_hz;    ///< zero-lag Butterworth cut-off; none: off
};

struct CleaningReport {
  FillOptions fill_options;
  FillReport fill;
  std::vector<RigidGroup> groups;      ///< the groups rigid fill could use
  LowPassOptions lowpass_options;
  LowPassReport lowpass;
  [[nodiscard]] bool fill_requested() const { return fill_options.method != FillMethod::none; }
};

/// Checks the options against the trial (a ParseError naming the trial for a cut-off that is not
/// below its Nyquist frequency, or a trial without a frame rate), fills the gaps and low-pass
/// filters `trial` in place. `groups` are the rigid groups (mocap::rigid_groups_of, or the user's
/// lists). Rigid filling without a usable group is a warning.
Result<CleaningReport> clean_markers(MarkerTrial& trial, const CleaningOptions& options,
                                     std::vector<RigidGroup> groups, std::vector<Warning>* warnings = nullptr);

/// One or two lines for people ("gap fill (spline, --max-gap 10): filled 4 gaps (37 marker
/// frames); left open: 1 longer than --max-gap"), empty when nothing was asked.
[[nodiscard]] std::string format_cleaning_summary(const CleaningReport& r);

}  // namespace rameno::mocap
