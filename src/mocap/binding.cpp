#include "rameno/mocap/binding.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>

#include "rameno/mocap/name_match.hpp"

namespace rameno::mocap {

namespace {
std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}
}  // namespace

std::optional<std::size_t> MarkerBinding::find(std::string_view key) const {
  for (std::size_t i = 0; i < markers.size(); ++i)
    if (markers[i].name == key) return i;
  for (std::size_t i = 0; i < markers.size(); ++i)
    if (markers[i].entry_name == key) return i;
  for (std::size_t i = 0; i < markers.size(); ++i)
    for (const auto& a : markers[i].aliases)
      if (a == key) return i;
  for (std::size_t i = 0; i < markers.size(); ++i)
    if (markers[i].short_name && *markers[i].short_name == key) return i;
  return std::nullopt;
}

std::vector<std::size_t> MarkerBinding::select(const std::vector<std::string>& keys) const {
  std::vector<std::size_t> out;
  for (const auto& key : keys) {
    const auto i = find(key);
    if (!i) {
      std::string known;
      for (const auto& m : markers) {
        if (!known.empty()) known += ", ";
        known += m.short_name ? *m.short_name + " (" + m.name + ")" : m.name;
      }
      throw std::invalid_argument("unknown marker \"" + key + "\"; the bound markers are: " +
                                  (known.empty() ? std::string("none") : known));
    }
    if (std::find(out.begin(), out.end(), *i) != out.end())
      throw std::invalid_argument("marker \"" + key + "\" is listed twice");
    out.push_back(*i);
  }
  return out;
}

std::vector<std::size_t> MarkerBinding::select(std::string_view comma_list) const {
  if (trim(comma_list).empty()) throw std::invalid_argument("the marker list is empty");
  std::vector<std::string> keys;
  for (std::size_t start = 0;;) {
    const std::size_t comma = comma_list.find(',', start);
    const std::string_view key = trim(comma_list.substr(start, comma == std::string_view::npos ? comma : comma - start));
    if (key.empty()) throw std::invalid_argument("empty marker name in the list \"" + std::string(comma_list) + "\"");
    keys.emplace_back(key);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return select(keys);
}

std::vector<std::size_t> MarkerBinding::with_role(MarkerRole role) const {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < markers.size(); ++i)
    if (markers[i].role == role) out.push_back(i);
  return out;
}

BoundMarker bind_marker(const MarkerSet& set, std::size_t entry, const MarkerTrial& trial, std::size_t column,
                        model::SiteId site) {
  const MarkerSpec& spec = set.markers.at(entry);
  BoundMarker m;
  m.marker = column;
  m.site = site;
  m.weight = spec.weight;
  m.label = spec.short_name.value_or(trial.marker_names.at(column));
  m.root = spec.role == MarkerRole::root;
  m.set_index = entry;
  m.name = trial.marker_names[column];
  m.entry_name = spec.name;
  m.aliases = spec.aliases;
  m.short_name = spec.short_name;
  m.role = spec.role;
  m.group = spec.group;
  return m;
}

