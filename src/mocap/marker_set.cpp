#include "rameno/mocap/marker_set.hpp"

#include <cmath>
#include <unordered_map>

namespace rameno::mocap {

std::string_view to_string(MarkerRole role) {
  switch (role) {
    case MarkerRole::none: return "none";
    case MarkerRole::root: return "root";
  }
  return "none";
}

std::optional<MarkerRole> parse_marker_role(std::string_view text) {
  if (text == "none") return MarkerRole::none;
  if (text == "root") return MarkerRole::root;
  return std::nullopt;
}

std::optional<std::string_view> scaling_joint(std::string_view point) {
  constexpr std::string_view prefix = "joint:";
  if (point.substr(0, prefix.size()) != prefix) return std::nullopt;
  return point.substr(prefix.size());
}

std::optional<std::size_t> MarkerSet::find_by_marker(std::string_view trial_name) const {
  for (std::size_t i = 0; i < markers.size(); ++i)
    if (markers[i].name == trial_name) return i;
  for (std::size_t i = 0; i < markers.size(); ++i)
    for (const auto& a : markers[i].aliases)
      if (a == trial_name) return i;
  return std::nullopt;
}

std::optional<std::size_t> MarkerSet::find_by_short_name(std::string_view short_name) const {
  for (std::size_t i = 0; i < markers.size(); ++i)
    if (markers[i].short_name && *markers[i].short_name == short_name) return i;
  return std::nullopt;
}

std::optional<std::size_t> MarkerSet::find(std::string_view key) const {
  if (auto i = find_by_marker(key)) return i;
  return find_by_short_name(key);
}

std::vector<std::size_t> MarkerSet::with_role(MarkerRole role) const {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < markers.size(); ++i)
    if (markers[i].role == role) out.push_back(i);
  return out;
}

std::optional<std::size_t> MarkerSet::column_in(std::size_t entry, const std::vector<std::string>& names) const {
  const MarkerSpec& spec = markers.at(entry);
  auto quality = [&](std::string_view n) {
    if (n == spec.name) return 0;
    for (const auto& a : spec.aliases)
      if (n == a) return 1;
    if (const std::size_t c = n.rfind(':'); c != std::string_view::npos) {
      const std::string_view tail = n.substr(c + 1);
      if (tail == spec.name) return 2;
      for (const auto& a : spec.aliases)
        if (tail == a) return 2;
    }
    return 3;
  };
  std::optional<std::size_t> best;
  int q = 3;
  for (std::size_t i = 0; i < names.size(); ++i)
    if (const int qi = quality(names[i]); qi < q) {
      q = qi;
      best = i;
    }
  return best;
}

std::optional<std::string> MarkerSet::validate() const {
  // Every name a user may type (marker name, alias, short name) must denote one entry only.
  std::unordered_map<std::string, std::size_t> keys;
  auto claim = [&](const std::string& key, std::size_t i, const char* what) -> std::optional<std::string> {
    auto [it, inserted] = keys.emplace(key, i);
    if (!inserted && it->second != i)
      return std::string(what) + " \"" + key + "\" of marker \"" + markers[i].name + "\" is already used by marker \"" +
             markers[it->second].name + "\"";
    return std::nullopt;  // the same entry naming itself twice is redundant, not ambiguous
  };
  for (std::size_t i = 0; i < markers.size(); ++i) {
    const MarkerSpec& m = markers[i];
    if (m.name.empty()) return "marker " + std::to_string(i + 1) + " has an empty name";
    if (m.site.empty()) return "marker \"" + m.name + "\" has an empty site name";
    if (!std::isfinite(m.weight) || m.weight < 0.0)
      return "marker \"" + m.name + "\" has weight " + std::to_string(m.weight) + "; expected a finite number >= 0";
    if (auto e = claim(m.name, i, "name")) return e;
  }
  for (std::size_t i = 0; i < markers.size(); ++i) {
    const MarkerSpec& m = markers[i];
    for (const auto& a : m.aliases) {
      if (a.empty()) return "marker \"" + m.name + "\" has an empty alias";
      if (auto e = claim(a, i, "alias")) return e;
    }
    if (m.short_name) {
      if (m.short_name->empty()) return "marker \"" + m.name + "\" has an empty short name";
      if (auto e = claim(*m.short_name, i, "short name")) return e;
    }
    if (m.segment && m.segment->empty()) return "marker \"" + m.name + "\" has an empty segment name";
    if (!m.cluster.empty()) {
      if (m.cluster.size() < 3)
        return "marker \"" + m.name + "\": a cluster needs three or more markers, found " + std::to_string(m.cluster.size());
      for (std::size_t k = 0; k < m.cluster.size(); ++k) {
        const auto e = find_by_marker(m.cluster[k]);
        if (!e) return "marker \"" + m.name + "\": cluster marker \"" + m.cluster[k] + "\" is not a marker of the set";
        if (*e == i) return "marker \"" + m.name + "\" names itself in its cluster";
        for (std::size_t l = 0; l < k; ++l)
          if (m.cluster[l] == m.cluster[k])
            return "marker \"" + m.name + "\": cluster marker \"" + m.cluster[k] + "\" is named twice";
      }
    }
  }
  for (std::size_t i = 0; i < probes.size(); ++i) {
    const ProbeDefinition& p = probes[i];
    if (p.name.empty()) return "probe " + std::to_string(i + 1) + " has an empty name";
    for (std::size_t k = 0; k < i; ++k)
      if (probes[k].name == p.name) return "probe \"" + p.name + "\" is defined twice";
    if (p.markers.size() < 3 || p.markers.size() != p.local.size())
      return "probe \"" + p.name + "\" needs three or more markers with a position each";
    for (std::size_t k = 0; k < p.markers.size(); ++k) {
      if (p.markers[k].empty()) return "probe \"" + p.name + "\" has a marker with an empty name";
      if (!p.local[k].allFinite()) return "probe \"" + p.name + "\": marker \"" + p.markers[k] + "\" has a non-finite position";
      for (std::size_t l = 0; l < k; ++l)
        if (p.markers[l] == p.markers[k]) return "probe \"" + p.name + "\" names marker \"" + p.markers[k] + "\" twice";
    }
    if (!p.tip.allFinite()) return "probe \"" + p.name + "\" has a non-finite tip";
  }
  for (const ScalingRule& r : scaling) {
    const std::string label = r.name.empty() ? std::string("a scaling rule") : "scaling rule \"" + r.name + "\"";
    if (r.joints.empty()) return label + " names no joint to scale";
    if (r.pairs.empty()) return label + " has no distance pair";
    for (const auto& j : r.joints)
      if (j.empty()) return label + " names an empty joint";
    for (const ScalingPair& p : r.pairs) {
      for (const std::string* end : {&p.a, &p.b}) {
        if (const auto j = scaling_joint(*end)) {
          if (j->empty()) return label + ": \"joint:\" needs a joint name";
        } else if (!find_by_marker(*end)) {
          return label + ": \"" + *end + "\" is neither a marker of the set nor \"joint:NAME\"";
        }
      }
      if (p.a == p.b) return label + ": a pair joins \"" + p.a + "\" to itself";
    }
  }
  return std::nullopt;
}

}  // namespace rameno::mocap
