#pragma once
/// \file
/// A marker set: which trial marker drives which model Site, with what weight (SPEC §4, thesis
/// §7.2.1, §7.3.1). Plain data; reading and writing the JSON file format (docs/MARKERSETS.md) and
/// binding a set to a skeleton and a trial live in io/marker_set.hpp.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rameno/mocap/probe.hpp"

namespace rameno::mocap {

/// What a marker is used for beyond tracking its own Site.
enum class MarkerRole {
  none,
  /// Places the humanoid's root (SPEC §5): the pelvis triangle, or thorax markers (IJ, PX, C7, T8).
  root,
};

/// "none" / "root".
std::string_view to_string(MarkerRole role);
/// Inverse of to_string(); nullopt for any other text.
std::optional<MarkerRole> parse_marker_role(std::string_view text);

struct MarkerSpec {
  /// Marker name as the trial writes it (TSV MARKER_NAMES, TRC, C3D POINT:LABELS).
  std::string name;
  /// The model Site it corresponds to (thesis §7.3.1: marker and Site share a name by default).
  std::string site;
  /// Relative weight of this marker in IK and registration; finite and >= 0 (0 = not tracked).
  double weight = 1.0;
  /// Short name for command lines and reports (thesis §9.1: D, EL, EM).
  std::optional<std::string> short_name;
  MarkerRole role = MarkerRole::none;
  /// For subject calibration: true when the marker sits on a palpable bony landmark, so the Site
  /// may be placed on the measured marker; false for soft-tissue, technical or virtual points;
  /// nullopt when the set does not say.
  std::optional<bool> landmark;
  /// For subject calibration: the segment (or the joint that moves it) carrying a technical marker
  /// — a cluster marker or any point the model has no Site for. Calibration then creates the Site
  /// `site` on that segment where the static trial measured the marker. nullopt: the Site must
  /// exist in the model.
  std::optional<std::string> segment;
  /// For subject calibration: true moves the Site to where the static trial measured the marker,
  /// false keeps it; nullopt = move it (anatomical landmarks too, after the functional fits:
  /// ik::CalibrationOptions::place_landmarks).
  std::optional<bool> place;
  /// Other names labs use for the same marker ("RAC", "R.AC"); matched when `name` is absent.
  std::vector<std::string> aliases;
  /// For a probed landmark (a virtual marker, `rameno calibrate --probing`): the three or more
  /// markers of the set, on the landmark's segment, whose rigid cluster it is expressed in
  /// (mocap/probe.hpp). Empty: a measured marker.
  std::vector<std::string> cluster;
  /// The rigid group the marker belongs to for the rigidity and swap checks and rigid gap filling
  /// (mocap::rigid_groups_of): markers with the same group are taken to keep their distances.
  /// Empty: the group of the segment its Site is on. A cluster carried by a segment it does not
  /// follow rigidly (an acromion cluster bound to the thorax) names its own group.
  std::string group;
  /// Free text: the anatomical landmark.
  std::string description;

  bool operator==(const MarkerSpec&) const = default;
};

/// A distance measured between two points, for scaling (ik/calibrate.hpp). A point is a marker of
/// the set (by name or alias) or a model joint centre written "joint:NAME".
struct ScalingPair {
  std::string a, b;
  bool operator==(const ScalingPair&) const = default;
};

/// One scale factor (docs/MARKERSETS.md, "scaling"; as OpenSim's Scale tool's measurements): the
/// ratio of the measured to the model's distances of `pairs`, averaged, scales the segments of
/// `joints` (each the segment the joint moves). A joint "*" stands for every joint no other rule
/// names.
struct ScalingRule {
  std::string name;
  std::vector<std::string> joints;
  std::vector<ScalingPair> pairs;
  /// The model axes (at rest) the rule's factor scales its joints' segments along: "xyz" (uniform,
  /// the default) or a subset, as OpenSim's Scale tool scales per axis. In the H-Anim frame x is
  /// the subject's width (to the left), y the height, z the depth (forward); the marker-set file
  /// may say "width", "height", "depth". A joint takes, per axis, the factor of the rule that
  /// scales it along that axis.
  std::string axes = "xyz";
  bool operator==(const ScalingRule&) const = default;
};

/// "joint:NAME" -> NAME; nullopt for a marker name.
std::optional<std::string_view> scaling_joint(std::string_view point);

struct MarkerSet {
  std::string name;
  std::string description;
  std::vector<MarkerSpec> markers;
  /// Scaling measurements for subject calibration; empty = the set gives none.
  std::vector<ScalingRule> scaling;
  /// Pointers used to probe the landmarks that have a `cluster` (docs/MARKERSETS.md, "probes").
  std::vector<ProbeDefinition> probes;
  /// Trial markers the set knowingly leaves untracked (what `rameno markerset init` could not match
  /// to a Site: box markers, technical markers of clusters): the binding does not warn about them.
  /// Compared as the trial writes them and without a "Subject:" prefix.
  std::vector<std::string> unmatched;
  /// File the set was read from (for messages); not part of equality.
  std::string source_path;

  /// Entry whose name or alias is `trial_name` (exact, case-sensitive).
  [[nodiscard]] std::optional<std::size_t> find_by_marker(std::string_view trial_name) const;
  /// Entry whose short name is `short_name`.
  [[nodiscard]] std::optional<std::size_t> find_by_short_name(std::string_view short_name) const;
  /// Entry found by marker name, alias or short name (validate() guarantees these never clash).
  [[nodiscard]] std::optional<std::size_t> find(std::string_view key) const;
  /// The trial column of entry `entry` among a trial's marker names: its name, else an alias, else
  /// the part after a "Subject:" prefix matching either; nullopt when none matches.
  [[nodiscard]] std::optional<std::size_t> column_in(std::size_t entry, const std::vector<std::string>& names) const;
  /// Indices of the entries with `role`.
  [[nodiscard]] std::vector<std::size_t> with_role(MarkerRole role) const;

  /// Why the set is inconsistent, or nullopt: every name, site non-empty; weights finite and >= 0;
  /// marker names, aliases and short names all distinct from each other across the whole set; a
  /// cluster names three or more other markers of the set; probes have distinct names, three or
  /// more distinct markers and finite coordinates.
  [[nodiscard]] std::optional<std::string> validate() const;

  bool operator==(const MarkerSet& o) const {
    if (probes.size() != o.probes.size()) return false;
    for (std::size_t i = 0; i < probes.size(); ++i)
      if (probes[i].name != o.probes[i].name || probes[i].markers != o.probes[i].markers ||
          probes[i].local != o.probes[i].local || probes[i].tip != o.probes[i].tip)
        return false;
    return name == o.name && description == o.description && markers == o.markers && scaling == o.scaling &&
           unmatched == o.unmatched;
  }
};

}  // namespace rameno::mocap
