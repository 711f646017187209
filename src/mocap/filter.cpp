#include "rameno/mocap/filter.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace rameno::mocap {

using math::Biquad;
using math::filtfilt;
using math::zero_lag_butterworth_section;

LowPassReport lowpass_filter(MarkerTrial& trial, const LowPassOptions& options) {
  LowPassReport report;
  report.short_segments_per_marker.assign(trial.marker_count(), 0);
  if (!options.cutoff_hz) return report;
  const double fc = *options.cutoff_hz, fs = trial.rate_hz;
  if (!(fs > 0.0) || !std::isfinite(fs)) throw std::invalid_argument("lowpass_filter: the trial has no positive rate");
  if (trial.positions.size() != trial.frame_count() * trial.marker_count())
    throw std::invalid_argument("lowpass_filter: positions do not match frames x markers");
  const Biquad q = zero_lag_butterworth_section(fc, fs);
  const double period = fs / fc;  // frames per cycle of the cut-off
  const std::size_t min_len =
      options.min_segment_frames > 0 ? options.min_segment_frames
                                     : std::max<std::size_t>(4, static_cast<std::size_t>(std::ceil(period)));
  const std::size_t pad = options.pad_frames > 0 ? options.pad_frames : static_cast<std::size_t>(std::ceil(3.0 * period));
  report.applied = true;
  report.cutoff_hz = fc;
  const std::size_t nf = trial.frame_count(), nm = trial.marker_count();
  std::vector<double> line, scratch;
  line.reserve(nf);
  for (std::size_t m = 0; m < nm; ++m) {
    for (std::size_t f = 0; f < nf;) {
      if (trial.is_gap(f, m)) {
        ++f;
        continue;
      }
      std::size_t e = f;
      while (e < nf && !trial.is_gap(e, m)) ++e;
      const std::size_t len = e - f;
      if (len < min_len) {
        ++report.segments_too_short;
        ++report.short_segments_per_marker[m];
        report.frames_unfiltered += len;
      } else {
        for (int k = 0; k < 3; ++k) {
          line.resize(len);
          for (std::size_t i = 0; i < len; ++i) line[i] = trial.at(f + i, m)[k];
          filtfilt(q, line, pad, scratch);
          for (std::size_t i = 0; i < len; ++i) trial.at(f + i, m)[k] = line[i];
        }
        ++report.segments_filtered;
      }
      f = e;
    }
  }
  return report;
}

}  // namespace rameno::mocap
