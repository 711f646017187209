#pragma once
/// \file
/// Cleaning marker data before it is solved or converted (docs/LABFILES.md), as `rameno solve` and
/// `rameno convert` do it alike: suspect samples are found first when asked (mocap/outliers.hpp:
/// they become gaps), then gaps are filled (mocap/gaps.hpp), then every marker is low-pass
/// filtered per continuous segment (mocap/filter.hpp): a filled gap joins the segments on both
/// sides, a gap left open splits them.

#include <optional>
#include <string>
#include <vector>

#include "rameno/core/result.hpp"
#include "rameno/mocap/filter.hpp"
#include "rameno/mocap/gaps.hpp"
#include "rameno/mocap/marker_trial.hpp"
#include "rameno/mocap/outliers.hpp"

namespace rameno::mocap {

struct CleaningOptions {
  std::optional<OutlierOptions> outliers;  ///< none: no outlier detection (the default)
  FillOptions fill;                    ///< method none: no filling
  std::optional<double> lowpass_hz;    ///< zero-lag Butterworth cut-off; none: off
};

struct CleaningReport {
  std::optional<OutlierReport> outliers;  ///< when detection was asked
  FillOptions fill_options;
  FillReport fill;
  std::vector<RigidGroup> groups;      ///< the groups rigid fill could use
  LowPassOptions lowpass_options;
  LowPassReport lowpass;
  [[nodiscard]] bool fill_requested() const { return fill_options.method != FillMethod::none; }
};

/// Checks the options against the trial (a ParseError naming the trial for a cut-off that is not
/// below its Nyquist frequency, or a trial without a frame rate), finds the outliers, fills the
/// gaps and low-pass filters `trial` in place. `groups` are the segments' markers
/// (mocap::rigid_groups_of, or the user's lists): groups of three or more are checked for rigidity
/// and swaps, groups of four or more fill gaps rigidly. Rigid filling without a usable group is a
/// warning.
Result<CleaningReport> clean_markers(MarkerTrial& trial, const CleaningOptions& options,
                                     std::vector<RigidGroup> groups, std::vector<Warning>* warnings = nullptr);

/// A few lines for people ("outliers: 37 of 15400 samples made gaps (jump 31, …)", "gap fill (spline, --max-gap 10): filled 4 gaps (37 marker
/// frames); left open: 1 longer than --max-gap"), empty when nothing was asked.
[[nodiscard]] std::string format_cleaning_summary(const CleaningReport& r);

}  // namespace rameno::mocap
