#pragma once
/// \file
/// Robust statics (docs/CALIBRATION.md, "Ghosts and swaps in a static trial"): a subject standing
/// still keeps every marker within a few millimetres of one place, so a sample far from its
/// marker's median position over the static frames is a ghost, a swapped label or a marker that
/// fell off for a moment, not the subject. Calibration makes such samples gaps before anything
/// else reads the static trial, so that they move no Site and no scale factor, and reports them.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "rameno/mocap/marker_trial.hpp"

namespace rameno::ik {

/// One sample of a static trial left out of calibration.
struct RejectedSample {
  std::string marker;            ///< the trial's marker name
  std::int64_t frame = 0;        ///< the frame number as the trial numbers it
  double distance_m = 0.0;       ///< from the marker's median position over the static frames
};

struct StaticRejection {
  /// A sample is rejected when it lies farther than max(min_distance_m, mad_factor × 1.4826 ×
  /// the median distance of the marker's samples from their median position) from that position.
  double min_distance_m = 0.015;
  double mad_factor = 5.0;
  /// A marker with more than this share of its samples beyond the bound is not a ghost but a
  /// static trial that moves (calibration warns about it); none of its samples is rejected.
  double max_share = 0.25;
};

/// Makes the rejected samples of `columns` over `frames` (indices into `trial`) gaps in `trial`
/// and returns them, ordered by marker column then frame. Columns with fewer than three measured
/// samples are left as they are.
[[nodiscard]] std::vector<RejectedSample> reject_static_outliers(mocap::MarkerTrial& trial,
                                                                 const std::vector<std::size_t>& frames,
                                                                 const std::vector<std::size_t>& columns,
                                                                 const StaticRejection& options = {});

}  // namespace rameno::ik
