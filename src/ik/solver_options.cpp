#include "rameno/ik/solver_options.hpp"

#include <utility>

namespace rameno::ik {

namespace {
constexpr std::pair<Convergence, std::string_view> kConvergenceNames[] = {{Convergence::optimality, "optimality"},
                                                                          {Convergence::tolerance, "tolerance"}};
constexpr std::pair<StopCriterion, std::string_view> kStopNames[] = {
    {StopCriterion::gradient, "gradient"},     {StopCriterion::step, "step"},
    {StopCriterion::cost, "cost"},             {StopCriterion::tolerance, "tolerance"},
    {StopCriterion::iterations, "iterations"}, {StopCriterion::stalled, "stalled"},
    {StopCriterion::no_data, "no-data"}};
}  // namespace

std::string_view convergence_name(Convergence c) {
  for (const auto& [v, n] : kConvergenceNames)
    if (v == c) return n;
  return "?";
}

std::optional<Convergence> parse_convergence(std::string_view name) {
  for (const auto& [v, n] : kConvergenceNames)
    if (n == name) return v;
  return std::nullopt;
}

std::string_view stop_criterion_name(StopCriterion c) {
  for (const auto& [v, n] : kStopNames)
    if (v == c) return n;
  return "?";
}

}  // namespace rameno::ik
