#include "solve_options.hpp"

#include <filesystem>
#include <iostream>
#include <system_error>

#include "command.hpp"
#include "common.hpp"

namespace rameno::cli {

void add_solve_options(CLI::App& sub, SolveArgs& a) {
  sub.add_option("TRIAL", a.trial, "Marker trial: Qualisys .tsv, OpenSim .trc or .c3d")->required();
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
  sub.add_option("--tolerance", a.tolerance, "With --convergence tolerance: every end effector within this distance, metres")->capture_default_str();
  sub.add_option("--max-iterations", a.max_iterations, "Iteration cap per chain and frame")->capture_default_str();
  sub.add_option("--frames", a.frames, "Frame numbers start:stop[:step], inclusive, e.g. 80:1200:10");
  sub.add_option("--start", a.start, "Each frame from the previous solution (previous: continuous curves) or from the rest pose (rest: the thesis, §9.1; frames independent, parallel with --threads)")
      ->capture_default_str();
  sub.add_option("--threads", a.threads, "Frames solved in parallel (with --start rest)")
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  sub.add_option("--exclude-markers", a.exclude, "Markers left out of the solve and reported for validation, A,B,…");
  sub.add_option("--placement", a.placement, "Root placement: rigid (least squares), robust (least squares, a root marker that disagrees with "
                  "the others by more than 3 cm left out when there are four or more), thesis (§7.3.2), none")
      ->capture_default_str();
  sub.add_option("--axes", a.axes, "Lab axes as model x,y,z, e.g. x,z,-y (default: the format's)");
  sub.add_flag("--strip-prefix", a.strip_prefix, "C3D: drop \"Subject:\" prefixes of marker labels");
  sub.add_flag("--keep-zero", a.keep_zero, "A marker at exactly 0 0 0 is a real point, not a gap");
  sub.add_flag("--quiet", a.quiet, "Do not print reader warnings");
  sub.add_flag("--verbose", a.verbose, "Print one line per frame (marker error RMS, max, worst marker)");
  sub.add_option("-o,--output", a.outdir, "Output folder (angles.csv, residuals.csv, summary.json)")->required();
  add_export_options(sub, a.exports);
  add_cleaning_options(sub, a.clean, false);
  sub.add_flag("--clean", a.clean.outliers, kCleanFlagHelp);
  add_solver_options(sub, a.solver);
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

pipeline::SolveJob solve_job(const SolveArgs& a) {
  pipeline::SolveJob job;
  job.trial_path = a.trial;
  job.model_path = resolve_model_path(a.model);
  job.set_path = resolve_markerset_path(a.markers);
  if (a.chains != "auto") job.chains_path = a.chains;
  job.joints_path = joints_path(a.stiffness);
  job.stiffness_name = a.stiffness;
  job.read = marker_file_options(a.strip_prefix, a.keep_zero, a.axes);
  job.outdir = a.outdir;

  ik::ProblemOptions& p = job.problem;
  p.effector_order = split_list(a.order);
  p.excluded_markers = split_list(a.exclude);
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
  if (o.start == ik::StartPose::previous && a.threads > 1) {
    if (!a.quiet) std::cerr << "warning: --threads needs --start rest (a warm start solves the frames in order); using 1 thread\n";
    o.threads = 1;
  }
  apply_solver_options(a.solver, o);
  job.cleaning = cleaning_options(a.clean);
  job.exports = export_options(a.exports, std::filesystem::path(a.trial).stem().string());
  return job;
}

}  // namespace rameno::cli
