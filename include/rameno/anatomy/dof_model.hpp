#pragma once
/// \file
/// The degrees of freedom of a skeleton (thesis §7.3.3, §8.1): every moving joint is split into up
/// to three 1-DOF rotations about fixed axes of its joint frame. A DofModelBuilder makes one; the
/// DofModel it returns is immutable, so solvers on several threads share it read-only, and keep
/// the angles in a vector q indexed by DofIndex.
///
/// Composition (§8.1.1): a joint with DOFs applied to its segment in the order d1 (axial), d2
/// (swing 1), d3 (swing 2) has the rotation R = R(a3, q3) · R(a2, q2) · R(a1, q1), the axes a_k
/// being the joint frame's axes in model space at rest (= the parent's frame at rest). The axial
/// DOF is innermost, so it stays an axial rotation whatever the swing; the second swing turns the
/// already swung segment about an axis fixed in the parent.
///
/// Angles in radians. Limits are per DOF ("box" in Euler space, §6.5); the dynamic stiffness of
/// §8.3 is supplied by a StiffnessModel (anatomy/stiffness.hpp) evaluated from the whole q.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "rameno/model/pose.hpp"
#include "rameno/model/skeleton.hpp"

namespace rameno::anatomy {

struct DofIndex {
  std::int32_t value = -1;
  constexpr bool operator==(const DofIndex&) const = default;
};

/// One rotational degree of freedom.
struct Dof {
  std::string name;                 ///< axis name within its joint: "x", "y" or "z"
  model::JointId joint;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  ///< unit, model space at rest
  int order = 0;                    ///< 0 = applied first to the segment (innermost)
  double lower = -std::numeric_limits<double>::infinity();  ///< radians
  double upper = std::numeric_limits<double>::infinity();   ///< radians
  /// Constant factor on the solver's increment for this DOF (1 = free, 0 = fixed). Used to spread
  /// a chain's motion, e.g. over the vertebrae (§9.2.2, §8.3.7).
  double static_stiffness = 1.0;
  [[nodiscard]] bool limited() const { return lower > -std::numeric_limits<double>::infinity() || upper < std::numeric_limits<double>::infinity(); }
};

/// The DOFs of one joint.
struct JointDofs {
  /// Joint frame: columns are its x, y, z axes in model space at rest (right-handed, orthonormal).
  Eigen::Matrix3d frame = Eigen::Matrix3d::Identity();
  /// Application order of the axes to the segment, e.g. "yzx" for GH (§8.1.2): first letter innermost.
  std::string sequence;
  std::int32_t first = 0;           ///< index of the innermost DOF in DofModel::dofs()
  std::int32_t count = 0;           ///< 0 for a joint that does not move
};

/// Evaluates the dynamic stiffness of a DOF (§8.3) from the current angles of all DOFs.
/// Implementations are immutable and thread-safe.
class StiffnessModel {
 public:
  virtual ~StiffnessModel() = default;
  /// Stiffness in [0, 1] for DOF d (1 = free; rameno's meaning, SPEC §8), given all angles q.
  [[nodiscard]] virtual double evaluate(DofIndex d, std::span<const double> q) const = 0;
};

/// A (lower, upper) range in radians.
struct Range {
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
};

/// Specification of one joint's DOFs, used to build a DofModel.
struct JointDofSpec {
  std::string joint;                     ///< joint name (either H-Anim version)
  Eigen::Matrix3d frame = Eigen::Matrix3d::Identity();
  std::string sequence = "xyz";          ///< application order, innermost first; 1–3 distinct letters
  /// Limits per axis letter x, y, z (radians); infinite = unlimited.
  std::array<Range, 3> limits{};
  std::array<double, 3> static_stiffness{1.0, 1.0, 1.0};
};

class DofModel {
 public:
  /// A model without joints or DOFs (empty until a built model is assigned to it).
  DofModel() = default;

  /// Every joint with three DOFs about the model axes in the application order `sequence`
  /// (SPEC: until anatomical frames exist, a 3-DOF joint splits into rotations about x, y, z).
  /// H-Anim llimit/ulimit of the skeleton are honoured when present (radians, per local axis).
  /// The same as DofModelBuilder(skeleton, {}, true, sequence).build().
  static DofModel uniform(const model::Skeleton& skeleton, std::string_view sequence = "xyz");

