#include "rameno/ik/solver_options.hpp"

#include "rameno/core/names.hpp"

namespace rameno::ik {

namespace {
constexpr NameTable<Convergence> kConvergenceNames[] = {{Convergence::optimality, "optimality"},
                                                                          {Convergence::tolerance, "tolerance"}};
constexpr NameTable<StopCriterion> kStopNames[] = {
    {StopCriterion::gradient, "gradient"},     {StopCriterion::step, "step"},
    {StopCriterion::cost, "cost"},             {StopCriterion::tolerance, "tolerance"},
    {StopCriterion::iterations, "iterations"}, {StopCriterion::stalled, "stalled"},
    {StopCriterion::no_data, "no-data"}};
}  // namespace

std::string_view convergence_name(Convergence c) { return name_in(kConvergenceNames, c); }

std::optional<Convergence> parse_convergence(std::string_view name) { return value_named(kConvergenceNames, name); }

std::string_view stop_criterion_name(StopCriterion c) { return name_in(kStopNames, c); }

}  // namespace rameno::ik
