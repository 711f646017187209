#include "rameno/pipeline/validate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <stdexcept>

namespace rameno::pipeline {

Result<ValidationOutcome> run_validation(const ValidationJob& job, std::vector<Warning>& warnings) {
  namespace fs = std::filesystem;
  if (job.hold_out.empty())
    return argument_error("validate needs the markers to hold out (--hold-out A,B,...): markers measured in the "
                          "trial whose Sites the solve is then judged by");
  if (job.outdir.empty()) return argument_error("validate needs an output folder (-o)");
  ValidationOutcome o;

  CalibrationJob cal = job.calibration;
  cal.subject_path = (fs::path(job.outdir) / "subject.x3d").string();
  auto calibrated = run_calibration(cal, warnings);
  if (!calibrated.ok()) return calibrated.error();
  o.calibration = std::move(calibrated).value();

  SolveJob solve = job.solve;
  solve.model_path = o.calibration.subject_path;
  for (const auto& m : job.hold_out)
    if (std::find(solve.problem.excluded_markers.begin(), solve.problem.excluded_markers.end(), m) ==
        solve.problem.excluded_markers.end())
      solve.problem.excluded_markers.push_back(m);
  solve.outdir = job.outdir;
  auto solved = run_solve(solve, warnings);
  if (!solved.ok()) return solved.error();
  o.solve = std::move(solved).value();

  try {
    o.report = eval::validate_held_out(o.solve.problem, o.solve.solution);
  } catch (const std::invalid_argument& e) {
    return argument_error(e.what());
  }
  report::ValidationSettings& s = o.settings;
  s.motion = job.solve.trial_path;
  s.static_trial = job.calibration.static_trial_path;
  s.static_frames = job.calibration.frames_text;
  s.model = job.calibration.model_path;
  s.markers = job.calibration.set_path;
  s.subject = o.calibration.subject_path;
  s.hold_out = solve.problem.excluded_markers;
  s.frames = o.solve.report.stats.frames;
  s.converged = o.solve.report.stats.converged;
  s.tracked_rms_m = o.solve.report.stats.marker_rms_m;
  s.static_rms_before_m = o.calibration.calibration.before_rms_m;
  s.static_rms_after_m = o.calibration.calibration.after_rms_m;
  const std::vector<std::string> inputs{job.solve.trial_path, job.calibration.static_trial_path,
                                        job.calibration.model_path, job.calibration.set_path};
  if (auto e = report::write_validation_outputs(job.outdir, o.report, s, inputs, &o.written); !e) return e.error();
  return o;
}

std::string format_outcome(const ValidationOutcome& o) {
  std::string s = report::format_validation_text(o.report, o.settings);
  s += "wrote " + o.calibration.subject_path;
  for (const auto& w : o.solve.written) s += ", " + w;
  for (const auto& f : o.solve.exports.files) s += ", " + f.path;
  for (const auto& w : o.written) s += ", " + w;
  return s + "\n";
}

}  // namespace rameno::pipeline
