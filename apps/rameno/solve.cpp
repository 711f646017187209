// rameno solve TRIAL --model MODEL --markers SET -o OUTDIR: joint angles from marker trajectories.
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "common.hpp"
#include "export_options.hpp"
#include "realism_summary.hpp"
#include "solve_setup.hpp"
#include "marker_cleaning.hpp"
#include "solver_options.hpp"
#include "truth_summary.hpp"
#include "rameno/anatomy/joint_model.hpp"
#include "rameno/anatomy/shoulder.hpp"
#include "rameno/io/joint_description.hpp"
#include "rameno/io/chain_file.hpp"
#include "rameno/io/marker_set.hpp"
#include "rameno/io/solve_report.hpp"
#include "rameno/ik/trial_solver.hpp"

namespace rameno::cli {
namespace {

struct SolveArgs {
  std::string trial, model = "default", markers = "thesis", chains = "auto", effectors = "least-squares";
  std::string order, frames, start = "previous", exclude, placement = "rigid", axes, outdir, limit_stage = "after";
  std::string stiffness = "none", limits = "auto";
  double tolerance = 0.02;
  int max_iterations = 1000;
  int threads = 1;
  bool strip_prefix = false, keep_zero = false, quiet = false, verbose = false;
  ExportArgs exports;  // --format, --reduce-*, --smooth… (export_options.hpp)
  CleaningArgs clean;  // --fill, --max-gap, --lowpass (marker_cleaning.hpp)
  SolverArgs solver;   // --solver, --rhythm, … (solver_options.hpp)
};

// parse_mode, build_joints, bind_markers, order_effectors: solve_setup.hpp (shared with experiment).

void run(const SolveArgs& a) {
  const io::ExportOptions exports = export_options(a.exports, std::filesystem::path(a.trial).stem().string());
  const io::MarkerFileOptions fopt = marker_file_options(a.strip_prefix, a.keep_zero, a.axes);
  std::optional<ik::FrameSelection> sel;
  if (!a.frames.empty()) {
    std::string why;
    sel = ik::FrameSelection::parse(a.frames, &why);
    if (!sel) throw UsageError("--frames: " + why);
  }
  if (a.tolerance <= 0) throw UsageError("--tolerance must be a positive distance in metres");
  if (a.max_iterations < 1) throw UsageError("--max-iterations must be at least 1");
  ik::TrialSolveOptions opt;
  opt.ccd.mode = parse_mode(a.effectors);
  opt.ccd.tolerance_m = a.tolerance;
  opt.ccd.max_iterations = a.max_iterations;
  opt.ccd.limit_stage = a.limit_stage == "before" ? ik::LimitStage::before_averaging : ik::LimitStage::after_averaging;
  opt.frames = sel;
  opt.threads = std::max(1, a.threads);
  if (a.start == "previous") opt.start = ik::StartPose::previous;
  else if (a.start != "rest") throw UsageError("--start must be rest or previous");
  if (a.start == "previous" && a.threads > 1) {
    if (!a.quiet) std::cerr << "warning: --threads needs --start rest (a warm start solves the frames in order); using 1 thread\n";
    opt.threads = 1;
  }
  ik::PlacementMethod placement = ik::PlacementMethod::rigid;
  if (a.placement == "thesis") placement = ik::PlacementMethod::thesis_pelvis;
  else if (a.placement == "none") placement = ik::PlacementMethod::none;
  else if (a.placement != "rigid") throw UsageError("--placement must be rigid, thesis or none");

  const std::string model_path = resolve_model_path(a.model);
  const std::string set_path = resolve_markerset_path(a.markers);
  const model::Skeleton skel = load_model(model_path, a.quiet);
  std::vector<io::Warning> warnings;
  auto set = io::load_marker_set(set_path, &warnings);
  if (!set.ok()) throw Failure(set.error().to_string());
  mocap::MarkerTrial trial = load_trial(a.trial, fopt, a.quiet);
  const JointModelChoice joints = build_joints(skel, a.stiffness, a.limits, a.quiet);
  const anatomy::DofModel& dofs = joints.built.dofs;
  apply_solver_options(a.solver, skel, model_path, opt);

  const io::MarkerBinding bound = io::resolve_marker_set(*set, skel, trial, &warnings);
  if (!a.quiet) print_warnings(warnings);
  // Gap filling (rigid: donors on the same segment, from the binding) and low-pass, before solving.
  const CleaningReport clean = clean_trial(trial, a.clean, rigid_groups_of(bound, skel), a.quiet);
  if (bound.markers.empty())
    throw Failure("no marker of " + a.trial + " matches the marker set " + set_path + " (is it the right set?)");

  std::vector<std::string> excluded_names = split_list(a.exclude);
  BoundMarkers bm = bind_markers(bound, excluded_names);
  std::vector<ik::MarkerBinding>& bindings = bm.bindings;
  const std::vector<std::size_t>& excluded_idx = bm.excluded_idx;
  const std::size_t tracked = bm.tracked;

  std::vector<ik::ChainSpec> specs;
  std::vector<model::JointId> bases;
  if (a.chains != "auto") {
    auto cf = io::read_chain_file(a.chains);
    if (!cf.ok()) throw Failure(cf.error().to_string());
    specs = cf->chains;
    for (const auto& b : cf->primary_bases) {
      const auto j = skel.find_joint(b);
      if (!j) throw Failure(a.chains + ": primary base \"" + b + "\" is not a joint of " + model_path);
      bases.push_back(*j);
    }
  }
  std::vector<ik::MarkerBinding> tracked_bindings(bindings.begin(), bindings.begin() + static_cast<std::ptrdiff_t>(tracked));
  if (specs.empty()) specs = ik::plan_chains(skel, dofs, tracked_bindings, bases);
  if (specs.empty()) throw Failure("no kinematic chain can be formed: no tracked marker is carried by a moving joint");
  if (placement != ik::PlacementMethod::none &&
      std::none_of(bindings.begin(), bindings.end(), [](const auto& b) { return b.root; })) {
    // Root markers the set names but the model has no Site for (technical markers, e.g. on a chair
    // or a pelvis cluster) are what calibration creates.
    std::string unsited;
    for (std::size_t e = 0; e < set->markers.size(); ++e) {
      const auto& m = set->markers[e];
      if (m.role == mocap::MarkerRole::root && !skel.find_site(m.site) && set->column_in(e, trial.marker_names))
        unsited += (unsited.empty() ? "" : ", ") + m.name;
    }
    if (!unsited.empty())
      throw Failure("the root markers " + unsited + " of " + set_path + " have no Site in " + model_path +
                    " (they are technical markers): place them with rameno calibrate STATIC_TRIAL --model " + model_path +
                    " --markers " + set_path + " -o SUBJECT.x3d, then solve with --model SUBJECT.x3d");
    throw Failure("the marker set marks no marker of this trial as a root marker; use --placement none, or a set whose "
                  "pelvis or thorax markers have \"role\": \"root\"");
  }
  // --order: each chain lists its effectors in that order, and is solved sequentially (§7.3.4).
  const auto keys = split_list(a.order);
  order_effectors(specs, keys);
  if (!keys.empty()) opt.ccd.mode = ik::MultiEffector::sequential;
  ik::Plan plan;
  try {
    plan = ik::make_plan(skel, dofs, bindings, specs, placement, trial.marker_names);
  } catch (const std::invalid_argument& e) {
    throw Failure(e.what());
  }

  ProgressBar bar("solving");
  const ik::TrialSolution sol =
      ik::solve_trial(skel, dofs, plan, trial, opt, [&](std::size_t d, std::size_t n) { bar.update(d, n); });
  bar.finish();
  if (sol.frames.empty()) throw Failure("the frame selection " + a.frames + " picks no frame of " + a.trial);

  io::SolveRecord rec{skel, dofs, plan, trial, sol, excluded_idx};
  rec.report_filled = clean.fill_requested();
  nlohmann::json settings = {{"model", model_path}, {"markers", set_path}, {"chains", a.chains}, {"effectors", a.effectors},
                             {"order", a.order}, {"tolerance_m", a.tolerance}, {"max_iterations", a.max_iterations},
                             {"frames", a.frames.empty() ? ":" : a.frames}, {"start", a.start}, {"threads", opt.threads},
                             {"placement", a.placement}, {"exclude_markers", excluded_names},
                             {"lab_axes", trial.lab_axes.to_string()}, {"stiffness", a.stiffness},
                             {"joints", joints.source}, {"limits", joints.built.limits ? "on" : "off"},
                             {"limits_option", a.limits}};
  settings["fill"] = fill_json(clean, trial);
  settings["lowpass"] = lowpass_json(clean);
  add_solver_settings(a.solver, opt, settings);
  std::vector<std::string> inputs{a.trial, model_path, set_path};
  if (joints.source.rfind("builtin:", 0) != 0) inputs.push_back(joints.source);
  if (wants_csv(exports)) {
    if (auto e = io::write_solve_outputs(a.outdir, rec, settings, inputs)) throw Failure(*e);
    add_truth_to_summary(a.trial, a.outdir, rec, settings, inputs, a.quiet);  // TRIAL.truth.csv, if any
    add_realism_to_summary(a.trial, a.outdir, rec, inputs, a.quiet);  // posture realism (eval/realism.hpp)
  }
  write_animation_outputs(a.outdir, rec, exports, inputs);
  if (a.verbose || sol.frames.size() <= 50) {
    std::cout << io::format_frame_lines(rec);
  } else {
    std::cout << "the 5 frames with the largest marker error (--verbose prints every frame):\n"
              << io::format_frame_lines(rec, 5);
  }
  std::cout << format_cleaning_summary(clean) << format_solve_summary(rec);
  std::cout << fmt::format("chains: ");
  for (std::size_t c = 0; c < plan.chains.size(); ++c) {
    std::cout << (c ? " -> " : "") << plan.chains[c].name << " [";
    for (std::size_t e = 0; e < plan.chains[c].effectors.size(); ++e)
      std::cout << (e ? "," : "") << plan.chains[c].effectors[e].label;
    std::cout << "]";
  }
  std::cout << "\n";
  const io::SolveStats st = io::solve_stats(rec);
  if (!sol.frames.empty() && std::none_of(sol.frames.begin(), sol.frames.end(), [](const ik::FrameResult& f) { return f.placed; }))
    throw Failure(fmt::format("{}: no frame could be solved: the root could not be placed in any frame (fewer than three "
                              "root markers measured that the model has Sites for); check --markers, --placement, or "
                              "place the subject's markers with rameno calibrate",
                              a.trial));
  if (st.median_marker_error_m > 0.03)
    std::cout << fmt::format("warning: the median marker error is {:.0f} mm: the model does not seem to match this subject "
                             "(scale it to the subject: rameno calibrate STATIC_TRIAL --model MODEL --markers SET -o "
                             "subject.x3d, then solve with --model subject.x3d, docs/CALIBRATION.md; or check --axes and "
                             "the marker set)\n",
                             st.median_marker_error_m * 1000);
  const std::filesystem::path out(a.outdir);
  if (wants_csv(exports))
    std::cout << fmt::format("wrote {}, {}, {}\n", (out / "angles.csv").string(), (out / "residuals.csv").string(),
                           (out / "summary.json").string());
}

const bool registered = register_command(Command{
    "solve", "Solve joint angles from a marker trial by inverse kinematics (CCD, thesis ch. 7, or damped least squares)",
    [](CLI::App& sub) -> std::function<void()> {
      auto a = std::make_shared<SolveArgs>();
      sub.add_option("TRIAL", a->trial, "Marker trial: Qualisys .tsv, OpenSim .trc or .c3d")->required();
      sub.add_option("--model", a->model, "H-Anim model file, or \"default\" (the bundled anatomical humanoid)")
          ->capture_default_str();
      sub.add_option("--markers", a->markers, "Marker set file, or a bundled set: thesis, isb, thesis-scapula, ktk-wheelchair")->capture_default_str();
      sub.add_option("--chains", a->chains, "auto (the thesis's hierarchy, §7.3.5) or a chain file (docs/CHAINS.md)")
          ->capture_default_str();
      sub.add_option("--effectors", a->effectors,
                     "Several end effectors on a chain (§7.3.4): averaging, sequential, state, least-squares")
          ->capture_default_str();
      sub.add_option("--order", a->order, "Sequential order of end effectors, e.g. EL,EM,D (implies sequential)");
      sub.add_option("--stiffness", a->stiffness,
                     "Shoulder model (thesis §8.3.8): none (anatomical frames and ranges only), model1 (limits and every "
                     "dependency of tables 8.1-8.11), model2 (GH-controlled dependencies, no limits), or a joint "
                     "description file (docs/SHOULDER.md)")
          ->capture_default_str();
      sub.add_option("--limits", a->limits,
                     "Rotation limits: auto (as the model says: on for model1, off for model2 and none), on, off")
          ->capture_default_str();
      sub.add_option("--limit-stage", a->limit_stage, "averaging: apply limits before or after averaging")
          ->capture_default_str();
      sub.add_option("--tolerance", a->tolerance, "Every end effector within this distance, metres")->capture_default_str();
      sub.add_option("--max-iterations", a->max_iterations, "Iteration cap per chain and frame")->capture_default_str();
      sub.add_option("--frames", a->frames, "Frame numbers start:stop[:step], inclusive, e.g. 80:1200:10");
      sub.add_option("--start", a->start, "Each frame from the previous solution (previous: continuous curves) or from the rest pose (rest: the thesis, §9.1; frames independent, parallel with --threads)")
          ->capture_default_str();
      sub.add_option("--threads", a->threads, "Frames solved in parallel (with --start rest)")
          ->check(CLI::Range(1, 1024))
          ->capture_default_str();
      sub.add_option("--exclude-markers", a->exclude, "Markers left out of the solve and reported for validation, A,B,…");
      sub.add_option("--placement", a->placement, "Root placement: rigid (least squares), thesis (§7.3.2), none")
          ->capture_default_str();
      sub.add_option("--axes", a->axes, "Lab axes as model x,y,z, e.g. x,z,-y (default: the format's)");
      sub.add_flag("--strip-prefix", a->strip_prefix, "C3D: drop \"Subject:\" prefixes of marker labels");
      sub.add_flag("--keep-zero", a->keep_zero, "A marker at exactly 0 0 0 is a real point, not a gap");
      sub.add_flag("--quiet", a->quiet, "Do not print reader warnings");
      sub.add_flag("--verbose", a->verbose, "Print one line per frame (marker error RMS, max, worst marker)");
      sub.add_option("-o,--output", a->outdir, "Output folder (angles.csv, residuals.csv, summary.json)")->required();
      add_export_options(sub, a->exports);
      add_cleaning_options(sub, a->clean, false);
      add_solver_options(sub, a->solver);
      return [a] { run(*a); };
    }});

}  // namespace
}  // namespace rameno::cli
