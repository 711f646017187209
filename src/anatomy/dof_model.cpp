#include "rameno/anatomy/dof_model.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

#include "rameno/math/euler.hpp"

namespace rameno::anatomy {

namespace {

// An axis letter in either case (sequences are written "XYZ" or "xyz").
int axis_of_letter(char c) {
  return math::axis_index(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
}

void check_sequence(std::string_view seq, const std::string& joint) {
  if (seq.empty() || seq.size() > 3) throw std::invalid_argument("joint \"" + joint + "\": sequence \"" + std::string(seq) + "\" must have 1 to 3 axes");
  bool seen[3] = {false, false, false};
  for (char c : seq) {
    const int a = axis_of_letter(c);
    if (a < 0) throw std::invalid_argument("joint \"" + joint + "\": sequence \"" + std::string(seq) + "\" may only use x, y, z");
    if (seen[a]) throw std::invalid_argument("joint \"" + joint + "\": sequence \"" + std::string(seq) + "\" repeats an axis");
    seen[a] = true;
  }
}

}  // namespace

DofModel DofModel::uniform(const model::Skeleton& skeleton, std::string_view sequence) {
  return DofModelBuilder(skeleton, {}, true, sequence).build();
}

DofModelBuilder::DofModelBuilder(const model::Skeleton& skeleton, const std::vector<JointDofSpec>& specs,
                                 bool others_move, std::string_view default_sequence) {
  check_sequence(default_sequence, "(default)");
  std::vector<const JointDofSpec*> by_joint(skeleton.joint_count(), nullptr);
  for (const auto& spec : specs) {
    const auto j = skeleton.find_joint(spec.joint);
    if (!j) throw std::invalid_argument("joint description names an unknown joint \"" + spec.joint + "\"");
    if (by_joint[static_cast<std::size_t>(j->value)])
      throw std::invalid_argument("joint \"" + spec.joint + "\" is described twice");
    check_sequence(spec.sequence, spec.joint);
    const Eigen::Matrix3d& f = spec.frame;
    if (!f.allFinite() || (f.transpose() * f - Eigen::Matrix3d::Identity()).norm() > 1e-6 || f.determinant() < 0)
      throw std::invalid_argument("joint \"" + spec.joint + "\": frame is not a right-handed orthonormal basis");
    by_joint[static_cast<std::size_t>(j->value)] = &spec;
  }
  DofModel& m = m_;
  m.joints_.resize(skeleton.joint_count());
  for (std::size_t ji = 0; ji < skeleton.joint_count(); ++ji) {
    const model::Joint& joint = skeleton.joints()[ji];
    JointDofs& jd = m.joints_[ji];
    jd.first = static_cast<std::int32_t>(m.dofs_.size());
    JointDofSpec fallback;
    const JointDofSpec* spec = by_joint[ji];
    if (!spec) {
      if (!others_move) continue;
      fallback.joint = joint.name;
      fallback.sequence = std::string(default_sequence);
      // The axes are those of the joint's H-Anim limitOrientation (the model axes unless the model
      // turns them, e.g. a calibrated hinge axis, docs/CALIBRATION.md), and its llimit/ulimit
      // (radians about those axes) apply when the model gives them.
      fallback.frame = joint.limit_orientation.normalized().toRotationMatrix();
      if (joint.llimit.size() == 3 && joint.ulimit.size() == 3) {
        for (int a = 0; a < 3; ++a) {
          const double lo = joint.llimit[static_cast<std::size_t>(a)], hi = joint.ulimit[static_cast<std::size_t>(a)];
          if (lo < hi) fallback.limits[static_cast<std::size_t>(a)] = Range{lo, hi};
        }
      }
      spec = &fallback;
    }
    jd.frame = spec->frame;
    jd.sequence = spec->sequence;
    for (std::size_t k = 0; k < spec->sequence.size(); ++k) {
      const int a = axis_of_letter(spec->sequence[k]);
      Dof d;
      d.name = std::string(1, static_cast<char>('x' + a));
      d.joint = model::JointId{static_cast<std::int32_t>(ji)};
      d.axis = spec->frame.col(a).normalized();
      d.order = static_cast<int>(k);
      d.lower = spec->limits[static_cast<std::size_t>(a)].lower;
      d.upper = spec->limits[static_cast<std::size_t>(a)].upper;
      d.static_stiffness = spec->static_stiffness[static_cast<std::size_t>(a)];
      if (!(d.lower <= d.upper)) throw std::invalid_argument("joint \"" + joint.name + "\": lower limit above upper limit on " + d.name);
      m.dofs_.push_back(std::move(d));
    }
    jd.count = static_cast<std::int32_t>(spec->sequence.size());
  }
  m.flip_.assign(m.dofs_.size(), -1);
}

DofModelBuilder& DofModelBuilder::set_flip(DofIndex d, DofIndex controller) {
  if (controller.value < 0 || static_cast<std::size_t>(controller.value) >= m_.size())
    throw std::out_of_range("DofModelBuilder::set_flip: the model has no DOF " + std::to_string(controller.value));
  m_.flip_.at(static_cast<std::size_t>(d.value)) = controller.value;
  return *this;
}

DofModelBuilder& DofModelBuilder::set_stiffness_model(std::shared_ptr<const StiffnessModel> m) {
  m_.stiffness_ = std::move(m);
  return *this;
}

std::optional<DofIndex> DofModel::find(const model::Skeleton& s, std::string_view joint, std::string_view axis) const {
  const auto j = s.find_joint(joint);
  if (!j || axis.size() != 1) return std::nullopt;
  const JointDofs& jd = joints_[static_cast<std::size_t>(j->value)];
  for (std::int32_t k = 0; k < jd.count; ++k)
    if (dofs_[static_cast<std::size_t>(jd.first + k)].name == axis) return DofIndex{jd.first + k};
  return std::nullopt;
}

std::string DofModel::label(const model::Skeleton& s, DofIndex d) const {
  const Dof& dof = this->dof(d);
  return s.joint(dof.joint).name + "." + dof.name;
}

Eigen::Quaterniond DofModel::joint_rotation(model::JointId j, std::span<const double> q) const {
  const JointDofs& jd = joints_[static_cast<std::size_t>(j.value)];
  Eigen::Quaterniond r = Eigen::Quaterniond::Identity();
  // Most joints of a humanoid rest during a solve: skip the trigonometry for them.
  bool moving = false;
  for (std::int32_t k = 0; k < jd.count; ++k) moving = moving || q[static_cast<std::size_t>(jd.first + k)] != 0.0;
  if (!moving) return r;
  // R = R(a_last) ... R(a_first): build from the outermost DOF inwards.
  for (std::int32_t k = jd.count; k-- > 0;) {
    const auto i = static_cast<std::size_t>(jd.first + k);
    r = r * Eigen::Quaterniond(Eigen::AngleAxisd(q[i], dofs_[i].axis));
  }
  return r;
}

void DofModel::to_pose(std::span<const double> q, model::Pose& pose) const {
  if (q.size() != dofs_.size()) throw std::invalid_argument("DofModel::to_pose: q has the wrong size");
  if (pose.joint_rotations.size() != joints_.size()) pose.joint_rotations.assign(joints_.size(), Eigen::Quaterniond::Identity());
  for (std::size_t j = 0; j < joints_.size(); ++j)
    pose.joint_rotations[j] = joint_rotation(model::JointId{static_cast<std::int32_t>(j)}, q);
}

Range DofModel::range(DofIndex d, std::span<const double> q) const {
  const Dof& dof = this->dof(d);
  Range r{dof.lower, dof.upper};
  const std::int32_t c = flip_.empty() ? -1 : flip_[static_cast<std::size_t>(d.value)];
  if (c >= 0 && std::abs(std::remainder(q[static_cast<std::size_t>(c)], 2 * std::numbers::pi)) > std::numbers::pi / 2) {
    // §8.1.1, fig. 8.1: the computed angle refers to the opposite end of the segment; judge it by
    // the range shifted by 180°.
    r.lower += std::numbers::pi;
    r.upper += std::numbers::pi;
  }
  return r;
}

void DofModel::clamp(DofIndex d, std::span<double> q) const {
  const Range r = range(d, q);
  double& v = q[static_cast<std::size_t>(d.value)];
  if (!std::isfinite(r.lower) || !std::isfinite(r.upper)) {
    v = std::clamp(v, r.lower, r.upper);
    return;
  }
  // Angles are periodic: compare with the range using the representative of v nearest to the
  // range's middle (a shifted range may lie beyond ±π). The result is that representative, so an
  // angle kept in its range also reads as within it, whatever multiple of 2π the increments added.
  const double mid = 0.5 * (r.lower + r.upper);
  const double rep = mid + std::remainder(v - mid, 2 * std::numbers::pi);
  v = std::clamp(rep, r.lower, r.upper);
}

double DofModel::stiffness(DofIndex d, std::span<const double> q) const {
  const double s = dof(d).static_stiffness;
  return stiffness_ ? s * stiffness_->evaluate(d, q) : s;
}

DofModel DofModel::without_limits() const {
  DofModel m = *this;
  for (auto& d : m.dofs_) {
    d.lower = -std::numeric_limits<double>::infinity();
    d.upper = std::numeric_limits<double>::infinity();
  }
  return m;
}

std::optional<DofIndex> DofModel::flip_controller(DofIndex d) const {
  const std::int32_t c = flip_.at(static_cast<std::size_t>(d.value));
  if (c < 0) return std::nullopt;
  return DofIndex{c};
}

}  // namespace rameno::anatomy
