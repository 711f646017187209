#pragma once
/// \file
/// Anatomical joint frames computed from named model points (thesis §8.1.2, §8.4; SPEC §7, §9).
///
/// A frame recipe defines two or three of a joint's axes x, y, z, in order, each as
///  - a vector between two model points at rest (joint centres or Sites): `to − from`;
///  - a fixed direction of model space (e.g. the vertical +Y of H-Anim);
///  - a cross product `a × b` of two such expressions;
///  - an axis of the same frame defined earlier.
/// The evaluated frame is orthonormal and right-handed: the first axis of the recipe is kept
/// exactly, the second is made perpendicular to it (Gram–Schmidt) and the third is the
/// right-handed completion. A recipe whose own third axis points against that completion is a
/// left-handed recipe and is refused, unless FrameRecipe::complete_right_handed asks to reverse it
/// (legacy files, io/joint_description.hpp). Positions are model space at rest (metres); the
/// result's columns are the axes in model space, i.e. in the joint's parent frame at rest.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "rameno/model/skeleton.hpp"

namespace rameno::anatomy {

/// A named point of the model at rest: a joint centre or a Site position.
struct PointRef {
  enum class Kind : std::uint8_t { joint, site };
  Kind kind = Kind::joint;
  std::string name;

  static PointRef joint(std::string name) { return {Kind::joint, std::move(name)}; }
  static PointRef site(std::string name) { return {Kind::site, std::move(name)}; }
  bool operator==(const PointRef&) const = default;
};

/// One node of an axis expression. Value type: an expression owns its operands.
struct AxisExpr {
  enum class Op : std::uint8_t {
    vector,     ///< `to − from`, the vector from point `from` to point `to`
    direction,  ///< the fixed model-space direction `direction`
    cross,      ///< operands[0] × operands[1]
    axis,       ///< the axis `axis` of the same frame, defined earlier in the recipe
  };
  Op op = Op::vector;
  PointRef from, to;                                    ///< Op::vector
  Eigen::Vector3d direction = Eigen::Vector3d::UnitY();  ///< Op::direction, model space
  char axis = 'x';                                      ///< Op::axis: 'x', 'y' or 'z'
  std::vector<AxisExpr> operands;                       ///< Op::cross: exactly two

  static AxisExpr vector(PointRef from, PointRef to);
  static AxisExpr fixed(const Eigen::Vector3d& direction);
  /// The H-Anim vertical, +Y of model space (SPEC §2).
  static AxisExpr vertical() { return fixed(Eigen::Vector3d::UnitY()); }
  static AxisExpr cross(AxisExpr a, AxisExpr b);
  static AxisExpr axis_ref(char name);

  bool operator==(const AxisExpr&) const = default;
};

/// One axis of a recipe.
struct AxisDefinition {
  char name = 'x';            ///< 'x', 'y' or 'z'
  AxisExpr expr;
  std::size_t line = 0;       ///< source line in a joint description file (0 = unknown), for messages
  bool operator==(const AxisDefinition& o) const { return name == o.name && expr == o.expr; }
};

/// How a joint's frame is computed. An empty recipe means "the joint's default frame"
/// (anatomy/defaults.hpp).
struct FrameRecipe {
  std::vector<AxisDefinition> axes;  ///< in definition order: two or three distinct axes
  /// Reverse the recipe's third axis when it would make the frame left-handed, instead of
  /// refusing the recipe (JointFrame::reversed_axis then names it). Used for files in the thesis's
  /// legacy syntax, whose own example orders a cross product for a left-handed frame (§8.4).
  bool complete_right_handed = false;

  [[nodiscard]] bool empty() const { return axes.empty(); }
  bool operator==(const FrameRecipe&) const = default;
};

/// Largest departure from perpendicular (rad) tolerated between the axes a recipe computes before
/// they are orthonormalised. The thesis's recipes are perpendicular by construction (§8.1.2
/// "Shrnutí"); on a subject's model the GH axis and the epicondyle plane are only nearly so.
inline constexpr double kMaxAxisSkewRad = 15.0 * 3.14159265358979323846 / 180.0;

/// An evaluated frame.
struct JointFrame {
  /// Columns: the x, y, z axes in model space at rest; right-handed and orthonormal.
  Eigen::Matrix3d basis = Eigen::Matrix3d::Identity();
  /// Largest |angle − 90°| (rad) between the recipe's axes before orthonormalisation.
  double skew_rad = 0.0;
  /// The axis reversed to make the frame right-handed (only with complete_right_handed).
  std::optional<char> reversed_axis;
};

/// Evaluates `recipe` on the rest pose of `skeleton`. Throws std::invalid_argument with a message
/// that starts with `context` (e.g. "shoulder.xml:12: joint r_shoulder") and says what is wrong:
/// an unknown joint or Site, an axis defined twice or referenced before its definition, fewer
/// than two axes, coincident points, parallel cross-product operands, axes skewed by more than
/// kMaxAxisSkewRad, or a left-handed recipe.
JointFrame evaluate_frame(const FrameRecipe& recipe, const model::Skeleton& skeleton, std::string_view context = {});

/// The name of the same structure on the other side: "r_…" ↔ "l_…"; other names unchanged.
std::string mirror_name(std::string_view name);

/// The recipe of the mirror-image joint (left ↔ right, model x → −x). Every point is renamed with
/// `rename` (default mirror_name), and signs are arranged so that the mirrored frame is
/// B_l = −M B_r with M = diag(−1, 1, 1) on a symmetric model: right-handed again, and every
/// joint angle keeps its anatomical meaning and sign on both sides (a rotation by θ about axis a
/// mirrors to a rotation by θ about −M a). A vector between points, or a cross product with one
/// fixed-direction or vector operand and one axis operand, is reversed; cross products of two
/// vectors or of two axes are kept.
FrameRecipe mirror_frame(const FrameRecipe& recipe,
                         const std::function<std::string(std::string_view)>& rename = mirror_name);

}  // namespace rameno::anatomy
