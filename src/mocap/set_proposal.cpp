#include "rameno/mocap/set_proposal.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <optional>
#include <set>

#include "rameno/mocap/name_match.hpp"

namespace rameno::mocap {

std::string_view to_string(NameMatchKind kind) {
  switch (kind) {
    case NameMatchKind::name: return "name";
    case NameMatchKind::alias: return "alias";
    case NameMatchKind::folded: return "folded";
    case NameMatchKind::site: return "site";
    case NameMatchKind::near: return "near";
  }
  return "?";
}

namespace {

// A match of one trial marker: reference r's entry e (r = npos: the model Site `site`).
struct Candidate {
  std::size_t reference = std::string::npos, entry = 0;
  std::string site, matched;
  NameMatchKind kind = NameMatchKind::name;
};

// Near names only for names of seven or more characters (folded): shorter lab codes one edit apart
// are usually different landmarks (PSISr / ASISr, STERr / STERN, T1 / T8), not typos.
constexpr std::size_t kNearMinLength = 7;

std::optional<Candidate> find_candidate(std::string_view name, const std::vector<MarkerSet>& refs,
                                        const model::Skeleton& skel, bool allow_near) {
  // 1, 2: a reference's name, then an alias (exact).
  for (std::size_t r = 0; r < refs.size(); ++r)
    for (std::size_t e = 0; e < refs[r].markers.size(); ++e)
      if (refs[r].markers[e].name == name) return Candidate{r, e, refs[r].markers[e].site, std::string(name), NameMatchKind::name};
  for (std::size_t r = 0; r < refs.size(); ++r)
    for (std::size_t e = 0; e < refs[r].markers.size(); ++e)
      for (const auto& a : refs[r].markers[e].aliases)
        if (a == name) return Candidate{r, e, refs[r].markers[e].site, a, NameMatchKind::alias};
  // 3: folded equal to a reference's name or alias.
  const std::string folded = fold_marker_name(name);
  for (std::size_t r = 0; r < refs.size(); ++r)
    for (std::size_t e = 0; e < refs[r].markers.size(); ++e) {
      const MarkerSpec& m = refs[r].markers[e];
      if (fold_marker_name(m.name) == folded) return Candidate{r, e, m.site, m.name, NameMatchKind::folded};
      for (const auto& a : m.aliases)
        if (fold_marker_name(a) == folded) return Candidate{r, e, m.site, a, NameMatchKind::folded};
    }
  // 4: a model Site, as it is or folded.
  if (skel.find_site(name)) return Candidate{std::string::npos, 0, std::string(name), std::string(name), NameMatchKind::site};
  for (const auto& s : skel.sites())
    if (fold_marker_name(s.name) == folded) return Candidate{std::string::npos, 0, s.name, s.name, NameMatchKind::site};
  if (!allow_near || folded.size() < kNearMinLength) return std::nullopt;
  // 5: one edit from exactly one reference name or alias, or Site name (not the other side's).
  std::vector<Candidate> near;
  auto consider = [&](const std::string& known, Candidate c) {
    const std::string fk = fold_marker_name(known);
    if (fk.size() < kNearMinLength || mirrored_names(known, name) || edit_distance(fk, folded) != 1) return;
    c.matched = known;
    c.kind = NameMatchKind::near;
    near.push_back(std::move(c));
  };
  for (std::size_t r = 0; r < refs.size(); ++r)
    for (std::size_t e = 0; e < refs[r].markers.size(); ++e) {
      const MarkerSpec& m = refs[r].markers[e];
      consider(m.name, Candidate{r, e, m.site, {}, NameMatchKind::near});
      for (const auto& a : m.aliases) consider(a, Candidate{r, e, m.site, {}, NameMatchKind::near});
    }
  for (const auto& s : skel.sites()) consider(s.name, Candidate{std::string::npos, 0, s.name, {}, NameMatchKind::near});
  // Ambiguous (two different Sites one edit away): no match.
  for (const auto& c : near)
    if (c.site != near.front().site) return std::nullopt;
  if (near.empty()) return std::nullopt;
  return near.front();
}

// The largest area of a triangle of three of the points (m²): 0 for fewer than three or collinear.
double spread(const std::vector<Eigen::Vector3d>& p) {
  double best = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j)
      for (std::size_t k = j + 1; k < p.size(); ++k) best = std::max(best, 0.5 * (p[j] - p[i]).cross(p[k] - p[i]).norm());
  return best;
}
// Three points spanning at least 1 cm² place a rigid body; fewer or collinear ones do not.
constexpr double kMinRootArea = 1e-4;

}  // namespace

