#include "rameno/mocap/cleaning.hpp"

#include <fmt/format.h>

#include <cmath>

namespace rameno::mocap {

namespace {
std::string plural(std::size_t n, const char* one, const char* many) { return fmt::format("{} {}", n, n == 1 ? one : many); }
}  // namespace

Result<CleaningReport> clean_markers(MarkerTrial& trial, const CleaningOptions& options, std::vector<RigidGroup> groups,
                                     std::vector<Warning>* warnings) {
  CleaningReport r;
  r.fill_options = options.fill;
  if (options.lowpass_hz) {
    const double hz = *options.lowpass_hz;
    if (!(trial.rate_hz > 0.0))
      return ParseError{trial.source_path, 0, 0, {}, "the trial states no frame rate, so it cannot be low-pass filtered"};
    if (!(hz < trial.rate_hz / 2.0))
      return argument_error(fmt::format("--lowpass {} Hz is not below the Nyquist frequency of {} ({} Hz at {} Hz)", hz,
                                        trial.source_path, trial.rate_hz / 2.0, trial.rate_hz));
    r.lowpass_options.cutoff_hz = hz;
  }
  if (options.outliers) {
    auto found = detect_outliers(trial, *options.outliers, groups, warnings);
    if (!found.ok()) return found.error();
    r.outliers = std::move(found).value();
  }
  if (r.fill_options.method == FillMethod::rigid) {
    for (auto& g : groups)
      if (g.markers.size() >= 4) r.groups.push_back(std::move(g));
    if (r.groups.empty() && warnings)
      warnings->push_back(warning("--fill rigid: no segment carries four or more markers of " + trial.source_path +
                                  " (three donors besides the missing marker are needed), so no gap can be filled rigidly"));
  }
  r.fill = fill_gaps(trial, r.fill_options, r.groups);
  if (r.lowpass_options.cutoff_hz) r.lowpass = lowpass_filter(trial, r.lowpass_options);
  return r;
}

std::string format_cleaning_summary(const CleaningReport& r) {
  std::string s = r.outliers ? format_outlier_summary(*r.outliers) : std::string();
  if (r.fill_requested()) {
    const auto& t = r.fill.total;
    s += fmt::format("gap fill ({}, --max-gap {}): filled {} ({})", to_string(r.fill_options.method), r.fill_options.max_gap,
                     plural(t.gaps_filled, "gap", "gaps"), plural(t.frames_filled, "marker frame", "marker frames"));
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

}  // namespace rameno::mocap
