#include "rameno/pipeline/experiment.hpp"

#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>

#include "rameno/anatomy/shoulder.hpp"
#include "rameno/eval/realism.hpp"
#include "rameno/ik/problem.hpp"
#include "rameno/io/hanim.hpp"
#include "rameno/io/joint_description.hpp"
#include "rameno/io/marker_file.hpp"
#include "rameno/io/marker_set.hpp"
#include "rameno/io/result.hpp"
#include "rameno/io/truth.hpp"

namespace rameno::pipeline {

namespace {

namespace fs = std::filesystem;

// A trial and what is fixed for it: the model, its truth, the joint models by "stiffness/limits".
struct TrialData {
  report::ExperimentTrial info;
  model::Skeleton skeleton;
  mocap::MarkerTrial trial;
  std::optional<sim::GroundTruth> truth;
  std::map<std::string, anatomy::JointModelSet> joints;
};

Result<TrialData> load_trial_data(const ExperimentJob& job, const std::string& path, std::vector<Warning>& warnings) {
  TrialData td;
  td.info.name = fs::path(path).stem().string();
  td.info.path = path;
  std::error_code ec;
  const std::string subject = io::subject_path_for(path);
  td.info.model_path = !job.model_path.empty()               ? job.model_path
                       : fs::is_regular_file(subject, ec) ? subject
                                                          : job.default_model_path;
  auto skel = io::read_hanim(td.info.model_path);
  if (!skel.ok()) return skel.error();
  td.skeleton = std::move(skel).value();
  auto trial = io::read_marker_file(path, {}, &warnings);
  if (!trial.ok()) return trial.error();
  td.trial = std::move(trial).value();
  const std::string truth_path = io::truth_path_for(path);
  if (fs::is_regular_file(truth_path, ec)) {
    auto truth = io::read_truth_csv(truth_path);
    if (truth.ok()) {
      td.truth = std::move(truth).value();
      td.info.truth_path = truth_path;
    } else {
      warnings.push_back(warning("the truth file next to the trial cannot be read: " + truth.error().to_string()));
    }
  }
  td.info.frames_selected = eval::thesis_frames().pick(td.trial).size();
  return td;
}

// The series' joint model for a trial's skeleton (as `rameno solve --stiffness S --limits L`).
Result<const anatomy::JointModelSet*> joints_for(const ExperimentJob& job, TrialData& td, const eval::Series& s) {
  const std::string name(anatomy::to_string(s.stiffness));
  auto it = td.joints.find(name);
  if (it == td.joints.end()) {
    anatomy::JointModelSet set;
    if (s.stiffness == anatomy::ShoulderModel::none) {
      set = anatomy::default_joint_model_set(td.skeleton);
    } else {
      auto r = io::read_joint_description((fs::path(job.joints_dir) / ("shoulder-" + name + ".xml")).string());
      if (!r.ok()) return r.error();
      set = std::move(r).value();
    }
    it = td.joints.emplace(name, std::move(set)).first;
  }
  return &it->second;
}

Result<report::ExperimentRun> run_configuration(const ExperimentJob& job, TrialData& td, const mocap::MarkerSet& set,
                                                const eval::Series& s, const eval::Configuration& conf) {
  auto joints = joints_for(job, td, s);
  if (!joints.ok()) return joints.error();
  ik::ProblemOptions po;
  ik::ChainSpec spec;
  spec.name = "shoulder";
  for (auto j : eval::kThesisChainJoints) spec.joints.emplace_back(j);
  spec.effectors = conf.effectors;
  po.chains = {spec};
  po.joints.limits = s.limits;
  po.model_name = td.info.model_path;
  po.set_name = set.source_path;
  auto problem = ik::make_solve_problem(td.skeleton, set, td.trial, **joints, po);
  if (!problem.ok()) {
    ParseError e = problem.error();
    if (e.file.empty()) e.file = td.info.path;
    return e;
  }
  ik::TrialSolveOptions opt;
  opt.common.convergence = ik::Convergence::tolerance;  // the thesis's test, as its tables count frames
  opt.common.tolerance_m = eval::kThesisTolerance_m;
  opt.common.max_iterations = eval::kThesisMaxIterations;
  opt.ccd.mode = s.mode;
  opt.solver = job.solver;
  opt.frames = eval::thesis_frames();
  opt.threads = job.threads;
  opt.start = ik::StartPose::rest;
  const ik::TrialSolution sol = ik::solve_trial(*problem, opt);
  report::ExperimentRun r;
  r.frames = sol.frames;
  r.solve_seconds = sol.solve_seconds;
  std::vector<eval::FrameOutcome> outcomes;
  for (std::size_t f = 0; f < sol.frames.size(); ++f) {
    outcomes.push_back({sol.frames[f].iterations, sol.frames[f].converged});
    r.residual_m.push_back(sol.chain_count ? sol.chain_reports[f * sol.chain_count].max_residual_m()
                                           : std::numeric_limits<double>::quiet_NaN());
  }
  r.cell = eval::make_cell(outcomes);
  r.realism = eval::evaluate_realism(problem->skeleton, problem->dofs(), problem->trial, sol, td.truth ? &*td.truth : nullptr);
  return r;
}

}  // namespace

Result<report::ExperimentResults> run_experiment(const ExperimentJob& job, std::vector<Warning>& warnings,
                                                 const ExperimentProgress& progress) {
  const auto t_start = std::chrono::steady_clock::now();
  // An output folder that cannot be made fails now, not after the experiment.
  if (const std::string why = io::folder_problem(job.outdir); !why.empty())
    return ParseError{job.outdir, 0, 0, {}, "cannot create the output folder: " + why};
  auto set = io::load_marker_set(job.set_path, &warnings);
  if (!set.ok()) return set.error();
  report::ExperimentResults res;
  res.series = job.series;
  res.solver = job.solver;
  res.markers_path = job.set_path;
  res.threads = job.threads;
  std::vector<TrialData> trials;
  std::vector<std::string> inputs{job.set_path};
  for (const auto& path : job.trial_paths) {
    auto td = load_trial_data(job, path, warnings);
    if (!td.ok()) return td.error();
    for (const auto& other : trials)
      if (other.info.name == td->info.name)
        return argument_error("two trials are named " + td->info.name + " (trials are named by file stem)");
    inputs.insert(inputs.end(), {td->info.path, td->info.model_path});
    if (td->info.truth_path) inputs.push_back(*td->info.truth_path);
    res.trials.push_back(td->info);
    trials.push_back(std::move(td).value());
  }
  std::size_t total = 0, done = 0;
  for (const auto* s : job.series) total += s->configurations.size();
  for (const eval::Series* s : job.series) {
    auto& runs = res.runs.emplace_back(s->configurations.size(), std::vector<report::ExperimentRun>(trials.size()));
    for (std::size_t c = 0; c < s->configurations.size(); ++c) {
      std::string line = fmt::format("[{}/{}] {} {}:", ++done, total, s->id, s->configurations[c].name);
      for (std::size_t t = 0; t < trials.size(); ++t) {
        auto r = run_configuration(job, trials[t], *set, *s, s->configurations[c]);
        if (!r.ok()) return r.error();
        runs[c][t] = std::move(r).value();
        line += fmt::format("  {} {}", trials[t].info.name, eval::format_cell(runs[c][t].cell));
      }
      if (progress) progress(line);
    }
  }
  res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  if (auto e = report::write_experiment(job.outdir, res, inputs); !e) return e.error();
  return res;
}

}  // namespace rameno::pipeline
