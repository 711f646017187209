#pragma once
/// \file
/// The files of `rameno validate` (docs/VALIDATION.md), from eval::ValidationReport: validation.json
/// (millimetres and degrees), validation.txt (the same for people) and, when the scapula's
/// landmarks were held out, validation.svg (measured and solved scapulothoracic angles against
/// humerothoracic elevation).

#include <string>
#include <vector>

#include "rameno/core/result.hpp"
#include "rameno/eval/validation.hpp"

namespace rameno::report {

/// What the validation was run on, for the files' "settings".
struct ValidationSettings {
  std::string motion, static_trial, static_frames = ":", model, markers, subject;
  std::vector<std::string> hold_out;
  std::size_t frames = 0, converged = 0;
  double tracked_rms_m = 0.0;   ///< the tracked markers' RMS error (summary.json's)
  double static_rms_before_m = 0.0, static_rms_after_m = 0.0;  ///< the calibration's static fit
};

[[nodiscard]] std::string format_validation_json(const eval::ValidationReport& r, const ValidationSettings& s);
[[nodiscard]] std::string format_validation_text(const eval::ValidationReport& r, const ValidationSettings& s);
/// Empty without a scapula comparison.
[[nodiscard]] std::string format_validation_svg(const eval::ValidationReport& r, const ValidationSettings& s);
/// The scapula frame by frame (the plot's points): frame, humerothoracic plane and elevation, the
/// measured and the solved ISB scapulothoracic angles, in degrees. Empty without a scapula comparison.
[[nodiscard]] std::string format_validation_csv(const eval::ValidationReport& r);

/// Writes validation.json, validation.txt and, with a scapula, validation.svg and validation.csv into `outdir`,
/// atomically, never over a path in `inputs`; appends the paths written to `written`.
Result<void> write_validation_outputs(const std::string& outdir, const eval::ValidationReport& r,
                                      const ValidationSettings& s, const std::vector<std::string>& inputs,
                                      std::vector<std::string>* written = nullptr);

}  // namespace rameno::report
