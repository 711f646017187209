#pragma once
/// \file
/// The files of `rameno experiment` (the thesis's chapter 9 protocol, docs/EXPERIMENTS.md):
/// tables.md (ours beside the thesis's, then realism), results.json, one CSV of per-frame results
/// per configuration (frames/SERIES-CONFIGURATION.csv) and one SVG plot of iterations against frame
/// number per trial and series (plots/TRIAL-SERIES.svg, §9.3.1). The runs themselves come from the
/// experiment pipeline (pipeline/experiment.hpp).

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "rameno/core/result.hpp"
#include "rameno/eval/experiment.hpp"
#include "rameno/eval/realism.hpp"
#include "rameno/ik/dls.hpp"
#include "rameno/ik/trial_solver.hpp"

namespace rameno::report {

/// The outcome of one configuration on one trial.
struct ExperimentRun {
  eval::Cell cell;
  std::vector<ik::FrameResult> frames;
  std::vector<double> residual_m;      ///< per frame, the chain's largest end-effector distance
  std::optional<eval::RealismReport> realism;
  double solve_seconds = 0.0;
};

struct ExperimentTrial {
  std::string name;                    ///< the file stem: tables and thesis cells name trials so
  std::string path, model_path;
  std::optional<std::string> truth_path;
  std::size_t frames_selected = 0;
};

struct ExperimentResults {
  std::vector<ExperimentTrial> trials;
  std::vector<const eval::Series*> series;
  /// runs[s][c][t]: series s, its configuration c, trial t.
  std::vector<std::vector<std::vector<ExperimentRun>>> runs;
  ik::SolverKind solver = ik::SolverKind::ccd;
  std::string markers_path;
  int threads = 1;
  double wall_seconds = 0.0;
};

/// "1.8 (1–3) · 12/30/4° · 10/22 mm": realism cell of tables.md ("-" without realism).
[[nodiscard]] std::string realism_cell(const ExperimentRun& run);

/// Writes every file into `outdir` (frames/ and plots/ created), atomically, never over `inputs`.
Result<void> write_experiment(const std::string& outdir, const ExperimentResults& results,
                              const std::vector<std::string>& inputs);

}  // namespace rameno::report
