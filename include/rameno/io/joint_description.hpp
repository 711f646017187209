#pragma once
/// \file
/// Joint description files (thesis §8.4, SPEC §9): the anatomical frames, Euler sequences, ranges
/// and dynamic stiffness the H-Anim model cannot hold (anatomy/joint_model.hpp). Two syntaxes,
/// told apart by content:
///
/// **rameno's own format** (well-formed XML, docs/SHOULDER.md "Joint description files"):
///
///     <rameno-joints version="1" name="model1" limits="on" mirror="on">
///       <description>…</description>
///       <joint name="r_shoulder" sequence="yzx" second-swing-flip="on">
///         <frame>
///           <axis name="y"><vector><from joint="r_elbow"/><to joint="r_shoulder"/></vector></axis>
///           <axis name="z"><cross><vector>…</vector><vector>…</vector></cross></axis>
///           <axis name="x"><cross><axis ref="y"/><axis ref="z"/></cross></axis>
///         </frame>
///         <dof axis="y" lower-deg="-90" upper-deg="95" static-stiffness="1" stiffness-floor="0">
///           <dependency name="GHy" on="r_shoulder.y" source="table 8.11">
///             <keys>0 0.1 0.9 1</keys><values>0.1 1 1 0.1</values>
///           </dependency>
///           <result>GHy</result>
///         </dof>
///       </joint>
///     </rameno-joints>
///
/// `<vector>` is `to − from`; `<direction>x y z</direction>` a fixed model-space direction;
/// `<cross>` the cross product of its two operands in order; `<axis ref>` an axis defined above.
/// A 2-D dependency names two DOFs in `on`, has two `<keys>` (rows = the first DOF) and its values
/// row-major. Angles are degrees; everything else is unitless. Unknown elements and attributes
/// are errors.
///
/// **The thesis's legacy syntax** exactly as §8.4 prints it — XML-like but not well formed:
/// `<name> x`, `<sequence> zyx` and `<result> A AND B OR C` have no closing tag (one is accepted
/// when present), tags are case-insensitive, whitespace and line breaks are free, `<!-- -->`
/// comments are skipped. One `<joint_coords>` block per joint; `<origin> <joint> NAME </joint>
/// </origin>` names the joint. Readings where the thesis is silent (docs/SHOULDER.md):
///  - `<vector> P Q </vector>` is P − Q, the position of the first point relative to the second,
///    so the printed example's x = TS − AC is the text's "AC→TS";
///  - `<cross> A B </cross>` is A × B; the last axis of a block is completed right-handed (the
///    printed example's y = x × z would make a left-handed frame), with a warning when reversed;
///  - `<joint> NAME i </joint>` inside `<dep>` is DOF i of that joint, 0 = x, 1 = y, 2 = z (the
///    printed dependency "ACx" on "r_acromioclavicular 0" belongs to DOF x);
///  - `<sequence>` is the order of application, innermost first, as the text's "xzy: first x,
///    then z, then y";
///  - `<result>`: AND = min, OR = max, `*` = product, AND before OR, parentheses.
/// rameno's extensions, written by the converter so that nothing is lost: `<direction> x y z
/// </direction>` as an axis operand; in `<DOF>`: `<range> lower upper </range>` (degrees),
/// `<static> s`, `<floor> s`; in `<joint_coords>`: `<flip> on|off`, `<handedness> complete|strict`;
/// before the blocks: `<limits> on|off`; a 2-D `<dep>` has two `<joint>` and two `<key>`
/// elements. Ranges missing from a legacy file come from the H-Anim model's llimit/ulimit.
///
/// Errors (ParseError with file, line, column and what was expected) for anything else; the
/// readers never allocate more than the file's size justifies. Semantic checks that need the model
/// (names of joints and Sites, frames) happen in anatomy::build_joint_model.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rameno/anatomy/joint_model.hpp"
#include "rameno/io/result.hpp"

namespace rameno::io {

enum class JointFileSyntax { xml, legacy };

/// The syntax of a joint description by its content, or nullopt when it is neither.
[[nodiscard]] std::optional<JointFileSyntax> detect_joint_file_syntax(std::string_view text);

/// Parses a joint description in either syntax; `file` names it in errors, warnings and the
/// origins ("file:line") recorded in the descriptions.
Result<anatomy::JointModelSet> parse_joint_description(std::string_view text, const std::string& file,
                                                       std::vector<Warning>* warnings = nullptr);
Result<anatomy::JointModelSet> parse_joint_description_xml(std::string_view text, const std::string& file,
                                                           std::vector<Warning>* warnings = nullptr);
Result<anatomy::JointModelSet> parse_joint_description_legacy(std::string_view text, const std::string& file,
                                                              std::vector<Warning>* warnings = nullptr);

/// Reads a joint description file (at most 64 MiB).
Result<anatomy::JointModelSet> read_joint_description(const std::string& path, std::vector<Warning>* warnings = nullptr);

/// rameno's XML form of `set` (mirror kept as a flag).
[[nodiscard]] std::string format_joint_description_xml(const anatomy::JointModelSet& set);

/// Why `set` cannot be written in the legacy syntax (a name with spaces or '<', no joint at all), or nullopt.
[[nodiscard]] std::optional<std::string> legacy_unwritable_reason(const anatomy::JointModelSet& set);
/// The legacy form of `set`: mirrored joints written out (the syntax has no mirror flag); names,
/// descriptions, meanings and sources as comments (not read back). Throws std::invalid_argument
/// with legacy_unwritable_reason() when it cannot be written.
[[nodiscard]] std::string format_joint_description_legacy(const anatomy::JointModelSet& set);

/// Writes `set` in `syntax` to `path` atomically, refusing to overwrite any of `inputs`.
/// Returns the error, if any.
Result<void> write_joint_description(const std::string& path, const anatomy::JointModelSet& set,
                                                   JointFileSyntax syntax, const std::vector<std::string>& inputs = {});

}  // namespace rameno::io
