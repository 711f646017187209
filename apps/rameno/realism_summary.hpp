#pragma once
// The posture-realism evaluation of `rameno solve` (eval/realism.hpp, docs/EXPERIMENTS.md):
// summary.json gains a "realism" block (io/realism_json.hpp), with errors against the truth too
// when TRIAL.truth.csv sits next to the trial.
#include <optional>
#include <string>
#include <vector>

#include "rameno/io/solve_report.hpp"
#include "rameno/mocap/ground_truth.hpp"

namespace rameno::cli {

/// The trial's truth file (TRIAL.truth.csv) read, when there is one and it reads; a file that
/// does not read is reported on stderr (unless quiet) and ignored.
std::optional<mocap::GroundTruth> load_truth_for(const std::string& trial_path, bool quiet);

/// Scores the solution and adds the "realism" block to outdir/summary.json (rewritten
/// atomically), printing one line. A model without the ISB landmarks gets "realism": null with the
/// reason, and nothing is printed.
void add_realism_to_summary(const std::string& trial_path, const std::string& outdir, const io::SolveRecord& record,
                            std::vector<std::string> inputs, bool quiet);

}  // namespace rameno::cli
