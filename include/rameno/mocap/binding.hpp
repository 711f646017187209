#pragma once
/// \file
/// Binding a marker set (mocap/marker_set.hpp) to a skeleton and a trial: for every trial marker
/// the model Site it drives, its weight, label and role. One BoundMarker type serves the whole
/// path: the binding (trial order), the solver's ordering (tracked first, then the markers left
/// out for validation), the Plan's markers (ik/plan.hpp) and calibration's markers (bind_marker).

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rameno/core/result.hpp"
#include "rameno/mocap/gaps.hpp"
#include "rameno/mocap/marker_set.hpp"
#include "rameno/mocap/marker_trial.hpp"
#include "rameno/model/skeleton.hpp"

namespace rameno::mocap {

/// One trial marker bound to a model Site. The first five fields are what a solver reads.
struct BoundMarker {
  std::size_t marker = 0;       ///< column in the MarkerTrial (marker_names index)
  model::SiteId site;
  double weight = 1.0;
  std::string label;            ///< the set's short name where it defines one, else the trial's marker name
  bool root = false;            ///< places the root in this solve (role root and not excluded)
  std::size_t set_index = 0;    ///< entry in MarkerSet::markers
  std::string name;             ///< the trial's marker name
  std::string entry_name;       ///< the set entry's name (differs from `name` when matched by alias or prefix)
  std::vector<std::string> aliases;  ///< the set entry's aliases
  std::optional<std::string> short_name;
  MarkerRole role = MarkerRole::none;
  bool excluded = false;        ///< left out of the solve, reported to validate the model (--exclude-markers)
  std::string group;            ///< the set entry's rigid group (MarkerSpec::group); empty: its Site's segment
  bool operator==(const BoundMarker&) const = default;
};

struct ResolveOptions {
  /// Match "Subject:NAME" (Vicon writes the subject as a prefix) to the entry NAME when the full
  /// name matches nothing.
  bool strip_subject_prefix = true;
};

/// Bound markers: in trial column order from resolve_marker_set; in solver order (tracked first,
/// then the excluded ones) from for_solve().
struct MarkerBinding {
  std::vector<BoundMarker> markers;
  /// Set entries that drive nothing because of a near-miss name: a Site the model lacks, one edit
  /// or so from a Site it has, or a marker the trial lacks, near a trial marker the set does not
  /// list ("r_deltiod" for "r_deltoid"). One message each, ending "did you mean …?"; a solve fails
  /// on them (ik::make_solve_problem). A technical marker (MarkerSpec::segment), whose Site
  /// calibration creates, is never a typo.
  std::vector<std::string> typos;
  /// Every set entry that drives no Site — its Site missing from the model, or its marker from the
  /// trial (probed landmarks, which live in static trials, aside) — one message each, with the near
  /// names where there are any: what `rameno solve --strict` refuses.
  std::vector<std::string> unused_entries;

  /// Index into `markers` by trial marker name, set entry name, alias or short name.
  [[nodiscard]] std::optional<std::size_t> find(std::string_view key) const;
  /// Indices for an ordered list such as "EL,EM,D" (commas, spaces around keys ignored), in that
  /// order. Throws std::invalid_argument naming the first unknown or repeated key and the keys
  /// that would be accepted.
  [[nodiscard]] std::vector<std::size_t> select(std::string_view comma_list) const;
  [[nodiscard]] std::vector<std::size_t> select(const std::vector<std::string>& keys) const;
  /// Indices of the bound markers with `role` (e.g. the markers that place the root).
  [[nodiscard]] std::vector<std::size_t> with_role(MarkerRole role) const;
  /// Markers the solver uses (not excluded).
  [[nodiscard]] std::size_t tracked() const;
  /// Indices of the excluded markers.
  [[nodiscard]] std::vector<std::size_t> excluded() const;
};

/// Trial column `column` bound to set entry `entry` and `site`: weight, role, names and label from
/// the entry (label: its short name, else the trial's marker name), `root` from its role. What
/// resolve_marker_set makes of each match; calibration (ik/calibrate.hpp) binds its markers with
/// it too, `site` left invalid for a Site the base model lacks and calibration creates. Throws
/// std::out_of_range for an entry or column that does not exist.
[[nodiscard]] BoundMarker bind_marker(const MarkerSet& set, std::size_t entry, const MarkerTrial& trial,
                                      std::size_t column, model::SiteId site = {});

/// Binds `set` to `skeleton` and `trial`. Nothing here is fatal: a trial marker the set does not
/// list (nor names in its "unmatched"), an entry whose Site the skeleton lacks, an entry the trial
/// does not contain, and a second trial marker matching an entry already bound are each reported
/// as a Warning (file = the trial's or the set's source path) and left out of the binding; a Site
/// or marker name that is near one the model or the trial has gets "did you mean …?"
/// (mocap/name_match.hpp) and is also listed in `typos`. Every bound marker with role root has
/// `root` set.
MarkerBinding resolve_marker_set(const MarkerSet& set, const model::Skeleton& skeleton, const MarkerTrial& trial,
                                 std::vector<Warning>* warnings = nullptr, const ResolveOptions& options = {});

/// The solver's order: the markers of positive weight, tracked ones first (trial order), then
/// those named in `excluded` (by any key find() takes), which are marked excluded and place
/// nothing. A ParseError (file = the trial's path) names an excluded key that is no bound marker.
Result<MarkerBinding> for_solve(const MarkerBinding& binding, const std::vector<std::string>& excluded,
                                const std::string& trial_path = {});

/// Markers that share a segment: the bound markers whose Sites hang on the same joint (they move
/// rigidly with it), in binding order; a marker whose set entry names a `group` (MarkerSpec::group)
/// goes into that group instead. Only groups of `min_markers` or more are returned: four for
/// rigid gap filling, which needs three donors seen besides the missing marker (mocap/gaps.hpp);
/// three for the rigidity and swap checks (mocap/outliers.hpp), where one bad marker of three
/// breaks both its distances.
std::vector<RigidGroup> rigid_groups_of(const MarkerBinding& binding, const model::Skeleton& skeleton,
                                        std::size_t min_markers = 4);

}  // namespace rameno::mocap
