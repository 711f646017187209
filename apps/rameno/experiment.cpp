// rameno experiment TRIAL... [--protocol thesis] [--series all|9.1|…] -o OUTDIR: the thesis's
// chapter 9 protocol (SPEC §14, docs/EXPERIMENTS.md) on every trial, with posture realism. The
// runner and its files are the library's (pipeline/experiment.hpp, report/experiment.hpp).
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <thread>

#include "command.hpp"
#include "common.hpp"
#include "rameno/pipeline/experiment.hpp"

namespace rameno::cli {
namespace {

struct ExperimentArgs {
  std::vector<std::string> trials;
  std::string protocol = "thesis", series = "all", outdir, model = "subject", markers = "thesis", solver = "ccd";
  int threads = 0;
  bool quiet = false;
};

void run(const ExperimentArgs& a) {
  namespace fs = std::filesystem;
  if (a.protocol != "thesis") throw UsageError("--protocol: only \"thesis\" (chapter 9) is defined, not \"" + a.protocol + "\"");
  pipeline::ExperimentJob job;
  std::string why;
  const auto selected = eval::select_series(a.series, &why);
  if (!selected) throw UsageError("--series: " + why);
  job.series = *selected;
  const auto solver = ik::parse_solver_kind(a.solver);
  if (!solver) throw UsageError("--solver must be ccd, dls or jt, not \"" + a.solver + "\"");
  job.solver = *solver;
  job.threads = a.threads > 0 ? a.threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  job.trial_paths = a.trials;
  if (a.model != "subject") job.model_path = resolve_model_path(a.model);
  job.default_model_path = resolve_model_path("default");
  job.set_path = resolve_markerset_path(a.markers);
  job.joints_dir = (fs::path(data_dir()) / "joints").string();
  job.outdir = a.outdir;
  std::vector<Warning> warnings;
  auto res = pipeline::run_experiment(job, warnings, [&](const std::string& line) {
    if (!a.quiet) std::cerr << line << "\n";
  });
  if (!a.quiet) print_warnings(warnings);
  if (!res.ok()) throw_error(res.error());
  std::size_t configurations = 0;
  for (const auto* s : res->series) configurations += s->configurations.size();
  if (!a.quiet)
    std::cout << fmt::format("{} series, {} configurations, {} trial(s) in {:.1f} s; wrote {}, {} and {}/frames, {}/plots\n",
                             res->series.size(), configurations, res->trials.size(), res->wall_seconds,
                             (fs::path(a.outdir) / "tables.md").string(), (fs::path(a.outdir) / "results.json").string(),
                             a.outdir, a.outdir);
}

const bool experiment_registered = register_command(Command{
    "experiment", "Run the thesis's chapter 9 experiments on trials, with posture realism (docs/EXPERIMENTS.md)",
    [](CLI::App& sub) -> std::function<void()> {
      auto a = std::make_shared<ExperimentArgs>();
      sub.add_option("TRIAL", a->trials, "Marker trials (.tsv, .trc, .c3d); each is named by its file stem")->required();
      sub.add_option("--protocol", a->protocol, "The protocol: thesis (chapter 9, SPEC §14)")->capture_default_str();
      sub.add_option("--series", a->series,
                     "all, or a comma-separated list of 9.1 … 9.6, model1-9.1 … model2-9.3, model1, model2")
          ->capture_default_str();
      sub.add_option("--model", a->model,
                     "subject (TRIAL.subject.x3d when there is one, else the default humanoid), default, or a model file")
          ->capture_default_str();
      sub.add_option("--markers", a->markers, "Marker set file, or a bundled set: thesis, isb, thesis-scapula, ktk-wheelchair")->capture_default_str();
      sub.add_option("--solver", a->solver, "ccd (the thesis's), dls or jt (ik/dls.hpp)")->capture_default_str();
      sub.add_option("--threads", a->threads, "Frames solved in parallel (0: one per core)")
          ->check(CLI::Range(0, 1024))
          ->capture_default_str();
      sub.add_flag("--quiet", a->quiet, "No progress lines on stderr, no summary on stdout");
      sub.add_option("-o,--output", a->outdir, "Output folder (tables.md, results.json, frames/*.csv, plots/*.svg)")
          ->required();
      return [a] { run(*a); };
    }});

}  // namespace
}  // namespace rameno::cli
