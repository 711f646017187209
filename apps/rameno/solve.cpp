// rameno solve TRIAL --model MODEL --markers SET -o OUTDIR: joint angles from marker trajectories.
// The options are solve_options.hpp's; the work is the library's one solve pipeline
// (pipeline/solve.hpp: read, assemble the problem, clean, solve, report, write).
#include <iostream>
#include <memory>

#include "command.hpp"
#include "common.hpp"
#include "solve_options.hpp"
#include "rameno/pipeline/solve.hpp"

namespace rameno::cli {
namespace {

void run(const SolveArgs& a) {
  const pipeline::SolveJob job = solve_job(a);
  std::vector<Warning> warnings;
  ProgressBar bar("solving");
  auto outcome = pipeline::run_solve(job, warnings, [&](std::size_t d, std::size_t n) { bar.update(d, n); });
  bar.finish();
  const bool summary = outcome.ok() && !outcome->written.empty();
  if (!a.quiet) print_warnings(warnings, 10, summary ? outcome->written.back() : std::string());
  else for (const auto& w : warnings) run_log().record("warning", w.message, w.file, w.line);
  if (!outcome.ok()) throw_error(outcome.error());
  std::cout << pipeline::format_outcome(*outcome, a.verbose || run_log().level >= LogLevel::debug);
}

const bool solve_registered = register_command(Command{
    "solve", "Solve joint angles from a marker trial by inverse kinematics: by default the whole body as one least-squares problem "
    "per frame, to the optimum, with the markers cleaned first; --protocol thesis for the thesis's CCD (ch. 7, §9)",
    [](CLI::App& sub) -> std::function<void()> {
      auto a = std::make_shared<SolveArgs>();
      add_solve_options(sub, *a);
      return [a] { run(*a); };
    }});

}  // namespace
}  // namespace rameno::cli
