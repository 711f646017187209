#pragma once
// The options of `rameno simulate` and how they become a pipeline::SimulationJob
// (pipeline/simulate.hpp), shared by the command-line tool and the Python module.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>

#include "rameno/pipeline/simulate.hpp"

namespace rameno::cli {

struct SimulateArgs {
  std::string motion, output, model = "default", rhythm = "combined";
  double height = 1.75, noise_mm = 1.0, sta = 1.0, rate = 200.0, sway_deg = 0.0;
  sim::ArtefactOptions artefact;  // the amplitudes --sta scales
  std::uint64_t seed = 1;
  std::size_t frames = 1400, gaps = 0;
  bool no_perturb = false, quiet = false, scapula_markers = false;
};

/// Registers every option of `rameno simulate` on `sub`; `output_required` is the command line's
/// -o (the Python module simulates into memory unless asked to write).
void add_simulate_options(CLI::App& sub, SimulateArgs& a, bool output_required = true);

/// The job the options describe; throws UsageError for a value the options do not allow.
pipeline::SimulationJob simulation_job(const SimulateArgs& a);

}  // namespace rameno::cli