SetProposal propose_marker_set(const std::vector<std::string>& trial_names, const model::Skeleton& skel,
                               const std::vector<MarkerSet>& refs, const ProposalOptions& options) {
  SetProposal out;
  out.prefix = common_subject_prefix(trial_names);
  out.set.name = options.name;
  out.set.description = options.description;
  std::vector<std::size_t> matches_per_ref(refs.size(), 0);
  // (reference, entry) -> index into out.set.markers, for the scaling rules.
  std::vector<std::vector<std::optional<std::size_t>>> taken(refs.size());
  for (std::size_t r = 0; r < refs.size(); ++r) taken[r].resize(refs[r].markers.size());
  std::set<std::string> sites_taken;
  // Every trial marker's best candidate; then the Sites go to the best matches first (an exact
  // name before an alias before a folded name before a Site name before a near name, trial order
  // among equals), so a near "STERr" cannot take the Site of the exact "STER" that follows it.
  const std::size_t n = trial_names.size();
  std::vector<std::string> bare(n);
  std::vector<std::optional<Candidate>> cand(n);
  for (std::size_t i = 0; i < n; ++i) {
    bare[i] = trial_names[i];
    if (!out.prefix.empty() && bare[i].rfind(out.prefix, 0) == 0) bare[i].erase(0, out.prefix.size());
    cand[i] = find_candidate(bare[i], refs, skel, options.near);
  }
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const int ka = cand[a] ? static_cast<int>(cand[a]->kind) : 99, kb = cand[b] ? static_cast<int>(cand[b]->kind) : 99;
    return ka < kb;
  });
  std::vector<std::string> why_not(n);
  std::vector<bool> accepted(n, false);
  for (const std::size_t i : order) {
    if (!cand[i]) continue;
    const Candidate& c = *cand[i];
    const MarkerSpec* ref = c.reference == std::string::npos ? nullptr : &refs[c.reference].markers[c.entry];
    const std::string where = (ref ? "entry \"" + ref->name + "\" of " + refs[c.reference].name : "Site \"" + c.site + "\"") +
                              " (" + std::string(to_string(c.kind)) + ")";
    // A technical marker of the reference (it names the segment carrying it) needs no Site yet.
    if (!skel.find_site(c.site) && !(ref && ref->segment))
      why_not[i] = fmt::format("{}: matches {}, whose Site \"{}\" the model lacks; left out", bare[i], where, c.site);
    else if (!sites_taken.insert(c.site).second)
      why_not[i] = fmt::format("{}: matches {}, whose Site \"{}\" a better-matched marker already drives; left out",
                               bare[i], where, c.site);
    else
      accepted[i] = true;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::string& name = bare[i];
    if (!accepted[i]) {
      if (!why_not[i].empty()) out.notes.push_back(why_not[i]);
      out.unmatched.push_back(name);
      continue;
    }
    const Candidate& c = *cand[i];
    const MarkerSpec* ref = c.reference == std::string::npos ? nullptr : &refs[c.reference].markers[c.entry];
    MarkerSpec spec;
    if (ref) {
      spec = *ref;
      taken[c.reference][c.entry] = out.set.markers.size();
      ++matches_per_ref[c.reference];
      // The reference's own name becomes an alias, so the set still reads the reference's spelling.
      if (ref->name != name) spec.aliases.insert(spec.aliases.begin(), ref->name);
      std::erase(spec.aliases, name);
    } else {
      spec.site = c.site;
    }
    spec.name = name;
    out.set.markers.push_back(std::move(spec));
    out.matched.push_back(ProposedMarker{trial_names[i], name, c.site, c.matched,
                                         ref ? refs[c.reference].name : std::string(), c.kind});
  }
  // Aliases must denote one entry: drop those that clash with another entry's name, alias or short name.
  {
    std::multiset<std::string> keys;
    for (const auto& m : out.set.markers) {
      keys.insert(m.name);
      for (const auto& a : m.aliases) keys.insert(a);
      if (m.short_name) keys.insert(*m.short_name);
    }
    for (auto& m : out.set.markers) {
      std::erase_if(m.aliases, [&](const std::string& a) { return keys.count(a) > 1; });
      if (m.short_name && keys.count(*m.short_name) > 1) m.short_name.reset();
    }
  }
  // Clusters of probed landmarks must name markers of the proposed set.
  for (auto& m : out.set.markers)
    for (auto& k : m.cluster) {
      const auto it = std::find_if(out.matched.begin(), out.matched.end(),
                                   [&](const ProposedMarker& p) { return p.matched == k || p.name == k; });
      if (it != out.matched.end()) k = it->name;
    }
  for (auto& m : out.set.markers)
    if (!m.cluster.empty() &&
        std::any_of(m.cluster.begin(), m.cluster.end(), [&](const std::string& k) { return !out.set.find_by_marker(k); }))
      m.cluster.clear();

  // The reference that matched the most: its scaling rules and probes, renamed.
  std::optional<std::size_t> best;
  for (std::size_t r = 0; r < refs.size(); ++r)
    if (matches_per_ref[r] > 0 && (!best || matches_per_ref[r] > matches_per_ref[*best])) best = r;
  if (best) {
    out.reference = refs[*best].name;
    auto rename = [&](const std::string& point) -> std::optional<std::string> {
      if (scaling_joint(point)) return point;
      const auto e = refs[*best].find_by_marker(point);
      if (!e || !taken[*best][*e]) return std::nullopt;
      return out.set.markers[*taken[*best][*e]].name;
    };
    for (const auto& rule : refs[*best].scaling) {
      ScalingRule kept{rule.name, rule.joints, {}};
      for (const auto& pair : rule.pairs) {
        const auto a = rename(pair.a), b = rename(pair.b);
        if (a && b) kept.pairs.push_back(ScalingPair{*a, *b});
      }
      if (!kept.pairs.empty()) out.set.scaling.push_back(std::move(kept));
    }
    out.set.probes = refs[*best].probes;
  }

  // Root markers: the references' when three or more, else thorax, else pelvis markers.
  auto positions = [&](const std::vector<std::size_t>& entries) {
    std::vector<Eigen::Vector3d> p;
    for (const auto e : entries)
      if (const auto s = skel.find_site(out.set.markers[e].site)) p.push_back(skel.site(*s).position);
    return p;
  };
  std::vector<std::size_t> roots = out.set.with_role(MarkerRole::root);
  if (roots.size() >= 3 && spread(positions(roots)) >= kMinRootArea) {
    out.root_reason = "the reference set's root markers";
  } else {
    for (const auto e : roots) out.set.markers[e].role = MarkerRole::none;
    roots.clear();
    std::set<std::int32_t> thorax, pelvis;
    if (skel.joint_count()) {
      pelvis.insert(skel.root().value);
      for (const char* sc : {"r_sternoclavicular", "l_sternoclavicular"})
        if (const auto j = skel.find_joint(sc))
          for (const auto p : skel.path_to_root(*j))
            if (p != *j && p != skel.root()) thorax.insert(p.value);
      for (const auto c : skel.joint(skel.root()).children)
        if (!thorax.count(c.value)) pelvis.insert(c.value);
    }
    std::vector<std::size_t> on_thorax, on_pelvis;
    for (std::size_t e = 0; e < out.set.markers.size(); ++e) {
      const auto s = skel.find_site(out.set.markers[e].site);
      if (!s) continue;
      const std::int32_t j = skel.site(*s).joint.value;
      if (thorax.count(j)) on_thorax.push_back(e);
      if (pelvis.count(j)) on_pelvis.push_back(e);
    }
    if (on_thorax.size() >= 3 && spread(positions(on_thorax)) >= kMinRootArea) {
      roots = on_thorax;
      out.root_reason = "the markers on the thorax (the base of the shoulder, as in the ISB recommendations)";
    } else if (on_pelvis.size() >= 3 && spread(positions(on_pelvis)) >= kMinRootArea) {
      roots = on_pelvis;
      out.root_reason = "the markers on the pelvis (no three thorax markers matched)";
    } else {
      out.root_reason = "none: fewer than three matched markers on the thorax or on the pelvis; give three with "
                        "\"role\": \"root\", or solve with --placement none";
    }
    for (const auto e : roots) out.set.markers[e].role = MarkerRole::root;
  }
  for (const auto e : roots) out.root_markers.push_back(out.set.markers[e].name);
  return out;
}

