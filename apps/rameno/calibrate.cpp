// rameno calibrate STATIC --model MODEL --markers SET [--functional TRIAL[:joint]] -o SUBJECT.x3d:
// the model scaled to the subject, its markers placed, joint centres fitted (docs/CALIBRATION.md).
// The work is the library's calibration pipeline (pipeline/calibrate.hpp: read, probe, calibrate,
// write the subject model and its report).
#include <iostream>
#include <memory>

#include "command.hpp"
#include "common.hpp"
#include "calibrate_options.hpp"
#include "rameno/pipeline/calibrate.hpp"

namespace rameno::cli {
namespace {

void run(const CalibrateArgs& a) {
  std::vector<Warning> warnings;
  auto outcome = pipeline::run_calibration(calibration_job(a), warnings);
  if (!a.quiet) print_warnings(warnings);
  if (!outcome.ok()) throw_error(outcome.error());
  if (a.quiet) return;
  std::cout << pipeline::format_outcome(*outcome);
  print_warnings(outcome->calibration.warnings, outcome->reports.json);
}

const bool calibrate_registered = register_command(Command{
    "calibrate", "Scale the humanoid to a subject from a static trial, place its markers, fit joint centres",
    [](CLI::App& sub) -> std::function<void()> {
      auto a = std::make_shared<CalibrateArgs>();
      add_calibrate_options(sub, *a);
      return [a] { run(*a); };
    }});

}  // namespace
}  // namespace rameno::cli
