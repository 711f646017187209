#pragma once
/// \file
/// One simulated trial — what `rameno simulate` runs (docs/SIMULATOR.md), and the Python module's
/// rameno.simulate: a subject made from the base humanoid (sim/subject.hpp), a motion performed by
/// it with marker noise, soft-tissue artefact and gaps (sim/simulate.hpp), its truth in the DOF
/// model `rameno solve` builds; written, when an output is named, as TRIAL.tsv (Qualisys TSV),
/// TRIAL.truth.csv and TRIAL.subject.x3d, each atomically.

#include <string>
#include <vector>

#include "rameno/core/result.hpp"
#include "rameno/model/skeleton.hpp"
#include "rameno/sim/simulate.hpp"
#include "rameno/sim/subject.hpp"

namespace rameno::pipeline {

struct SimulationJob {
  /// ABD, FLX, EX, IN, SCAPTION, STATIC, CIRCUMDUCTION, ELBOWFLEX (sim::parse_motion), or
  /// curves:FILE (io/motion_curves.hpp).
  std::string motion;
  std::string model_path;            ///< the base humanoid
  std::string model_label;           ///< how the user named it ("default" or the file), for the truth's metadata
  sim::SubjectOptions subject;
  sim::SimulationOptions options;
  double noise_mm = 1.0, sta = 1.0;  ///< as given, for the truth's metadata
  std::string output;                ///< TRIAL.tsv; empty: nothing is written
};

struct SimulationOutcome {
  sim::SimulatedTrial simulated;     ///< the markers (model space, lab_axes to write them) and the truth
  model::Skeleton subject;
  std::string motion_name;           ///< the motion's name (the curves' file name for curves:FILE)
  std::vector<std::string> written;  ///< TRIAL.tsv, TRIAL.truth.csv, TRIAL.subject.x3d when written
};

/// Runs the job. Fails for an unknown motion (an argument error), a model or curves file that cannot
/// be read, a model the simulator cannot pose, and a file that cannot be written.
Result<SimulationOutcome> run_simulation(const SimulationJob& job, std::vector<Warning>& warnings);

/// "simulated ABD: 1400 frames at 200 Hz, 11 markers; …" and the files written.
[[nodiscard]] std::string format_outcome(const SimulationJob& job, const SimulationOutcome& outcome);

}  // namespace rameno::pipeline
