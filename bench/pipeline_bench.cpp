// The whole solve pipeline on the bundled 1400-frame abduction, as `rameno solve` runs it with its
// defaults and as the Python module's rameno.solve does (read, assemble, clean, solve, report), but
// writing nothing: the C++ side of the Python overhead benchmark (bench/python_overhead.py).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <stdexcept>

#include "rameno/pipeline/solve.hpp"

namespace {

void BM_PipelineSolve_ABD(benchmark::State& state) {
  namespace fs = std::filesystem;
  const fs::path data(RAMENO_DATA_DIR);
  rameno::pipeline::SolveJob job;
  job.trial_path = (data / "trials" / "synthetic" / "ABD.tsv").string();
  job.model_path = (data / "models" / "rameno-humanoid.x3d").string();
  job.set_path = (data / "markersets" / "thesis.json").string();
  job.exports.title = "ABD";
  std::size_t frames = 0;
  for (auto _ : state) {
    std::vector<rameno::Warning> warnings;
    auto outcome = rameno::pipeline::run_solve(job, warnings);
    if (!outcome.ok()) throw std::runtime_error(outcome.error().to_string());
    frames = outcome->solution.frames.size();
    benchmark::DoNotOptimize(outcome->solution.q.data());
  }
  state.counters["frames"] = static_cast<double>(frames);
  state.counters["frames_per_second"] =
      benchmark::Counter(static_cast<double>(frames) * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PipelineSolve_ABD)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
