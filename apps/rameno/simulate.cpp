// rameno simulate MOTION -o TRIAL.tsv: a synthetic trial with known truth (docs/SIMULATOR.md).
// The options are simulate_options.hpp's; the work is the library's (pipeline/simulate.hpp).
#include <iostream>
#include <memory>

#include "command.hpp"
#include "common.hpp"
#include "simulate_options.hpp"
#include "rameno/pipeline/simulate.hpp"

namespace rameno::cli {
namespace {

void run(const SimulateArgs& a) {
  const pipeline::SimulationJob job = simulation_job(a);
  std::vector<Warning> warnings;
  auto outcome = pipeline::run_simulation(job, warnings);
  if (!a.quiet) print_warnings(warnings);
  if (!outcome.ok()) throw_error(outcome.error());
  if (!a.quiet) std::cout << pipeline::format_outcome(job, *outcome);
}

const bool simulate_registered = register_command(Command{
    "simulate", "Synthesise a trial with known joint angles and scapula positions (thesis §9.1 motions)",
    [](CLI::App& sub) -> std::function<void()> {
      auto a = std::make_shared<SimulateArgs>();
      add_simulate_options(sub, *a);
      return [a] { run(*a); };
    }});

}  // namespace
}  // namespace rameno::cli
