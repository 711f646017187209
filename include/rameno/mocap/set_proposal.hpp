#pragma once
/// \file
/// Proposing a marker set for a lab's trial (`rameno markerset init`, docs/MARKERSETS.md, "Your
/// lab's set in five minutes"): each trial marker is matched to a model Site through reference
/// sets (the bundled ones, with the aliases labs use) and through the model's own Site names, by
/// name, by alias, by the name folded for case and separators, or — for a typo — by a near name;
/// a common subject prefix ("Daphnee:") is stripped. The proposal keeps the reference's roles,
/// rigid groups and the scaling rules whose markers it found, suggests the root markers when the
/// reference gives no three of them, and lists what it could not match.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "rameno/mocap/marker_set.hpp"
#include "rameno/model/skeleton.hpp"

namespace rameno::mocap {

/// How a trial marker was matched, best first.
enum class NameMatchKind {
  name,    ///< equal to a reference entry's name
  alias,   ///< equal to one of a reference entry's aliases
  folded,  ///< equal to a reference name or alias after folding case and separators (fold_marker_name)
  site,    ///< equal to a model Site's name, as it is or folded
  near,    ///< one edit from a reference name, alias or Site name of seven or more characters (a typo: check it)
};
/// "name", "alias", "folded", "site", "near".
[[nodiscard]] std::string_view to_string(NameMatchKind kind);

struct ProposedMarker {
  std::string trial_name;   ///< as the trial writes it, prefix included
  std::string name;         ///< the entry's name in the proposed set: the trial's, prefix stripped
  std::string site;         ///< the model Site it drives
  std::string matched;      ///< the reference name or alias, or the Site name, it matched
  std::string reference;    ///< the reference set's name; empty when matched to a model Site
  NameMatchKind kind = NameMatchKind::name;
};

struct SetProposal {
  /// The proposed set: one entry per matched marker, in trial order; validate() holds.
  MarkerSet set;
  std::string prefix;                     ///< the subject prefix stripped ("Daphnee:"), or ""
  std::vector<ProposedMarker> matched;    ///< in trial order
  /// Trial markers (prefix stripped) that nothing matched, in trial order.
  std::vector<std::string> unmatched;
  /// Why a trial marker that did match something was still left out (its Site taken by an
  /// earlier marker, a reference Site the model lacks): one line each.
  std::vector<std::string> notes;
  /// The entries (proposed names) that place the root, and why those.
  std::vector<std::string> root_markers;
  std::string root_reason;
  /// The reference set that matched the most markers (its scaling rules are kept), or "".
  std::string reference;
};

struct ProposalOptions {
  /// The proposed set's name and description.
  std::string name = "proposed", description;
  /// Accept near names (one edit, folded names of seven or more characters) as matches.
  bool near = true;
};

/// Proposes a set for the marker names of a trial. `references` are consulted in order (the first
/// that knows a marker names it); then the model's Sites. Each Site goes to one marker: the best
/// match (by NameMatchKind, then trial order); the others are unmatched, with a note. Root markers: the reference's when three
/// or more of them matched; otherwise the matched markers on the thorax (the joints above the
/// pelvis that carry the sternoclavicular joints: the ISB thorax), when there are three, else those
/// on the pelvis (the root joint and the joint below it carrying the sacroiliac Sites), else none
/// (root_reason says so). A pair of a scaling rule is kept when both its markers were matched
/// (renamed to the proposed names); a rule with no pair left is dropped.
[[nodiscard]] SetProposal propose_marker_set(const std::vector<std::string>& trial_names, const model::Skeleton& skeleton,
                                             const std::vector<MarkerSet>& references,
                                             const ProposalOptions& options = {});

/// What the proposal did, for people: prefix, reference, one line per matched marker (trial name
/// -> Site, how), the root markers and why, the unmatched markers and the notes.
[[nodiscard]] std::string format_proposal(const SetProposal& proposal);

}  // namespace rameno::mocap
