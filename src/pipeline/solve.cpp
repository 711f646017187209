#include "rameno/pipeline/solve.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "rameno/anatomy/dof_angles.hpp"
#include "rameno/anatomy/isb_frames.hpp"
#include "rameno/core/names.hpp"
#include "rameno/anatomy/shoulder.hpp"
#include "rameno/io/chain_file.hpp"
#include "rameno/io/hanim.hpp"
#include "rameno/io/joint_description.hpp"
#include "rameno/io/marker_set.hpp"
#include "rameno/io/result.hpp"
#include "rameno/io/truth.hpp"
#include "rameno/mocap/binding.hpp"

namespace rameno::pipeline {

namespace {

// Reads a file with a reader of io/, passing its warnings on.
template <class T, class Read>
Result<T> read_with_warnings(std::vector<Warning>& warnings, Read read) {
  std::vector<Warning> w;
  Result<T> r = read(&w);
  warnings.insert(warnings.end(), w.begin(), w.end());
  return r;
}

Result<anatomy::JointModelSet> joint_model_set(const SolveJob& job, const model::Skeleton& skel,
                                               std::vector<Warning>& warnings) {
  if (job.joints_path.empty()) return anatomy::default_joint_model_set(skel, &warnings);
  return read_with_warnings<anatomy::JointModelSet>(
      warnings, [&](std::vector<Warning>* w) { return io::read_joint_description(job.joints_path, w); });
}

// The trial's truth file (a trial made by `rameno simulate`), when there is one and it reads.
std::optional<sim::GroundTruth> truth_of(const std::string& trial_path, std::vector<Warning>& warnings) {
  const std::string path = io::truth_path_for(trial_path);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return std::nullopt;
  auto truth = io::read_truth_csv(path);
  if (truth.ok()) return std::move(truth).value();
  warnings.push_back(warning("the truth file next to the trial cannot be read, no truth evaluation: " +
                             truth.error().to_string()));
  return std::nullopt;
}

// `solve`: the options the trial was solved with (the job's, less a rhythm the model could not have).
report::SolveSettings settings_of(const SolveJob& job, const SolveOutcome& o, const ik::TrialSolveOptions& solve) {
  report::SolveSettings s;
  s.model = job.model_path;
  s.markers = job.set_path;
  s.chains = job.chains_path.empty() ? "auto" : job.chains_path;
  s.effectors = std::string(ik::multi_effector_name(job.solve.ccd.mode));
  for (const auto& k : job.problem.effector_order) s.order += (s.order.empty() ? "" : ",") + k;
  s.frames = job.frames_text;
  s.protocol = std::string(protocol_name(job.protocol));
  s.start = std::string(ik::start_pose_name(job.solve.start));
  s.placement = std::string(ik::placement_method_name(job.problem.placement));
  s.exclude_markers = job.problem.excluded_markers;
  s.lab_axes = o.problem.trial.lab_axes.to_string();
  s.stiffness = job.stiffness_name;
  s.joints = job.joints_path.empty() ? "builtin:none" : job.joints_path;
  s.limits = o.problem.joints.limits;
  s.limits_option = !job.problem.joints.limits ? "auto" : *job.problem.joints.limits ? "on" : "off";
  s.options = solve;
  s.cleaning = o.cleaning;
  s.angle_decimals = job.angle_decimals;
  return s;
}

bool wants(const report::ExportOptions& o, report::ExportFormat f) {
  return std::find(o.formats.begin(), o.formats.end(), f) != o.formats.end();
}

bool uses_rhythm(const ik::TrialSolveOptions& o) {
  return (o.solver == ik::SolverKind::dls && o.dls.rhythm_weight > 0.0) ||
         (o.solver == ik::SolverKind::lm && o.lm.rhythm_weight > 0.0);
}

Result<ik::SolveProblem> assemble(const SolveJob& job, std::vector<Warning>& warnings, bool* rhythm_dropped) {
  auto skel = read_with_warnings<model::Skeleton>(
      warnings, [&](std::vector<Warning>* w) { return io::read_hanim(job.model_path, {}, w); });
  if (!skel.ok()) return skel.error();
  auto set = read_with_warnings<mocap::MarkerSet>(
      warnings, [&](std::vector<Warning>* w) { return io::load_marker_set(job.set_path, w); });
  if (!set.ok()) return set.error();
  auto trial = job.trial ? Result<mocap::MarkerTrial>(*job.trial)
                         : read_with_warnings<mocap::MarkerTrial>(warnings, [&](std::vector<Warning>* w) {
                             return io::read_marker_file(job.trial_path, job.read, w);
                           });
  if (!trial.ok()) return trial.error();
  auto joints = joint_model_set(job, *skel, warnings);
  if (!joints.ok()) return joints.error();
  ik::ProblemOptions po = job.problem;
  if (!job.chains_path.empty()) {
    auto cf = io::read_chain_file(job.chains_path);
    if (!cf.ok()) return cf.error();
    po.chains = cf->chains;
    po.primary_bases = cf->primary_bases;
  }
  if (po.model_name.empty()) po.model_name = job.model_path;
  if (po.set_name.empty()) po.set_name = job.set_path;
  if (uses_rhythm(job.solve)) {
    std::string why;
    if (!anatomy::isb_shoulder_frames(*skel, &why)) {
      if (!job.rhythm_if_available)
        return ParseError{job.model_path, 0, 0, {}, "--rhythm needs the ISB shoulder landmarks of the model: " + why};
      warnings.push_back({job.model_path, 0,
                          "solving without the shoulder rhythm: the model lacks the ISB shoulder landmarks it needs (" +
                              why + ")"});
      *rhythm_dropped = true;
    }
  }
  auto problem = ik::make_solve_problem(std::move(skel).value(), *set, std::move(trial).value(), *joints, po);
  if (problem.ok()) warnings.insert(warnings.end(), problem->diagnostics.begin(), problem->diagnostics.end());
  return problem;
}

Result<void> write_outputs(const SolveJob& job, SolveOutcome& o, std::vector<std::string> inputs) {
  const report::SolveRecord rec = o.record();
  // The exports first: a smoothing they refuse (report::ExportOptions::smooth_max_change_rad)
  // leaves nothing written.
  report::ExportOptions exports = job.exports;
  exports.viewer_settings = {std::string(ik::solver_kind_name(o.settings.options.solver)), o.settings.protocol,
                             o.settings.model, o.settings.markers, job.max_angular_velocity_deg_s};
  if (auto e = report::write_exports(job.outdir, rec, exports, inputs, &o.exports); !e) return e;
  if (wants(job.exports, report::ExportFormat::csv)) {
    if (auto e = report::write_solve_outputs(job.outdir, rec, o.report, o.settings, inputs); !e) return e;
    // summary.json last: it is where the CLI says every warning is kept.
    for (const char* f : {"angles.csv", "angles-isb.csv", "residuals.csv", "summary.json"})
      if (std::string(f) != "angles-isb.csv" || std::filesystem::exists(std::filesystem::path(job.outdir) / f))
        o.written.push_back((std::filesystem::path(job.outdir) / f).string());
  }
  return {};
}

// --smooth's cut-off against the frames that will be solved, before solving: below half their
// rate, and the frames evenly spaced (model::smooth_motion's conditions). An argument error.
Result<void> check_smoothing(const SolveJob& job, const mocap::MarkerTrial& trial) {
  if (!job.exports.smooth_hz) return {};
  const double hz = *job.exports.smooth_hz;
  std::vector<std::size_t> rows;
  if (job.solve.frames) rows = job.solve.frames->pick(trial);
  else
    for (std::size_t i = 0; i < trial.frame_count(); ++i) rows.push_back(i);
  if (rows.size() < 4) return {};  // left as solved (model::SmoothingReport::applied)
  const double step = (trial.times[rows.back()] - trial.times[rows.front()]) / static_cast<double>(rows.size() - 1);
  const auto refuse = [&](const std::string& why) {
    ParseError e{{}, 0, 0, {}, fmt::format("--smooth={:g}: {} (nothing was solved)", hz, why)};
    e.argument = true;
    return e;
  };
  if (!(step > 0.0)) return refuse(job.trial_path + "'s frames have no time step to filter at");
  const double rate = 1.0 / step;
  if (!(hz < rate / 2.0))
    return refuse(fmt::format("the cut-off must be below half the rate of the solved frames of {} ({:g} Hz{}, so below "
                              "{:g} Hz; 6 Hz, the default of --smooth, suits most human motion)",
                              job.trial_path, rate,
                              job.solve.frames && job.solve.frames->step > 1
                                  ? fmt::format(", one frame in {} of {:g} Hz", job.solve.frames->step, trial.rate_hz)
                                  : std::string(),
                              rate / 2.0));
  for (std::size_t k = 1; k < rows.size(); ++k)
    if (std::abs((trial.times[rows[k]] - trial.times[rows[k - 1]]) - step) > 0.01 * step)
      return refuse(fmt::format("the frames of {} are not evenly spaced in time (frame {}), so no filter rate applies",
                                job.trial_path, trial.frame_numbers[rows[k]]));
  return {};
}

}  // namespace

report::SolveRecord SolveOutcome::record() const {
  return report::record_of(problem, solution, cleaning.fill_requested());
}

namespace {

// Warnings about the settings themselves, before anything is read.
void check_settings(const SolveJob& job, std::vector<Warning>& warnings) {
  warnings.insert(warnings.end(), job.notes.begin(), job.notes.end());
  const double tol = job.solve.common.tolerance_m;
  if (tol > kToleranceWarning_m)
    warnings.push_back(warning(fmt::format(
        "--tolerance {:g} is in metres ({:g} mm): an end effector that far from its marker counts as converged{}; "
        "did you mean --tolerance {:g} ({:g} mm)?",
        tol, tol * 1000.0,
        job.solve.solver == ik::SolverKind::lm ? " where a held chain stops"
                                               : ", so the tolerance test stops before the first iteration",
        tol / 1000.0, tol)));
}

// Warnings about the result: a model that does not match the subject, frames flagged in angles.csv.
void check_result(const SolveOutcome& o, std::vector<Warning>& warnings) {
  const report::SolveStats& st = o.report.stats;
  if (st.median_marker_error_m > 0.03)
    warnings.push_back(warning(fmt::format(
        "the median marker error is {:.0f} mm: the model does not seem to match this subject (scale it to the "
        "subject: rameno calibrate STATIC_TRIAL --model MODEL --markers SET -o subject.x3d, then solve with --model "
        "subject.x3d, docs/CALIBRATION.md; or check --axes and the marker set)",
        st.median_marker_error_m * 1000)));
  const report::AngleQuality& q = o.report.quality;
  if (q.jump > 0)
    warnings.push_back(warning(fmt::format(
        "{} frame(s) jump: a DOF turns faster than {:g} deg/s between two frames (the largest: {} by {:.1f} deg at "
        "frame {}), a flip or a lost track rather than motion; they are flagged \"jump\" in the quality column of "
        "angles.csv",
        q.jump, q.max_velocity_deg_s, q.worst_dof, q.worst_jump_deg, q.worst_frame)));
  if (st.failed > 0)
    warnings.push_back(warning(fmt::format("{} of {} frames did not converge; they are flagged \"not_converged\" in "
                                           "the quality column of angles.csv",
                                           st.failed, st.frames)));
}

}  // namespace

Result<SolveOutcome> run_solve(const SolveJob& job, std::vector<Warning>& warnings, const ik::Progress& progress) {
  check_settings(job, warnings);
  // An output folder that cannot be made fails now, not after the solve.
  if (const std::string why = io::folder_problem(job.outdir); !why.empty())
    return ParseError{job.outdir, 0, 0, {}, "cannot create the output folder: " + why};
  bool rhythm_dropped = false;
  auto problem = assemble(job, warnings, &rhythm_dropped);
  if (!problem.ok()) return problem.error();
  ik::TrialSolveOptions solve = job.solve;
  if (rhythm_dropped) solve.dls.rhythm_weight = solve.lm.rhythm_weight = 0.0;
  if (auto e = check_smoothing(job, problem->trial); !e) return e.error();
  SolveOutcome o;
  o.problem = std::move(problem).value();
  // Outliers (when asked; rigidity and swaps within each segment's markers), gap filling (rigid:
  // donors on the same segment, from the binding) and low-pass, before solving.
  auto cleaning = mocap::clean_markers(o.problem.trial, job.cleaning,
                                       mocap::rigid_groups_of(o.problem.binding, o.problem.skeleton, 3), &warnings);
  if (!cleaning.ok()) return cleaning.error();
  o.cleaning = std::move(cleaning).value();

  o.solution = ik::solve_trial(o.problem, solve, progress);
  if (o.solution.frames.empty())
    return ParseError{job.trial_path, 0, 0, {}, "the frame selection " + job.frames_text + " picks no frame of the trial"};
  if (std::none_of(o.solution.frames.begin(), o.solution.frames.end(), [](const ik::FrameResult& f) { return f.placed; }))
    return ParseError{job.trial_path, 0, 0, {},
                      "no frame could be solved: the root could not be placed in any frame (fewer than three root "
                      "markers measured that the model has Sites for); check --markers, --placement, or place the "
                      "subject's markers with rameno calibrate"};

  // Temporal smoothing of the solved angles (RTS, noise by maximum likelihood), within the ranges
  // the solve kept; the marker errors are then the smoothed motion's, convergence the solver's.
  std::optional<ik::TrialSmoothingReport> smoothing;
  if (job.smoothing) {
    ik::TrialSmoothingOptions so = *job.smoothing;
    so.limits = o.problem.joints.limits && solve.common.limits;
    smoothing = ik::smooth_trial(o.problem, o.solution, so);
  }

  // The angles as reported: each DOF within one turn around its physical range (the same
  // rotations; a solve may have wound an unconstrained DOF up through whole turns).
  anatomy::wrap_angles_to_ranges(o.problem.dofs(), o.problem.joints.key_ranges, o.solution.q);

  std::vector<std::string> inputs{job.trial_path, job.model_path, job.set_path};
  if (!job.joints_path.empty()) inputs.push_back(job.joints_path);
  const auto truth = job.trial ? std::nullopt : truth_of(job.trial_path, warnings);
  if (truth) inputs.push_back(io::truth_path_for(job.trial_path));
  o.report = report::make_solve_report(o.record(), truth ? &*truth : nullptr,
                                       truth ? io::truth_path_for(job.trial_path) : std::string(),
                                       job.max_angular_velocity_deg_s);
  o.settings = settings_of(job, o, solve);
  o.settings.smoothing = std::move(smoothing);
  check_result(o, warnings);
  o.report.warnings = warnings;
  if (!job.outdir.empty())
    if (auto e = write_outputs(job, o, inputs); !e) return e.error();
  return o;
}

std::string summary_json(const SolveOutcome& o) { return report::format_summary_json(o.record(), o.report, o.settings); }

namespace {
constexpr NameTable<Protocol> kProtocolNames[] = {{Protocol::recommended, "recommended"},
                                                                    {Protocol::thesis, "thesis"}};
}  // namespace

std::string_view protocol_name(Protocol p) { return name_in(kProtocolNames, p); }

std::optional<Protocol> parse_protocol(std::string_view name) { return value_named(kProtocolNames, name); }

ik::TrialSolveOptions protocol_solve_options(Protocol p) {
  ik::TrialSolveOptions o;
  o.ccd.mode = ik::MultiEffector::least_squares;  // several effectors on a CCD chain (§7.3.4): as `rameno solve`
  if (p == Protocol::thesis) {
    o.solver = ik::SolverKind::ccd;
    o.common.convergence = ik::Convergence::tolerance;
    o.common.tolerance_m = 0.02;
    o.common.max_iterations = 1000;
    o.start = ik::StartPose::rest;
    return o;
  }
  o.solver = ik::SolverKind::lm;
  o.start = ik::StartPose::previous;
  o.lm.rhythm_weight = 1.0 * ik::kRhythmMetresPerRadian;  // --rhythm 1
  o.lm.loss = ik::RobustLoss::huber;
  o.lm.loss_scale_m = 0.01;
  return o;
}

ik::PlacementMethod protocol_placement(Protocol p) {
  // Both rigid: with the markers cleaned first, robust placement adds little, and against a model not
  // scaled to the subject it drops good root markers (docs/CLEANING.md, "Robust root placement").
  (void)p;
  return ik::PlacementMethod::rigid;
}

mocap::CleaningOptions protocol_cleaning(Protocol p) {
  mocap::CleaningOptions c;
  if (p == Protocol::recommended) {
    c.outliers = mocap::OutlierOptions{};
    c.fill.method = mocap::FillMethod::spline;
  }
  return c;
}

void SolveJob::set_protocol(Protocol p) {
  protocol = p;
  solve = protocol_solve_options(p);
  problem.placement = protocol_placement(p);
  cleaning = protocol_cleaning(p);
  rhythm_if_available = true;
}

namespace {
// "protocol recommended: solver lm (the whole body at once), …": what ran, first of the summary.
std::string settings_line(const report::SolveSettings& st) {
  const ik::TrialSolveOptions& o = st.options;
  std::string s = fmt::format("protocol {}: solver {}", st.protocol, ik::solver_kind_name(o.solver));
  if (o.solver == ik::SolverKind::lm) {
    s += fmt::format(" (the whole body at once, to the optimum), loss {}", ik::robust_loss_name(o.lm.loss));
    if (o.lm.loss != ik::RobustLoss::none) s += fmt::format(" {:g} cm", o.lm.loss_scale_m * 100.0);
    s += fmt::format(", rhythm {:g}", o.lm.rhythm_weight / ik::kRhythmMetresPerRadian);
  } else {
    s += fmt::format(" (chain by chain), convergence {}", ik::convergence_name(o.common.convergence));
    if (o.common.convergence == ik::Convergence::tolerance) s += fmt::format(" {:g} m", o.common.tolerance_m);
    if (o.solver == ik::SolverKind::dls) s += fmt::format(", rhythm {:g}", o.dls.rhythm_weight);
  }
  s += fmt::format(", start {}, placement {}\n", st.start, st.placement);
  return s;
}
}  // namespace

std::string format_outcome(const SolveOutcome& o, bool every_frame) {
  const report::SolveRecord rec = o.record();
  // In the order things happened: what ran, the cleaning, the frames, the summary, then how it
  // compares (truth, realism) and what was written.
  std::string s = settings_line(o.settings) + mocap::format_cleaning_summary(o.cleaning);
  if (every_frame || o.solution.frames.size() <= 50)
    s += report::format_frame_lines(rec, o.report);
  else
    s += "the 5 frames with the largest marker error (--verbose prints every frame):\n" +
         report::format_frame_lines(rec, o.report, 5);
  if (o.settings.smoothing) s += report::format_smoothing_line(*o.settings.smoothing);
  s += report::format_solve_summary(o.report) + report::format_chains_line(o.problem.plan) +
       report::format_truth_line(o.report) + report::format_realism_line(o.report) + o.exports.summary();
  if (!o.written.empty()) {
    s += "wrote " + o.written[0];
    for (std::size_t i = 1; i < o.written.size(); ++i) s += ", " + o.written[i];
    s += "\n";
  }
  return s;
}

}  // namespace rameno::pipeline