  [[nodiscard]] std::size_t size() const { return dofs_.size(); }
  [[nodiscard]] const std::vector<Dof>& dofs() const { return dofs_; }
  [[nodiscard]] const Dof& dof(DofIndex d) const { return dofs_[static_cast<std::size_t>(d.value)]; }
  [[nodiscard]] const JointDofs& joint(model::JointId j) const { return joints_[static_cast<std::size_t>(j.value)]; }
  [[nodiscard]] std::size_t joint_count() const { return joints_.size(); }

  /// DOF by joint name (either H-Anim version) and axis name ("x", "y", "z").
  [[nodiscard]] std::optional<DofIndex> find(const model::Skeleton& s, std::string_view joint, std::string_view axis) const;
  /// "r_shoulder.z" style label (degrees columns in angles.csv).
  [[nodiscard]] std::string label(const model::Skeleton& s, DofIndex d) const;

  /// Rotation of joint j from its DOF angles (parent frame; identity for a fixed joint).
  [[nodiscard]] Eigen::Quaterniond joint_rotation(model::JointId j, std::span<const double> q) const;
  /// Writes every joint rotation of `pose` from q (root placement untouched). No allocation.
  void to_pose(std::span<const double> q, model::Pose& pose) const;

  /// Limits of DOF d in the current posture q. Overridable behaviour (the second-swing 180° shift,
  /// §8.1.1) is applied by the anatomy model that built this DofModel; the default is the box.
  [[nodiscard]] Range range(DofIndex d, std::span<const double> q) const;
  /// Clamps q[d] into range(d, q).
  void clamp(DofIndex d, std::span<double> q) const;

  /// Dynamic stiffness of d in posture q times its static stiffness; 1 without a model.
  [[nodiscard]] double stiffness(DofIndex d, std::span<const double> q) const;
  [[nodiscard]] const StiffnessModel* stiffness_model() const { return stiffness_.get(); }

  /// Switches the box limits off (SPEC §7 "limits on or off per run"); returns a copy.
  [[nodiscard]] DofModel without_limits() const;

  /// The DOF whose angle decides the second-swing flip of d (DofModelBuilder::set_flip); none for
  /// a DOF without one.
  [[nodiscard]] std::optional<DofIndex> flip_controller(DofIndex d) const;

 private:
  friend class DofModelBuilder;

  std::vector<Dof> dofs_;
  std::vector<JointDofs> joints_;       // indexed by JointId
  std::vector<std::int32_t> flip_;      // per DOF: controller index or -1
  std::shared_ptr<const StiffnessModel> stiffness_;
};

/// Makes a DofModel in two steps: the DOFs from per-joint specs, then what refers to DOF indices,
/// the second-swing flips and the stiffness model (compiled against the DOFs, so it can only come
/// once they exist). Each step checks its input; build() hands the immutable model over.
class DofModelBuilder {
 public:
  /// The DOFs of the specs; joints without a spec keep the uniform default (DofModel::uniform)
  /// when `others_move` is true, or do not move at all. Throws std::invalid_argument naming a bad spec.
  DofModelBuilder(const model::Skeleton& skeleton, const std::vector<JointDofSpec>& specs, bool others_move = true,
                  std::string_view default_sequence = "xyz");
  /// Starts from a built model, to derive one with another flip or stiffness model (the model
  /// given is a copy: it does not change).
  explicit DofModelBuilder(DofModel base) : m_(std::move(base)) {}

  /// The model as built so far: its DOF indices and labels for the steps that need them (e.g.
  /// DynamicStiffness::compile).
  [[nodiscard]] const DofModel& current() const { return m_; }

  /// Second-swing flip (§8.1.1): when the DOF `controller` (swing 1 of the same joint) is beyond
  /// ±90°, the range of d is shifted by 180°. Throws std::out_of_range for a DOF the model lacks.
  DofModelBuilder& set_flip(DofIndex d, DofIndex controller);
  /// The dynamic stiffness of §8.3 (null: none, every DOF free up to its static stiffness).
  DofModelBuilder& set_stiffness_model(std::shared_ptr<const StiffnessModel> m);

  /// The model; from a builder that is no longer needed (std::move(b).build()) without a copy.
  [[nodiscard]] DofModel build() const& { return m_; }
  [[nodiscard]] DofModel build() && { return std::move(m_); }

 private:
  DofModel m_;
};

}  // namespace rameno::anatomy
