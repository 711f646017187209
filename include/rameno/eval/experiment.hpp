#pragma once
/// \file
/// The thesis's experiments (chapter 9, SPEC §14) as data: the series of end-effector
/// configurations, the frame selection, the cells of its tables (`mean (min–max)`, `mean (min–N)
/// failed`) and the thesis's own values for comparison. `rameno experiment` runs them
/// (apps/rameno/experiment.cpp, docs/EXPERIMENTS.md).
///
/// Protocol (§9.2.1): chain SC–AC–GH (r_sternoclavicular, r_acromioclavicular, r_shoulder) with the
/// end effectors D (r_deltoid), EL (r_elbow_lat), EM (r_elbow_med); every EE within 2 cm; at most
/// 1000 iterations; every 10th frame from 80 to 1200 (113 frames); each frame from the rest pose.

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "rameno/anatomy/shoulder.hpp"
#include "rameno/ik/ccd.hpp"
#include "rameno/ik/trial_solver.hpp"

namespace rameno::eval {

/// The joints of the thesis's shoulder chain, and the tolerance, cap and frames of its protocol.
inline constexpr std::string_view kThesisChainJoints[3] = {"r_sternoclavicular", "r_acromioclavicular", "r_shoulder"};
inline constexpr double kThesisTolerance_m = 0.02;
inline constexpr int kThesisMaxIterations = 1000;
inline constexpr std::string_view kThesisFrames = "80:1200:10";

/// Every 10th frame from 80 to 1200, inclusive.
[[nodiscard]] ik::FrameSelection thesis_frames();

/// One row of a table: the end effectors in their order (ELEMD = EL, EM, D).
struct Configuration {
  std::string name;                    ///< "ELEMD"
  std::vector<std::string> effectors;  ///< {"EL", "EM", "D"}
};

/// One table: a method, rotation limits on or off, a shoulder model (§8.3.8), its rows.
struct Series {
  std::string id;                ///< "9.1" … "9.6", "model1-9.1" … "model2-9.3"
  std::string title;
  ik::MultiEffector mode = ik::MultiEffector::averaging;
  std::string method;            ///< "single", "averaging", "sequential"
  /// The joint model (as `rameno solve --stiffness`): none is rameno's default joint model.
  anatomy::ShoulderModel stiffness = anatomy::ShoulderModel::none;
  /// Rotation limits on or off; nullopt: as the shoulder model says (`rameno solve --limits auto`).
  std::optional<bool> limits = false;
  std::vector<Configuration> configurations;
  /// The thesis table with the same rows and numbers ("9.1" …), empty when the thesis printed none.
  std::string thesis_table;
  std::string note;              ///< what the thesis says instead of a table (§9.3.2), if anything
};

/// The twelve series: 9.1 single EE, 9.2 averaging, 9.3 sequential (no limits); 9.4–9.6 the same
/// with rotation limits; model1-9.x and model2-9.x the same rows with the two stiffness models of
/// §9.3.2 (model 1 keeps its limits, model 2 has none but GH's range).
[[nodiscard]] const std::vector<Series>& thesis_series();

/// "on", "off" or "auto" (nullopt), as results.json and `rameno solve --limits` spell a limits choice.
[[nodiscard]] std::string_view limits_name(std::optional<bool> limits);

/// Selects series by a comma-separated list of ids or "all"; an id that is a prefix followed by
/// "-" ("model1") selects every series it starts. nullopt, with *why, for an unknown id.
[[nodiscard]] std::optional<std::vector<const Series*>> select_series(std::string_view list, std::string* why = nullptr);

/// The thesis's cell for a table, row and trial (ABD, FLX, EX, IN), formatted as format_cell
/// does; nullopt where the thesis has none.
[[nodiscard]] std::optional<std::string> thesis_cell(std::string_view table, std::string_view configuration,
                                                     std::string_view trial);

/// One frame's outcome.
struct FrameOutcome {
  int iterations = 0;
  bool converged = false;
};

/// A table cell: the mean counts every failed frame at the cap (§9.3).
struct Cell {
  std::size_t frames = 0, failed = 0;
  double mean = 0.0;
  int min = 0, max = 0;   ///< max over the frames (the cap when some failed)
};
[[nodiscard]] Cell make_cell(std::span<const FrameOutcome> frames, int cap = kThesisMaxIterations);

/// "1.8 (1–3)", and with failed frames "149 (2–N) 8": the mean to one decimal without a trailing
/// ".0", an en dash, N for a maximum that is a failure.
[[nodiscard]] std::string format_cell(const Cell& cell);
/// The mean as format_cell writes it.
[[nodiscard]] std::string format_mean(double mean);

}  // namespace rameno::eval
