#include "rameno/ik/problem.hpp"

#include <algorithm>
#include <stdexcept>

namespace rameno::ik {

namespace {

std::string or_default(const std::string& s, const char* fallback) { return s.empty() ? std::string(fallback) : s; }

// Lists each chain's end effectors in the order of `keys` (those not named keep their places after
// the named ones).
std::optional<ParseError> order_effectors(std::vector<ChainSpec>& specs, const std::vector<std::string>& keys) {
  for (const auto& k : keys) {
    const bool known = std::any_of(specs.begin(), specs.end(), [&](const ChainSpec& c) {
      return std::find(c.effectors.begin(), c.effectors.end(), k) != c.effectors.end();
    });
    if (!known) return argument_error("--order: \"" + k + "\" is not an end effector of any chain");
  }
  for (auto& c : specs)
    std::stable_sort(c.effectors.begin(), c.effectors.end(), [&](const std::string& x, const std::string& y) {
      return std::find(keys.begin(), keys.end(), x) < std::find(keys.begin(), keys.end(), y);
    });
  return std::nullopt;
}

// Root markers the set names and the trial has, but the model has no Site for (technical markers
// on a chair or a pelvis cluster): what calibration creates.
std::string unsited_root_markers(const mocap::MarkerSet& set, const model::Skeleton& skel,
                                 const mocap::MarkerTrial& trial) {
  std::string names;
  for (std::size_t e = 0; e < set.markers.size(); ++e) {
    const auto& m = set.markers[e];
    if (m.role == mocap::MarkerRole::root && !skel.find_site(m.site) && set.column_in(e, trial.marker_names))
      names += (names.empty() ? "" : ", ") + m.name;
  }
  return names;
}

}  // namespace

std::vector<std::size_t> SolveProblem::excluded() const {
  std::vector<std::size_t> out;
  for (std::size_t b = 0; b < plan.markers.size(); ++b)
    if (plan.markers[b].excluded) out.push_back(b);
  return out;
}

Result<SolveProblem> make_solve_problem(model::Skeleton skeleton, const mocap::MarkerSet& set, mocap::MarkerTrial trial,
                                        const anatomy::JointModelSet& joints, const ProblemOptions& o) {
  const std::string model = or_default(o.model_name, "the model");
  const std::string set_name = or_default(o.set_name, "the marker set");
  SolveProblem p;
  try {
    p.joints = anatomy::build_joint_model(skeleton, joints, o.joints);
  } catch (const std::invalid_argument& e) {
    return ParseError{{}, 0, 0, {}, e.what()};
  }
  for (const auto& w : p.joints.warnings) p.diagnostics.push_back(warning(w));
  p.binding = mocap::resolve_marker_set(set, skeleton, trial, &p.diagnostics, o.resolve);
  {
    const auto& refused = o.strict ? p.binding.unused_entries : p.binding.typos;
    if (!refused.empty()) {
      std::string what;
      for (const auto& m : refused) what += "\n  " + m;
      return ParseError{set.source_path, 0, 0, {},
                        (o.strict ? std::string("--strict: ") + std::to_string(refused.size()) +
                                        " entr" + (refused.size() == 1 ? "y" : "ies") + " of " + set_name +
                                        " drive no effector:"
                                  : "a name in " + set_name + " looks misspelt (fix the set, or remove the entry):") +
                            what};
    }
  }
  if (p.binding.markers.empty())
    return ParseError{trial.source_path, 0, 0, {},
                      "no marker of the trial matches the marker set " + set_name + " (is it the right set?)"};
  auto ordered = mocap::for_solve(p.binding, o.excluded_markers, trial.source_path);
  if (!ordered.ok()) return ordered.error();

  std::vector<ChainSpec> specs = o.chains;
  std::vector<model::JointId> bases;
  for (const auto& b : o.primary_bases) {
    const auto j = skeleton.find_joint(b);
    if (!j) return ParseError{{}, 0, 0, {}, "primary base \"" + b + "\" is not a joint of " + model};
    bases.push_back(*j);
  }
  if (specs.empty()) {
    std::vector<BoundMarker> tracked;
    for (const auto& m : ordered->markers)
      if (!m.excluded) tracked.push_back(m);
    specs = plan_chains(skeleton, p.joints.dofs, tracked, bases);
  }
  if (specs.empty())
    return ParseError{trial.source_path, 0, 0, {},
                      "no kinematic chain can be formed: no tracked marker is carried by a moving joint"};
  if (o.placement != PlacementMethod::none &&
      std::none_of(ordered->markers.begin(), ordered->markers.end(), [](const BoundMarker& b) { return b.root; })) {
    const std::string unsited = unsited_root_markers(set, skeleton, trial);
    if (!unsited.empty())
      return ParseError{{}, 0, 0, {},
                        "the root markers " + unsited + " of " + set_name + " have no Site in " + model +
                            " (they are technical markers): place them with rameno calibrate STATIC_TRIAL --model " +
                            model + " --markers " + set_name + " -o SUBJECT.x3d, then solve with --model SUBJECT.x3d"};
    return ParseError{{}, 0, 0, {},
                      "the marker set marks no marker of this trial as a root marker; use --placement none, or a set "
                      "whose pelvis or thorax markers have \"role\": \"root\""};
  }
  if (auto e = order_effectors(specs, o.effector_order)) return *e;
  try {
    p.plan = make_plan(skeleton, p.joints.dofs, ordered->markers, specs, o.placement, trial.marker_names);
  } catch (const std::invalid_argument& e) {
    return ParseError{{}, 0, 0, {}, e.what()};
  }
  p.skeleton = std::move(skeleton);
  p.trial = std::move(trial);
  return p;
}

}  // namespace rameno::ik
