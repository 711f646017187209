#include "rameno/ik/plan.hpp"

#include <algorithm>
#include <stdexcept>

namespace rameno::ik {

std::vector<ChainSpec> plan_chains(const model::Skeleton& s, const anatomy::DofModel& dm,
                                   const std::vector<BoundMarker>& markers,
                                   const std::vector<model::JointId>& primary_bases) {
  // "In DATA" (§7.3.5): the joint carries a Site that a measured marker drives.
  std::vector<std::vector<std::size_t>> carried(s.joint_count());
  // Joints carrying root markers: the placement fits their Sites where the rest pose has them, so
  // the joints between the root and them stay at rest, and chains below start from them.
  std::vector<bool> placed(s.joint_count(), false);
  for (std::size_t b = 0; b < markers.size(); ++b) {
    const auto j = static_cast<std::size_t>(s.site(markers[b].site).joint.value);
    if (markers[b].root) placed[j] = true;
    else carried[j].push_back(b);
  }
  std::vector<model::JointId> bases = primary_bases;
  if (bases.empty()) bases.push_back(s.root());

  std::vector<ChainSpec> out;
  for (const auto pb : bases) {
    std::vector<model::JointId> ee_stack, base_stack;
    for (auto it = s.joint(pb).children.rbegin(); it != s.joint(pb).children.rend(); ++it) {
      ee_stack.push_back(*it);
      base_stack.push_back(pb);
    }
    while (!ee_stack.empty()) {
      const model::JointId j = ee_stack.back();
      const model::JointId base = base_stack.back();
      ee_stack.pop_back();
      base_stack.pop_back();
      model::JointId next_base = base;
      if (!carried[static_cast<std::size_t>(j.value)].empty()) {
        ChainSpec c;
        for (auto k : s.path_to_root(j, base))
          if (dm.joint(k).count > 0) c.joints.push_back(s.joint(k).name);
        for (auto b : carried[static_cast<std::size_t>(j.value)]) c.effectors.push_back(markers[b].label);
        c.name = s.joint(j).name;
        if (!c.joints.empty()) out.push_back(std::move(c));
        next_base = j;
      } else if (placed[static_cast<std::size_t>(j.value)]) {
        next_base = j;
      }
      const auto& ch = s.joint(j).children;
      for (auto it = ch.rbegin(); it != ch.rend(); ++it) {
        ee_stack.push_back(*it);
        base_stack.push_back(next_base);
      }
    }
  }
  return out;
}

Plan make_plan(const model::Skeleton& s, const anatomy::DofModel& dm, std::vector<BoundMarker> markers,
               const std::vector<ChainSpec>& chains, PlacementMethod placement,
               const std::vector<std::string>& marker_names) {
  Plan p;
  p.markers = std::move(markers);
  p.placement.method = placement;
  for (std::size_t b = 0; b < p.markers.size(); ++b)
    if (p.markers[b].root) p.placement.bindings.push_back(b);
  auto find = [&](const std::string& name) -> std::optional<std::size_t> {
    for (std::size_t b = 0; b < p.markers.size(); ++b) {
      if (p.markers[b].label == name) return b;
      if (p.markers[b].marker < marker_names.size() && marker_names[p.markers[b].marker] == name) return b;
    }
    return std::nullopt;
  };
  for (const auto& spec : chains) {
    std::vector<model::JointId> joints;
    for (const auto& jn : spec.joints) {
      const auto j = s.find_joint(jn);
      if (!j) throw std::invalid_argument("chain \"" + spec.name + "\" names an unknown joint \"" + jn + "\"");
      joints.push_back(*j);
    }
    std::vector<EndEffector> effectors;
    std::vector<std::size_t> bind;
    for (const auto& en : spec.effectors) {
      const auto b = find(en);
      if (!b) throw std::invalid_argument("chain \"" + spec.name + "\" names an end effector \"" + en +
                                          "\" that no marker of the trial and marker set provides");
      effectors.push_back(EndEffector{p.markers[*b].site, p.markers[*b].weight, p.markers[*b].label});
      bind.push_back(*b);
    }
    p.chains.push_back(make_chain(s, dm, spec.name, joints, std::move(effectors)));
    p.effector_markers.push_back(std::move(bind));
  }
  return p;
}

}  // namespace rameno::ik
