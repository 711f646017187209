#pragma once
/// \file
/// Per-frame marker errors as OpenSim's IK reports them: the RMS and the largest distance of the
/// tracked markers from their Sites, and which marker is worst. Computed once per solve and read
/// by residuals.csv, the frame lines and the summary (report/solve_report.hpp).

#include <cstddef>
#include <optional>
#include <vector>

#include "rameno/ik/trial_solver.hpp"

namespace rameno::eval {

struct FrameMarkerErrors {
  std::size_t measured = 0;             ///< tracked markers measured in the frame
  double rms_m = 0.0, max_m = 0.0;      ///< 0 when none was measured
  /// Index into the plan's markers of the worst marker (of equal errors the last); none when no
  /// tracked marker was measured.
  std::optional<std::size_t> worst;
};

/// One entry per solved frame. `excluded` (indices into the plan's markers) are left out: their
/// errors validate the model and are reported apart.
[[nodiscard]] std::vector<FrameMarkerErrors> frame_marker_errors(const ik::TrialSolution& solution,
                                                                 const std::vector<std::size_t>& excluded);

}  // namespace rameno::eval