MarkerBinding resolve_marker_set(const MarkerSet& set, const model::Skeleton& skeleton, const MarkerTrial& trial,
                                 std::vector<Warning>* warnings, const ResolveOptions& options) {
  auto warn = [&](const std::string& file, std::string msg) {
    if (warnings) warnings->push_back(Warning{file, 0, std::move(msg)});
  };
  const std::string set_label = set.name.empty() ? std::string("the marker set") : "marker set \"" + set.name + "\"";
  // How well each trial marker matches an entry: 0 exact name, 1 alias, 2 after a subject prefix.
  struct Match {
    std::size_t entry = 0;
    int quality = 0;
  };
  const std::size_t n = trial.marker_count();
  std::vector<std::optional<Match>> match(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::string& name = trial.marker_names[i];
    for (std::size_t e = 0; e < set.markers.size() && !match[i]; ++e)
      if (set.markers[e].name == name) match[i] = Match{e, 0};
    if (!match[i])
      if (const auto e = set.find_by_marker(name)) match[i] = Match{*e, 1};
    if (!match[i] && options.strip_subject_prefix)
      if (const std::size_t colon = name.rfind(':'); colon != std::string::npos && colon + 1 < name.size())
        if (const auto e = set.find_by_marker(std::string_view(name).substr(colon + 1))) match[i] = Match{*e, 2};
    if (!match[i]) {
      // A pointer's markers (the set's "probes") are known to the set and never tracked.
      bool probe = false;
      for (const auto& p : set.probes) probe = probe || std::find(p.markers.begin(), p.markers.end(), name) != p.markers.end();
      // The set's "unmatched" markers are known to be untracked.
      const std::string_view bare = without_subject_prefix(name);
      const bool listed = std::any_of(set.unmatched.begin(), set.unmatched.end(),
                                      [&](const std::string& u) { return u == name || u == bare; });
      if (!probe && !listed) {
        std::vector<std::string> entries;
        for (const auto& m : set.markers) entries.push_back(m.name);
        warn(trial.source_path, "trial marker \"" + name + "\" is not in " + set_label + "; it is not tracked" +
                                    did_you_mean(near_names(bare, entries)));
      }
    }
  }
  // Each entry takes its best match (first in trial order among equals).
  std::vector<std::optional<std::size_t>> chosen(set.markers.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (!match[i]) continue;
    auto& c = chosen[match[i]->entry];
    if (!c || match[i]->quality < match[*c]->quality) c = i;
  }
  MarkerBinding b;
  std::vector<std::string> site_names;
  for (const auto& st : skeleton.sites()) site_names.push_back(st.name);
  for (std::size_t i = 0; i < n; ++i) {
    if (!match[i]) continue;
    const std::size_t e = match[i]->entry;
    const MarkerSpec& spec = set.markers[e];
    if (chosen[e] != i) {
      warn(trial.source_path, "trial markers \"" + trial.marker_names[*chosen[e]] + "\" and \"" + trial.marker_names[i] +
                                  "\" both match entry \"" + spec.name + "\" of " + set_label + "; using \"" +
                                  trial.marker_names[*chosen[e]] + "\"");
      continue;
    }
    const auto site = skeleton.find_site(spec.site);
    if (!site) {
      // A technical marker's Site is made by calibration (it names its segment): no typo, no hint.
      const std::string hint = spec.segment ? "; it is a technical marker on " + *spec.segment +
                                                  ", whose Site calibration creates from a static trial that sees it"
                                            : did_you_mean(near_names(spec.site, site_names));
      const std::string msg = "entry \"" + spec.name + "\" of " + set_label + " maps to site \"" + spec.site +
                              "\", which the model lacks; trial marker \"" + trial.marker_names[i] + "\" is not tracked" + hint;
      warn(set.source_path, msg);
      b.unused_entries.push_back(msg);
      if (!spec.segment && !hint.empty()) b.typos.push_back(msg);
      continue;
    }
    b.markers.push_back(bind_marker(set, e, trial, i, *site));
  }
  // Entries the trial lacks (a one-sided trial against a two-sided set is common): one warning.
  std::vector<std::size_t> absent;
  for (std::size_t e = 0; e < set.markers.size(); ++e)
    if (!chosen[e] && set.markers[e].cluster.empty()) absent.push_back(e);  // probed landmarks live in static trials
  // Near names among the trial's markers (prefix stripped); a near one the set does not list makes a typo.
  std::vector<std::string> trial_names, unlisted;
  for (std::size_t i = 0; i < n; ++i) {
    trial_names.emplace_back(without_subject_prefix(trial.marker_names[i]));
    if (!match[i]) unlisted.push_back(trial_names.back());
  }
  std::vector<std::string> hints(set.markers.size());
  for (const std::size_t e : absent) {
    const MarkerSpec& m = set.markers[e];
    std::vector<std::string> near = near_names(m.name, unlisted);
    const bool typo = !near.empty();
    if (!typo) near = near_names(m.name, trial_names);
    hints[e] = did_you_mean(near);
    const std::string msg = "entry \"" + m.name + "\" (site \"" + m.site + "\") of " + set_label +
                            " has no marker in the trial" + hints[e];
    b.unused_entries.push_back(msg);
    if (typo) b.typos.push_back(msg);
  }
  if (absent.size() == 1) {
    warn(trial.source_path, b.unused_entries.back());
  } else if (!absent.empty()) {
    std::string names;
    for (const std::size_t e : absent) {
      names += (names.empty() ? "\"" : ", \"") + set.markers[e].name + "\"";
      if (!hints[e].empty()) names += " (" + hints[e].substr(2) + ")";
    }
    warn(trial.source_path, std::to_string(absent.size()) + " entries of " + set_label +
                                " have no marker in the trial (their sites are not tracked): " + names);
  }
  return b;
}


std::size_t MarkerBinding::tracked() const {
  return static_cast<std::size_t>(std::count_if(markers.begin(), markers.end(), [](const BoundMarker& m) { return !m.excluded; }));
}

std::vector<std::size_t> MarkerBinding::excluded() const {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < markers.size(); ++i)
    if (markers[i].excluded) out.push_back(i);
  return out;
}

Result<MarkerBinding> for_solve(const MarkerBinding& binding, const std::vector<std::string>& excluded,
                                const std::string& trial_path) {
  std::vector<bool> is_excluded(binding.markers.size(), false);
  for (const auto& name : excluded) {
    const auto i = binding.find(name);
    if (!i) {
      return argument_error("--exclude-markers: \"" + name + "\" is not a marker of " +
                                    (trial_path.empty() ? std::string("this trial") : trial_path) + " and its marker set");
    }
    is_excluded[*i] = true;
  }
  MarkerBinding out;
  // Tracked markers first, then the excluded ones (reported, never used by the solver).
  for (const bool pass_excluded : {false, true}) {
    for (std::size_t i = 0; i < binding.markers.size(); ++i) {
      const BoundMarker& bm = binding.markers[i];
      if (is_excluded[i] != pass_excluded || bm.weight <= 0.0) continue;
      BoundMarker m = bm;
      m.excluded = pass_excluded;
      m.root = !pass_excluded && bm.role == MarkerRole::root;
      out.markers.push_back(std::move(m));
    }
  }
  return out;
}

std::vector<RigidGroup> rigid_groups_of(const MarkerBinding& binding, const model::Skeleton& skeleton,
                                        std::size_t min_markers) {
  // Keyed by the set's group name, or by the Site's joint ("\x01" + index: no name can clash).
  std::map<std::string, RigidGroup> by_key;
  std::vector<std::string> order;
  for (const auto& bm : binding.markers) {
    const std::string key = !bm.group.empty() ? bm.group : "\x01" + std::to_string(skeleton.site(bm.site).joint.value);
    if (!by_key.count(key)) order.push_back(key);
    by_key[key].markers.push_back(bm.name);
  }
  std::vector<RigidGroup> out;
  for (const auto& k : order)
    if (by_key[k].markers.size() >= min_markers) out.push_back(by_key[k]);
  return out;
}

}  // namespace rameno::mocap
