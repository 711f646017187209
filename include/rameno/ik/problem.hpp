#pragma once
/// \file
/// A solve problem: a trial bound to a model, assembled once and then solved frame after frame
/// (ik/trial_solver.hpp) and reported (report/solve_report.hpp) — the assemble → track order of
/// the usual IK tools. make_solve_problem binds the markers once (mocap/binding.hpp), builds the
/// joint model once (anatomy/joint_model.hpp), plans the chains (thesis §7.3.5) and returns what
/// it noticed as data: Warnings for untracked markers, set entries the trial lacks and joints
/// that keep their default frames; a ParseError for a problem that cannot be solved (no marker
/// matches the set, root markers without Sites, no chain can be formed), for a set entry whose
/// name is a near miss of a model Site or an unlisted trial marker (MarkerBinding::typos), and with
/// `strict` for any entry that drives nothing.

#include <cstddef>
#include <string>
#include <vector>

#include "rameno/anatomy/joint_model.hpp"
#include "rameno/core/result.hpp"
#include "rameno/ik/plan.hpp"
#include "rameno/mocap/binding.hpp"
#include "rameno/mocap/marker_set.hpp"
#include "rameno/mocap/marker_trial.hpp"
#include "rameno/model/chain_spec.hpp"
#include "rameno/model/skeleton.hpp"

namespace rameno::ik {

/// What shapes the problem besides the model, the marker set and the trial.
struct ProblemOptions {
  /// Explicit chains, solved in the order given; empty: the thesis's automatic plan (§7.3.5).
  std::vector<model::ChainSpec> chains;
  /// Joints the automatic planner starts from (with no explicit chains); empty: the root.
  std::vector<std::string> primary_bases;
  /// Each chain lists its end effectors in this order (for sequential solving, §7.3.4); keys that
  /// name no chain's effector are an argument error.
  std::vector<std::string> effector_order;
  /// Markers left out of the solve and reported to validate the model's prediction.
  std::vector<std::string> excluded_markers;
  PlacementMethod placement = PlacementMethod::rigid;
  mocap::ResolveOptions resolve;
  /// Refuse a set entry that drives no effector (its Site missing from the model, its marker from
  /// the trial) instead of warning (`rameno solve --strict`). A near-miss name ("r_deltiod") is
  /// refused either way.
  bool strict = false;
  anatomy::JointModelOptions joints;
  /// How messages name the model and the marker set (their files); empty: "the model", "the set".
  std::string model_name, set_name;
};

struct SolveProblem {
  model::Skeleton skeleton;
  anatomy::BuiltJointModel joints;
  mocap::MarkerTrial trial;
  /// Every trial marker the model can track, in trial order (gap filling groups, reports).
  mocap::MarkerBinding binding;
  /// The chains; plan.markers in solver order (tracked first, then the excluded ones).
  Plan plan;
  std::vector<Warning> diagnostics;

  [[nodiscard]] const anatomy::DofModel& dofs() const { return joints.dofs; }
  /// Indices into plan.markers of the markers left out of the solve.
  [[nodiscard]] std::vector<std::size_t> excluded() const;
};

/// Assembles the problem. The skeleton and the trial are taken by value and kept (the trial may
/// then be cleaned in place, mocap/cleaning.hpp, before it is solved).
Result<SolveProblem> make_solve_problem(model::Skeleton skeleton, const mocap::MarkerSet& set, mocap::MarkerTrial trial,
                                        const anatomy::JointModelSet& joints, const ProblemOptions& options = {});

}  // namespace rameno::ik
