#pragma once
/// \file
/// Suspect marker samples found before a trial is solved (docs/CLEANING.md): what optical motion
/// capture gets wrong, turned into gaps (NaN), each with its reason, so that gap filling
/// (mocap/gaps.hpp) can then fill them and the solver never sees them. The checks, in the order
/// they run, and why they are what they are:
///
/// 1. **Coordinates** (OutlierReason::non_finite, absurd): a sample with a coordinate that is not
///    finite while the others are, or beyond ±max_abs_coordinate_m (100 m: larger than any capture
///    volume, small enough that 1e300 or a unit mix-up is caught), becomes a gap. Only that
///    marker in that frame: the other markers of the frame are kept.
/// 2. **Swapped labels** (OutlierReason::swap): within a segment's markers (RigidGroup, three or
///    more), a pair (a, b) is swapped in a frame when the distances of a and b to the group's other
///    markers break rigidity as labelled but agree with the trial's median distances once a and b
///    are exchanged. Runs of such frames are reported with their frame range and, by default
///    (SwapAction::swap_back), swapped back — the exchanged assignment is the one that fits, so
///    the data are repaired rather than lost; SwapAction::gap removes both instead. A pair that is
///    equidistant from every other marker of its group cannot be told apart and is never flagged.
/// 3. **Motion** (OutlierReason::jump, speed): per marker, the step between consecutive frames is
///    compared with the median of the six steps around it; a step that departs from it by more
///    than max(max_acceleration · dt², median + noise_factor · 1.4826 · MAD of those departures
///    over the trial) is a jump, and so is any step faster than max_speed_m_s, across gaps too.
///    The jumps cut the trajectory into pieces. A piece no longer than max_ghost_s (at least 5
///    frames) with a jump at one of its ends may be a ghost; runs of such pieces are judged against
///    the longer pieces around them: the one lying closest to the curve of its real neighbours (a
///    cubic Hermite bridge between two, a straight extrapolation with room for the acceleration
///    bound from one) is real when within twice the jump threshold, and becomes a neighbour of the
///    rest; once the closest lies farther, it and those left are ghosts, and every sample of a
///    ghost — its plateau, not only its edges — becomes a gap. A jump between two long pieces (a
///    real discontinuity, or a ghost longer than max_ghost_s) removes nothing; one faster than
///    max_speed_m_s is a warning.
/// 4. **Rigidity** (OutlierReason::rigidity): in a segment's group of three or more markers, the
///    distance of every pair is compared with its median over the trial; a pair departs when the
///    difference exceeds max(rigidity_tolerance_m, rigidity_noise_factor · 1.4826 · MAD) (the MAD
///    absorbs the smooth soft-tissue variation of each pair). In each frame the marker breaking the
///    most pairs — at least two, and more than half of its pairs — is removed, and again until no
///    marker qualifies: one bad marker of three breaks both its pairs, the good ones one each.
///
/// Runs of suspect frames of one marker and one reason are reported together (OutlierRun).
/// Nothing here throws on bad data; option values that make no sense are an argument_error.

#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "rameno/core/result.hpp"
#include "rameno/mocap/gaps.hpp"
#include "rameno/mocap/marker_trial.hpp"

namespace rameno::mocap {

enum class OutlierReason { non_finite, absurd, swap, speed, jump, rigidity };
inline constexpr std::size_t kOutlierReasonCount = 6;

/// "non-finite", "absurd", "swap", "speed", "jump", "rigidity" (the report's and the CSV's names).
[[nodiscard]] const char* to_string(OutlierReason r);

/// What to do with a swapped pair once detected.
/// swap_back: the two trajectories exchanged back; gap: both made gaps; keep: reported only, the
/// samples left as they are (the motion and rigidity checks then judge them).
enum class SwapAction { swap_back, gap, keep };
[[nodiscard]] const char* to_string(SwapAction a);

struct OutlierOptions {
  /// Largest |coordinate| believed, metres (model space).
  double max_abs_coordinate_m = 100.0;

