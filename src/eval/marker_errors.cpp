#include "rameno/eval/marker_errors.hpp"

#include <algorithm>
#include <cmath>

namespace rameno::eval {

std::vector<FrameMarkerErrors> frame_marker_errors(const ik::TrialSolution& sol, const std::vector<std::size_t>& excluded) {
  std::vector<bool> skip(sol.marker_count, false);
  for (const std::size_t b : excluded)
    if (b < skip.size()) skip[b] = true;
  std::vector<FrameMarkerErrors> out(sol.frames.size());
  for (std::size_t f = 0; f < sol.frames.size(); ++f) {
    FrameMarkerErrors& fe = out[f];
    double sq = 0.0;
    for (std::size_t b = 0; b < sol.marker_count; ++b) {
      const double e = sol.marker_error_m[f * sol.marker_count + b];
      if (skip[b] || !std::isfinite(e)) continue;
      sq += e * e;
      ++fe.measured;
      if (e >= fe.max_m) {
        fe.max_m = e;
        fe.worst = b;
      }
    }
    fe.rms_m = fe.measured ? std::sqrt(sq / static_cast<double>(fe.measured)) : 0.0;
  }
  return out;
}

}  // namespace rameno::eval
