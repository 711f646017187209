#pragma once
/// \file
/// One subject calibration from files to files — what `rameno calibrate` runs (docs/CALIBRATION.md):
/// read the model, the marker set and the static trial; reconstruct each probed landmark in its
/// cluster's frame and add it to the static trial as a virtual marker (mocap/probe.hpp); read the
/// functional trials; calibrate (ik/calibrate.hpp); write the subject model SUBJECT.x3d and its
/// report, SUBJECT.calibration.json and .txt (report/calibration.hpp), each once and atomically.

#include <optional>
#include <string>
#include <vector>

#include "rameno/core/result.hpp"
#include "rameno/ik/calibrate.hpp"
#include "rameno/io/marker_file.hpp"
#include "rameno/mocap/outliers.hpp"
#include "rameno/report/calibration.hpp"

namespace rameno::pipeline {

/// A probing trial: a pointer (one of the marker set's "probes") touches `landmark`, a marker of
/// the set with a "cluster" (docs/MARKERSETS.md).
struct ProbingSpec {
  std::string trial_path, landmark;
  std::string probe;        ///< empty: the set's only probe
};

/// A functional trial of one joint.
struct FunctionalSpec {
  std::string trial_path;
  std::string joint;        ///< empty: r_shoulder
  std::string frame_joint;  ///< empty: the joint's parent
};

/// The command line's forms, TRIAL:LANDMARK[:PROBE] and TRIAL[:JOINT[:FRAME_JOINT]]: the names are
/// split off from the right only where they look like names (no '/', no '.'), so that a path may
/// itself contain ':'. An argument_error for a spec without a trial (or, probing, without a
/// landmark).
[[nodiscard]] Result<ProbingSpec> parse_probing_spec(const std::string& spec);
[[nodiscard]] Result<FunctionalSpec> parse_functional_spec(const std::string& spec);
/// The same forms back (what the report's settings record).
[[nodiscard]] std::string to_string(const ProbingSpec& spec);
[[nodiscard]] std::string to_string(const FunctionalSpec& spec);

struct CalibrationJob {
  std::string static_trial_path, model_path, set_path;
  std::vector<ProbingSpec> probing;
  std::vector<FunctionalSpec> functional;
  io::MarkerFileOptions read;        ///< for every trial: static, probing and functional
  ik::CalibrationOptions options;    ///< the static frames, scaling, marker placement
  /// Outlier detection on the static and functional trials before anything is fitted
  /// (mocap/outliers.hpp; segments from the marker set bound to the model); none: off.
  std::optional<mocap::OutlierOptions> outliers;
  std::string frames_text = ":";     ///< the frame selection as given, for the settings
  std::string subject_path;          ///< SUBJECT.x3d; the reports go next to it
};

/// What outlier detection found in one trial of a calibration.
struct TrialOutliers {
  std::string trial_path;
  mocap::OutlierReport report;
};

struct CalibrationOutcome {
  /// The subject model and what the calibration did; its warnings (the report's) include a probed
  /// landmark that stays far from its Site, and a job that changes nothing.
  ik::CalibrationResult calibration;
  std::vector<report::ProbedReport> probed;
  report::CalibrationSettings settings;
  std::string subject_path;                ///< the subject model written
  report::CalibrationReportPaths reports;  ///< the report files written next to it
  std::vector<TrialOutliers> outliers;     ///< static, then functional trials, when detection was asked

  [[nodiscard]] report::CalibrationRecord record() const;
};

/// Runs the job. Reader warnings are appended to `warnings` as they are found, also when the job
/// then fails. Fails, writing nothing, for a subject path that is not .x3d, an input that cannot
/// be read, a probing trial that does not fit its landmark (named by the spec), and a calibration
/// that cannot be made (ik::calibrate's reasons).
Result<CalibrationOutcome> run_calibration(const CalibrationJob& job, std::vector<Warning>& warnings);

/// What `rameno calibrate` prints: the outliers found (when detection was asked), the text report
/// without its warnings, and the files written.
[[nodiscard]] std::string format_outcome(const CalibrationOutcome& outcome);

}  // namespace rameno::pipeline
