#pragma once
/// \file
/// Validation on a real subject — what `rameno validate` runs (docs/VALIDATION.md): calibrate the
/// model on the static trial with every marker (held-out ones included: labs palpate them at rest;
/// pipeline/calibrate.hpp), solve the motion trial with the held-out markers left out of the
/// tracking (pipeline/solve.hpp), and measure how far each held-out marker is from its Site and,
/// when the scapula's AA, TS and AI were held out, the solved scapula's ISB angles against the
/// measured ones (eval/validation.hpp). Writes OUTDIR/subject.x3d and its calibration report, the
/// solve's files, and validation.json, validation.txt, validation.svg (report/validation.hpp).

#include <string>
#include <vector>

#include "rameno/eval/validation.hpp"
#include "rameno/pipeline/calibrate.hpp"
#include "rameno/pipeline/solve.hpp"
#include "rameno/report/validation.hpp"

namespace rameno::pipeline {

struct ValidationJob {
  /// The calibration: its static trial, model, marker set, frames and options; subject_path is set
  /// by run_validation (OUTDIR/subject.x3d).
  CalibrationJob calibration;
  /// The solve of the motion trial: its model is replaced by the subject model, and the held-out
  /// markers are added to its excluded markers.
  SolveJob solve;
  std::vector<std::string> hold_out;   ///< markers left out of the solve, by trial name, set name or alias
  std::string outdir;
};

struct ValidationOutcome {
  CalibrationOutcome calibration;
  SolveOutcome solve;
  eval::ValidationReport report;
  report::ValidationSettings settings;
  std::vector<std::string> written;    ///< validation.json, .txt, .svg
};

/// Runs the job. Fails for an empty hold-out list (an argument error), and as calibration and solve
/// fail; a held-out marker the marker set or the trial does not have is a solve error naming it.
Result<ValidationOutcome> run_validation(const ValidationJob& job, std::vector<Warning>& warnings);

/// What `rameno validate` prints: the calibration's fit, the solve's summary line, the validation
/// report and the files written.
[[nodiscard]] std::string format_outcome(const ValidationOutcome& outcome);

}  // namespace rameno::pipeline