  bool check_motion = true;
  /// No marker on a human moves faster than this, m/s: the hand of a fast throw or serve peaks
  /// near 10–15 m/s (wrist of a tennis serve about 10 m/s, a baseball pitch's hand a little more).
  double max_speed_m_s = 15.0;
  /// The floor of the jump threshold, as an acceleration, m/s²: fast reaching peaks near 50 m/s²,
  /// but a hand striking a wheelchair's pushrim or serving a tennis ball reaches about 200 (the
  /// bundled ktk trials: with 150, their hands' strikes were taken for ghosts; with 250, nothing).
  /// At 100 Hz it is 25 mm a frame; a ghost is removed when it lies more than twice the threshold
  /// off, so the smallest ghost removed is 2 · 250 · dt² (50 mm at 100 Hz, 12.5 mm at 200 Hz,
  /// 0.1 m at 70 Hz) or the marker's noise, whichever is larger.
  double max_acceleration_m_s2 = 250.0;
  /// Multiple of the robust spread (1.4826 MAD) of a marker's step departures above their median
  /// that is still noise. 8 keeps 1 mm noise from ever triggering while a 0.1 m ghost always does.
  double noise_factor = 8.0;
  /// Longest ghost removed, seconds (a piece of trajectory between jumps no longer than this, and
  /// at least 5 frames, may be a ghost; a longer one is taken as real).
  double max_ghost_s = 0.1;

  bool check_rigidity = true;
  /// Smallest change of a distance between two markers of one segment that breaks rigidity,
  /// metres: skin markers on one segment move 1–2 cm against each other (soft-tissue artefact).
  double rigidity_tolerance_m = 0.02;
  /// Multiple of a pair's robust spread (1.4826 MAD of its distance) that still is soft tissue.
  double rigidity_noise_factor = 6.0;

  SwapAction swaps = SwapAction::swap_back;

  bool operator==(const OutlierOptions&) const = default;
};

/// A run of consecutive frames in which one marker was found suspect for one reason.
struct OutlierRun {
  std::size_t marker = 0;               ///< trial column
  std::optional<std::size_t> partner;   ///< swap: the other marker of the pair
  std::size_t first = 0, last = 0;      ///< trial frame indices, inclusive (frame_numbers[] for the file's)
  OutlierReason reason = OutlierReason::jump;
  bool repaired = false;                ///< swap: swapped back (the samples kept, exchanged)
  /// For people, e.g. "off by 0.43 m from the trajectory around it (jump threshold 6 mm)".
  std::string detail;
  [[nodiscard]] std::size_t frames() const { return last - first + 1; }
  bool operator==(const OutlierRun&) const = default;
};

struct OutlierReport {
  OutlierOptions options;
  std::vector<OutlierRun> runs;        ///< by marker, then first frame
  /// Samples made gaps, by reason (a swap repaired counts in samples_swapped instead).
  std::array<std::size_t, kOutlierReasonCount> removed_by_reason{};
  std::size_t samples_removed = 0;     ///< samples that became gaps
  std::size_t samples_swapped = 0;     ///< samples swapped back (both markers of each pair)
  std::size_t samples_checked = 0;     ///< samples that were not gaps to begin with
  std::vector<std::size_t> removed_per_marker;  ///< trial order
  /// Per marker, the jump threshold the motion check used, metres (0 where it did not run).
  std::vector<double> jump_threshold_m;
  std::size_t groups_checked = 0;      ///< segments whose rigidity and swaps were checked
  [[nodiscard]] std::size_t removed(OutlierReason r) const { return removed_by_reason[static_cast<std::size_t>(r)]; }
  [[nodiscard]] bool empty() const { return runs.empty(); }
};

/// Runs the checks on `trial` in place: suspect samples become gaps (their `filled` flags, where
/// present, cleared), swapped pairs are swapped back or removed. `groups` are the segments' markers
/// (mocap::rigid_groups_of with three or more, or the user's lists); groups of fewer than three
/// markers are skipped, a name the trial does not have is an argument_error. A trial without a
/// frame rate is checked for coordinates only, with a warning. Allocates per marker and per group,
/// not per sample.
Result<OutlierReport> detect_outliers(MarkerTrial& trial, const OutlierOptions& options,
                                      std::span<const RigidGroup> groups = {}, std::vector<Warning>* warnings = nullptr);

/// One line of counts ("outliers: 37 of 15400 samples made gaps (jump 31, rigidity 4, absurd 1,
/// non-finite 1); 1 swapped label swapped back (24 samples)"), or "outliers: none found in N samples".
[[nodiscard]] std::string format_outlier_summary(const OutlierReport& r);

/// One line per run: "r_elbow_lat  frames 120–124  jump: off by 0.43 m …" with the file's frame
/// numbers; at most `limit` lines and a count of the rest (0: all).
[[nodiscard]] std::string format_outlier_runs(const OutlierReport& r, const MarkerTrial& trial, std::size_t limit = 0);

}  // namespace rameno::mocap
