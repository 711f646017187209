#pragma once
/// \file
/// The thesis's chapter 9 protocol (SPEC §14, docs/EXPERIMENTS.md) on a set of trials, from files
/// to files — what `rameno experiment` runs: every configuration of every selected series solved
/// on every trial (chain SC–AC–GH, frames 80:1200:10 from the rest pose), each through the solve
/// problem of ik/problem.hpp, with posture realism; then the tables, CSVs and plots of
/// report/experiment.hpp.

#include <functional>
#include <string>
#include <vector>

#include "rameno/core/result.hpp"
#include "rameno/eval/experiment.hpp"
#include "rameno/ik/dls.hpp"
#include "rameno/report/experiment.hpp"

namespace rameno::pipeline {

struct ExperimentJob {
  std::vector<std::string> trial_paths;  ///< named by file stem, which must differ
  /// One model for every trial; empty: each trial's subject model (TRIAL.subject.x3d) where there
  /// is one, else `default_model_path`.
  std::string model_path;
  std::string default_model_path;
  std::string set_path;
  /// The bundled joint descriptions: data/joints (shoulder-model1.xml, shoulder-model2.xml).
  std::string joints_dir;
  std::vector<const eval::Series*> series;
  ik::SolverKind solver = ik::SolverKind::ccd;
  int threads = 1;
  std::string outdir;
};

/// Called after each configuration with a line for people ("[3/12] 9.2 ELEMD:  ABD 1.8 (1–3) …").
using ExperimentProgress = std::function<void(const std::string&)>;

/// Runs every configuration and writes the results. Reader warnings go to `warnings`.
Result<report::ExperimentResults> run_experiment(const ExperimentJob& job, std::vector<Warning>& warnings,
                                                 const ExperimentProgress& progress = {});

}  // namespace rameno::pipeline
