#include "realism_summary.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "rameno/eval/realism.hpp"
#include "rameno/io/realism_json.hpp"
#include "rameno/io/result.hpp"
#include "rameno/io/truth.hpp"
#include "rameno/math/angle.hpp"

namespace rameno::cli {

std::optional<mocap::GroundTruth> load_truth_for(const std::string& trial_path, bool quiet) {
  const std::string path = io::truth_path_for(trial_path);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return std::nullopt;
  auto truth = io::read_truth_csv(path);
  if (!truth.ok()) {
    if (!quiet) std::cerr << "warning: the truth file next to the trial cannot be read: " << truth.error().to_string() << "\n";
    return std::nullopt;
  }
  return std::move(truth).value();
}

void add_realism_to_summary(const std::string& trial_path, const std::string& outdir, const io::SolveRecord& r,
                            std::vector<std::string> inputs, bool quiet) {
  const std::string summary = (std::filesystem::path(outdir) / "summary.json").string();
  auto text = io::read_file_bytes(summary, std::uint64_t{1} << 30);
  if (!text.ok()) throw Failure(text.error().to_string());
  nlohmann::json j = nlohmann::json::parse(*text, nullptr, false);
  if (j.is_discarded()) throw Failure(summary + ": not the JSON just written");
  const auto truth = load_truth_for(trial_path, true);
  const eval::RealismOptions opt;
  std::string why;
  const auto rep = eval::evaluate_realism(r.skeleton, r.dofs, r.trial, r.solution, truth ? &*truth : nullptr, opt, &why);
  if (rep) {
    j["realism"] = io::realism_json(*rep, opt.slide_tolerance_m);
  } else {
    j["realism"] = nullptr;
    j["realism_unavailable"] = why;
  }
  if (truth) inputs.push_back(io::truth_path_for(trial_path));
  if (auto err = io::write_file_atomic(summary, j.dump(2) + "\n", inputs)) throw Failure(*err);
  if (quiet || !rep) return;
  const auto& s = rep->summary;
  auto deg = [](double v) { return math::rad_to_deg(v); };
  std::cout << fmt::format(
      "realism ({} frames, against the {} rhythm): scapula upward rotation {:.1f}, tilt {:.1f}, protraction {:.1f} deg "
      "RMS; TS {:.0f} mm, AI {:.0f} mm from the rhythm's; AI {:.0f}-{:.0f} mm from the spine ({} frames out of range)\n",
      s.frames, anatomy::rhythm_model_name(s.rhythm), deg(s.scapula_upward_rotation.rms), deg(s.scapula_posterior_tilt.rms),
      deg(s.scapula_protraction.rms), 1000 * s.ts_from_rhythm.rms, 1000 * s.ai_from_rhythm.rms, 1000 * s.ai_spine_min,
      1000 * s.ai_spine.max, s.ai_spine_out_of_range);
}

}  // namespace rameno::cli