std::string format_proposal(const SetProposal& p) {
  std::string out;
  if (!p.prefix.empty()) out += fmt::format("subject prefix \"{}\" stripped\n", p.prefix);
  out += fmt::format("reference set   {}\n", p.reference.empty() ? std::string("none (model Site names only)") : p.reference);
  std::size_t width = 6;
  for (const auto& m : p.matched) width = std::max(width, m.name.size());
  out += fmt::format("matched {} marker{}:\n", p.matched.size(), p.matched.size() == 1 ? "" : "s");
  for (const auto& m : p.matched) {
    std::string how = std::string(to_string(m.kind));
    if (m.kind != NameMatchKind::name && m.kind != NameMatchKind::site) how += " " + m.matched;
    if (m.kind == NameMatchKind::site && m.matched != m.name) how += " (folded)";
    if (!m.reference.empty()) how += " in " + m.reference;
    if (m.kind == NameMatchKind::near) how += " — check it";
    if (const auto e = p.set.find_by_marker(m.name); e && p.set.markers[*e].segment)
      how += "; technical, on " + *p.set.markers[*e].segment + ": rameno calibrate creates its Site";
    out += fmt::format("  {:<{}}  -> {:<30} ({})\n", m.name, width, m.site, how);
  }
  out += "root markers    " + (p.root_markers.empty() ? std::string("none") : fmt::format("{}", fmt::join(p.root_markers, ", "))) +
         (p.root_markers.empty() ? "" : "\n                ") + p.root_reason + "\n";
  out += fmt::format("unmatched {} marker{}{}", p.unmatched.size(), p.unmatched.size() == 1 ? "" : "s",
                     p.unmatched.empty() ? "\n" : ": ");
  if (!p.unmatched.empty()) out += fmt::format("{}\n", fmt::join(p.unmatched, ", "));
  for (const auto& n : p.notes) out += "  note: " + n + "\n";
  return out;
}

}  // namespace rameno::mocap
