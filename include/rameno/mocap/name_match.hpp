#pragma once
/// \file
/// Matching the names labs give their markers to the names a marker set or a model uses: the
/// subject prefix Vicon writes ("Daphnee:STER"), spellings that differ only in case and separators
/// ("R_ACRO", "r.acro", "RAcro"), and near names for typos ("r_deltiod" for "r_deltoid").
/// Used by the marker-set proposal (mocap/set_proposal.hpp) and by the binding's hints
/// (mocap/binding.hpp).

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace rameno::mocap {

/// The name without a subject prefix: the part after the last ':' ("Daphnee:STER" -> "STER"); the
/// name itself when it has no ':' or ends with one.
[[nodiscard]] std::string_view without_subject_prefix(std::string_view name);

/// The subject prefix ("Daphnee:", with its colon) that more than half of `names` start with and
/// that is the same for all of those, or "" when there is none.
[[nodiscard]] std::string common_subject_prefix(const std::vector<std::string>& names);

/// The name folded for comparison: letters lower-cased, digits kept, every other character
/// (separators '_', '-', '.', ' ', ':') dropped: "R_AC" and "r.ac" and "RAc" all fold to "rac".
[[nodiscard]] std::string fold_marker_name(std::string_view name);

/// Optimal-string-alignment distance (Levenshtein with adjacent transpositions counted as one
/// edit): "deltiod" -> "deltoid" is 1, "kitten" -> "sitting" 3.
[[nodiscard]] std::size_t edit_distance(std::string_view a, std::string_view b);

/// True when `a` and `b` may name the two sides of one landmark: compared case-insensitively, with
/// "right" and "left" read as "r" and "l", they differ in exactly one character, an 'r' in one and
/// an 'l' in the other ("r_deltoid"/"l_deltoid", "RAC"/"LAC", "EPICr"/"EPICl", "RightElbow"/
/// "LeftElbow").
[[nodiscard]] bool mirrored_names(std::string_view a, std::string_view b);

/// The candidates nearest `name`, in the candidates' order, at most `limit`: of those whose folded
/// forms are within an edit distance of max(1, length / 4) of the folded name (length: the shorter
/// folded form), the ones at the smallest distance — the folded-equal ones when there are any. A
/// candidate equal to `name`, and one that is only the other side of it (mirrored_names), is never
/// near. "r_deltiod" among the Sites gives {"r_deltoid"}, not also "l_deltoid" (two edits away).
[[nodiscard]] std::vector<std::string> near_names(std::string_view name, const std::vector<std::string>& candidates,
                                                  std::size_t limit = 3);

/// "; did you mean A?" / "; did you mean A or B?" / "" for no candidates: the tail of a message.
[[nodiscard]] std::string did_you_mean(const std::vector<std::string>& candidates);

}  // namespace rameno::mocap
