// rameno validate MOTION --static STATIC --hold-out A,B,… -o OUTDIR: calibrate on the static trial,
// solve the motion without the held-out markers, and judge the solve by them (docs/VALIDATION.md).
// The options are validate_options.hpp's; the work is the library's (pipeline/validate.hpp).
#include <iostream>
#include <memory>

#include "command.hpp"
#include "common.hpp"
#include "validate_options.hpp"
#include "rameno/pipeline/validate.hpp"

namespace rameno::cli {
namespace {

void run(const ValidateArgs& a) {
  const pipeline::ValidationJob job = validation_job(a);
  std::vector<Warning> warnings;
  ProgressBar bar("solving");
  auto outcome = pipeline::run_validation(job, warnings);
  bar.finish();
  if (!a.solve.quiet) print_warnings(warnings);
  if (!outcome.ok()) throw_error(outcome.error());
  std::cout << pipeline::format_outcome(*outcome);
}

const bool validate_registered = register_command(Command{
    "validate", "Judge a solve by markers it did not track: calibrate on the static trial, solve the motion without "
                "the held-out markers, report their distance from the model's Sites and, for the scapula's AA, TS and "
                "AI, the ISB scapular angles measured and solved, per 30 deg of humerothoracic elevation",
    [](CLI::App& sub) -> std::function<void()> {
      auto a = std::make_shared<ValidateArgs>();
      add_validate_options(sub, *a);
      return [a] { run(*a); };
    }});

}  // namespace
}  // namespace rameno::cli
