#pragma once
/// \file
/// Zero-lag low-pass Butterworth filtering of marker trajectories (the filter and its cut-off
/// correction: math/butterworth.hpp, Winter 2009 §3.4.4).
///
/// Each coordinate of each marker is filtered per continuous segment between gaps (gaps stay gaps),
/// with the segment extended at both ends by an odd reflection (2 x_0 − x_k), and the filter state
/// started at its steady state for the first padded sample, to limit edge transients. Segments too
/// short to filter meaningfully (default: shorter than one period of the cut-off, f_s / f_c frames)
/// are left as they are and reported.

#include <cstddef>
#include <optional>
#include <vector>

#include "rameno/math/butterworth.hpp"
#include "rameno/mocap/marker_trial.hpp"

namespace rameno::mocap {

struct LowPassOptions {
  /// Cut-off in Hz; std::nullopt = no filtering (the default). 6 Hz is common for marker data.
  std::optional<double> cutoff_hz;
  /// Segments shorter than this many frames are left unfiltered; 0 = one period of the cut-off,
  /// ceil(rate / cutoff), but at least 4.
  std::size_t min_segment_frames = 0;
  /// Odd-reflection padding at each end of a segment, in frames; 0 = 3 periods of the cut-off,
  /// ceil(3 rate / cutoff) (clamped to the segment length − 1).
  std::size_t pad_frames = 0;
};

struct LowPassReport {
  bool applied = false;
  double cutoff_hz = 0.0;
  std::size_t segments_filtered = 0;     ///< marker segments (each filtered in x, y and z)
  std::size_t segments_too_short = 0;    ///< left as they were
  std::size_t frames_unfiltered = 0;     ///< samples in those short segments
  std::vector<std::size_t> short_segments_per_marker;  ///< trial order
};

/// Low-pass filters every marker of the trial in place. Throws std::invalid_argument when the
/// trial has no positive rate or the cut-off is not below the Nyquist frequency.
LowPassReport lowpass_filter(MarkerTrial& trial, const LowPassOptions& options);

}  // namespace rameno::mocap
