#include "solve_options.hpp"

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <system_error>

#include "command.hpp"
#include "common.hpp"

namespace rameno::cli {

bool SolveArgs::was_given(const std::string& option) const {
  return std::find(given.begin(), given.end(), option) != given.end();
}

void add_solve_options(CLI::App& sub, SolveArgs& a) {
  sub.add_option("TRIAL", a.trial, "Marker trial: Qualisys .tsv, OpenSim .trc or .c3d")->required();
  sub.add_option("--protocol", a.protocol,
                 "recommended: whole-body least squares to the optimum, warm start, shoulder rhythm, robust loss and "
                 "placement, markers cleaned and gaps filled (the defaults shown here); thesis: the thesis's protocol "
                 "(§9) — CCD over the chain hierarchy until every effector is within --tolerance (2 cm), at most 1000 "
                 "iterations, each frame from rest, markers as measured. Options given explicitly override either")
      ->capture_default_str();
  sub.add_option("--model", a.model, "H-Anim model file, or \"default\" (the bundled anatomical humanoid)")
      ->capture_default_str();
  sub.add_option("--markers", a.markers, "Marker set file, or a bundled set: thesis, isb, thesis-scapula, ktk-wheelchair")->capture_default_str();
  sub.add_option("--chains", a.chains, "auto (the thesis's hierarchy, §7.3.5) or a chain file (docs/CHAINS.md)")
      ->capture_default_str();
  sub.add_option("--effectors", a.effectors,
                 "Several end effectors on a chain (§7.3.4): averaging, sequential, state, least-squares")
      ->capture_default_str();
  sub.add_option("--order", a.order, "Sequential order of end effectors, e.g. EL,EM,D (implies sequential)");
  sub.add_option("--stiffness", a.stiffness,
                 "Shoulder model (thesis §8.3.8): none (anatomical frames and ranges only), model1 (limits and every "
                 "dependency of tables 8.1-8.11), model2 (GH-controlled dependencies, no limits), or a joint "
                 "description file (docs/SHOULDER.md)")
      ->capture_default_str();
  sub.add_option("--limits", a.limits,
                 "Rotation limits: auto (as the model says: on for model1, off for model2 and none), on, off")
      ->capture_default_str();
  sub.add_option("--limit-stage", a.limit_stage, "averaging: apply limits before or after averaging")
      ->capture_default_str();
  sub.add_option("--tolerance", a.tolerance, "The tolerance test's distance, metres (a warning above 0.1): every end effector within it (--convergence tolerance, --protocol "
                 "thesis; also where --solver lm's held chains, such as the spine, stop)")->capture_default_str();
  sub.add_option("--max-iterations", a.max_iterations, "Iteration cap per chain and frame")->capture_default_str();
  sub.add_option("--max-angular-velocity", a.max_angular_velocity,
                 "deg/s: a DOF of angles.csv turning faster than this between two solved frames flags the frame "
                 "\"jump\" in its quality column (raise it for throws)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub.add_option("--frames", a.frames, "Frame numbers start:stop[:step], inclusive, e.g. 80:1200:10");
  sub.add_option("--start", a.start, "Each frame from the previous solution (previous: continuous curves) or from the rest pose (rest: the thesis, §9.1; frames independent, parallel with --threads)")
      ->capture_default_str();
  sub.add_option("--chunk-frames", a.chunk_frames,
                 "--start previous: the trial in chunks of this many frames, each warm within itself from 25 frames "
                 "before it, solved in parallel with --threads and stitched where the paths meet; the answer does not "
                 "depend on --threads (0: one path through the whole trial)")
      ->capture_default_str();
  sub.add_option("--threads", a.threads, "Threads: frames in parallel with --start rest, chunks of frames with --start previous (--chunk-frames)")
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  sub.add_option("--decimals", a.decimals, "Decimals of the angles in angles.csv (degrees; 12 keeps every digit a solve "
                 "resolves)")
      ->check(CLI::Range(0, 17))
      ->capture_default_str();
  sub.add_option("--exclude-markers", a.exclude, "Markers left out of the solve and reported for validation, A,B,…");
  sub.add_option("--placement", a.placement, "Root placement: rigid (least squares), robust (least squares, a root marker that disagrees with "
                  "the others by more than 3 cm left out when there are four or more), thesis (§7.3.2), none")
      ->capture_default_str();
  sub.add_option("--axes", a.axes, "Lab axes as model x,y,z, e.g. x,z,-y (default: the format's)");
  sub.add_flag("--strip-prefix", a.strip_prefix, "C3D: drop \"Subject:\" prefixes of marker labels");
  sub.add_flag("--keep-zero", a.keep_zero, "A marker at exactly 0 0 0 is a real point, not a gap");
  sub.add_flag("--strict", a.strict,
               "Refuse (exit 1) a marker-set entry that drives no effector — its Site missing from the model or its "
               "marker from the trial — instead of warning and solving without it");
  sub.add_flag("--quiet", a.quiet, "Do not print warnings (summary.json and --log-json keep them)");
  sub.add_flag("--verbose", a.verbose, "Print one line per frame (marker error RMS, max, worst marker)");
  sub.add_option("-o,--output", a.outdir, "Output folder (angles.csv, residuals.csv, summary.json)")->required();
  add_export_options(sub, a.exports);
  add_cleaning_options(sub, a.clean, false);
  sub.add_flag("--clean", a.clean.outliers, std::string(kCleanFlagHelp) + ". On by default (--protocol thesis: off)");
  sub.add_flag("--no-clean", a.no_clean, "Use the markers as measured: no outlier detection (gaps are still filled unless --fill none)");
  add_solver_options(sub, a.solver);
  sub.add_flag("--rts", a.rts,
               "Smooth the solved motion over time: a Kalman filter and Rauch-Tung-Striebel smoother of every "
               "joint's rotation (one- and two-DOF joints: each angle) and of the root placement, the noise of each "
               "estimated from the trial by maximum likelihood; frames without data between measured ones bridged, "
               "the angles kept within the limits. angles.csv, residuals.csv (the smoothed motion's marker errors), "
               "the truth errors and every export then describe the smoothed motion; summary.json's convergence stays "
               "the solver's (docs/SOLVERS.md). Unlike --smooth, a Butterworth of fixed cut-off applied to the exported "
               "animation files only, it adapts to each joint's noise and motion and changes the solution itself");
  sub.add_option("--rts-model", a.rts_model,
                 "--rts state model: cv (constant velocity, white acceleration), ca (constant acceleration, white "
                 "jerk), or auto (for each series, the more likely of the two)")
      ->capture_default_str();
  sub.parse_complete_callback([&a, &sub] {
    a.given.clear();
    for (const CLI::Option* o : sub.get_options())
      if (o->count() > 0) a.given.push_back(o->get_name());
  });
}

namespace {

// --stiffness: none (rameno's default joint model), model1, model2 (the bundled files) or a file.
std::string joints_path(const std::string& stiffness) {
  if (stiffness == "none") return {};
  if (stiffness == "model1" || stiffness == "model2")
    return (std::filesystem::path(data_dir()) / "joints" / ("shoulder-" + stiffness + ".xml")).string();
  std::error_code ec;
  if (!std::filesystem::exists(stiffness, ec) && stiffness.find('/') == std::string::npos &&
      stiffness.find('.') == std::string::npos)
    throw UsageError("--stiffness: \"" + stiffness + "\" is none, model1, model2 or a joint description file "
                     "(docs/SHOULDER.md); no such file");
  return stiffness;
}

template <class E>
E parse_choice(std::optional<E> parsed, const char* option, const std::string& value, const char* choices) {
  if (!parsed) throw UsageError(std::string(option) + " must be " + choices + ", not \"" + value + "\"");
  return *parsed;
}

}  // namespace

// The protocol's settings for every option of it the command line did not give (SolveArgs' own
// defaults are the recommended protocol's), and the rhythm weight that suits the solver.
SolveArgs with_protocol(const SolveArgs& given, pipeline::Protocol p) {
  SolveArgs a = given;
  auto unless = [&](const char* option, auto& field, const auto& value) {
    if (!a.was_given(option)) field = value;
  };
  if (p == pipeline::Protocol::thesis) {
    unless("--solver", a.solver.solver, std::string("ccd"));
    unless("--convergence", a.solver.convergence, std::string("tolerance"));
    unless("--loss", a.solver.loss, std::string("none"));
    unless("--start", a.start, std::string("rest"));
    unless("--clean", a.clean.outliers, false);
    unless("--fill", a.clean.fill, std::string("none"));
  }
  // --rhythm not given: the protocol's for lm (recommended 1, thesis 0), the README's 0.2 for dls
  // under the recommended protocol, none for the solvers that have no place for it.
  const double lm_rhythm = p == pipeline::Protocol::thesis ? 0.0 : 1.0;
  const double dls_rhythm = p == pipeline::Protocol::thesis ? 0.0 : 0.2;
  unless("--rhythm", a.solver.rhythm,
         a.solver.solver == "lm" ? lm_rhythm : a.solver.solver == "dls" ? dls_rhythm : 0.0);
  return a;
}

pipeline::SolveJob solve_job(const SolveArgs& given) {
  const auto protocol = pipeline::parse_protocol(given.protocol);
  if (!protocol) throw UsageError("--protocol must be recommended or thesis, not \"" + given.protocol + "\"");
  if (given.was_given("--clean") && given.was_given("--no-clean")) throw UsageError("--clean and --no-clean contradict each other");
  SolveArgs a = with_protocol(given, *protocol);
  if (a.solver.solver == "lm") {
    if (given.was_given("--convergence") && a.solver.convergence == "tolerance")
      throw UsageError("--convergence tolerance is a test of the chain solvers (--solver ccd, dls or jt); --solver lm "
                       "always stops at the least-squares optimum");
    if (a.solver.convergence == "tolerance") a.solver.convergence = "optimality";  // the thesis protocol's, for lm
  } else {
    for (const char* o : {"--loss", "--loss-scale", "--temporal-weight"})
      if (given.was_given(o))
        throw UsageError(std::string(o) + " is an option of --solver lm (the whole-body solve), not of --solver " +
                         a.solver.solver);
  }
  if (a.no_clean) a.clean.outliers = false;
  pipeline::SolveJob job;
  job.set_protocol(*protocol);
  job.rhythm_if_available = !a.was_given("--rhythm");
  job.trial_path = a.trial;
  job.model_path = resolve_model_path(a.model);
  job.set_path = resolve_markerset_path(a.markers);
  if (a.chains != "auto") job.chains_path = a.chains;
  job.joints_path = joints_path(a.stiffness);
  job.stiffness_name = a.stiffness;
  job.read = marker_file_options(a.strip_prefix, a.keep_zero, a.axes);
  job.outdir = a.outdir;
  job.angle_decimals = a.decimals;
  job.max_angular_velocity_deg_s = a.max_angular_velocity;

  ik::ProblemOptions& p = job.problem;
  p.effector_order = split_list(a.order);
  p.excluded_markers = split_list(a.exclude);
  p.strict = a.strict;
  p.placement = parse_choice(ik::parse_placement_method(a.placement), "--placement", a.placement, "rigid, robust, thesis or none");
  if (a.limits == "on") p.joints.limits = true;
  else if (a.limits == "off") p.joints.limits = false;
  else if (a.limits != "auto") throw UsageError("--limits must be auto, on or off, not \"" + a.limits + "\"");

  ik::TrialSolveOptions& o = job.solve;
  o.ccd.mode = parse_choice(ik::parse_multi_effector(a.effectors), "--effectors", a.effectors,
                            "averaging, sequential, state or least-squares");
  // --order: each chain lists its effectors in that order and is solved sequentially (§7.3.4).
  if (!p.effector_order.empty()) {
    if (o.ccd.mode != ik::MultiEffector::sequential && a.effectors != "least-squares")
      throw UsageError("--order solves the end effectors sequentially; it does not go with --effectors " + a.effectors);
    o.ccd.mode = ik::MultiEffector::sequential;
  }
  if (a.tolerance <= 0) throw UsageError("--tolerance must be a positive distance in metres");
  if (a.max_iterations < 1) throw UsageError("--max-iterations must be at least 1");
  o.common.tolerance_m = a.tolerance;
  o.common.max_iterations = a.max_iterations;
  if (a.limit_stage != "before" && a.limit_stage != "after")
    throw UsageError("--limit-stage must be before or after, not \"" + a.limit_stage + "\"");
  o.ccd.limit_stage = a.limit_stage == "before" ? ik::LimitStage::before_averaging : ik::LimitStage::after_averaging;
  if (!a.frames.empty()) {
    std::string why;
    o.frames = ik::FrameSelection::parse(a.frames, &why);
    if (!o.frames) throw UsageError("--frames: " + why);
    job.frames_text = a.frames;
  }
  o.start = parse_choice(ik::parse_start_pose(a.start), "--start", a.start, "rest or previous");
  o.threads = std::max(1, a.threads);
  o.chunk_frames = a.chunk_frames;
  apply_solver_options(a.solver, o);
  if (a.rts) {
    ik::TrialSmoothingOptions& sm = job.smoothing.emplace();
    if (a.rts_model != "auto")
      sm.model = parse_choice(math::parse_kalman_model(a.rts_model), "--rts-model", a.rts_model, "auto, cv or ca");
  } else if (a.rts_model != "auto") {
    throw UsageError("--rts-model chooses the model of --rts; add --rts");
  }
  job.cleaning = cleaning_options(a.clean);
  job.exports = export_options(a.exports, std::filesystem::path(a.trial).stem().string());
  return job;
}

}  // namespace rameno::cli
