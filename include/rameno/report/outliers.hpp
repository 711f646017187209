#pragma once
/// \file
/// The report of the outlier checks (mocap/outliers.hpp) as a file: what `rameno clean` writes next
/// to the cleaned trial, one row per run of suspect frames.
///
/// CSV columns: marker, partner (the other marker of a swapped pair, else empty), first_frame,
/// last_frame (the file's frame numbers, inclusive), frames, reason (non-finite, absurd, swap,
/// speed, jump, rigidity), action (gap, swapped-back, kept), detail (for people, quoted).

#include <string>

#include "rameno/mocap/marker_trial.hpp"
#include "rameno/mocap/outliers.hpp"

namespace rameno::report {

[[nodiscard]] std::string outlier_csv(const mocap::OutlierReport& report, const mocap::MarkerTrial& trial);

}  // namespace rameno::report
