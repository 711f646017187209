#include "rameno/anatomy/joint_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "rameno/anatomy/defaults.hpp"
#include "rameno/math/euler.hpp"

namespace rameno::anatomy {

const DofDescription* JointDescription::dof(char axis) const {
  for (const auto& d : dofs)
    if (d.axis == axis) return &d;
  return nullptr;
}

JointDescription mirror_joint(const JointDescription& j) {
  JointDescription m = j;
  m.joint = mirror_name(j.joint);
  m.frame = mirror_frame(j.frame);
  for (auto& d : m.dofs)
    for (auto& dep : d.stiffness.dependencies)
      for (auto& c : dep.controllers) c.joint = mirror_name(c.joint);
  if (!m.origin.empty()) m.origin += " (mirror image)";
  return m;
}

std::vector<JointDescription> JointModelSet::expanded() const {
  std::vector<JointDescription> out = joints;
  if (!mirror) return out;
  for (const auto& j : joints) {
    const std::string other = mirror_name(j.joint);
    if (other == j.joint) continue;  // a midline joint has no counterpart
    const bool explicit_other = std::any_of(joints.begin(), joints.end(), [&](const JointDescription& k) { return k.joint == other; });
    if (!explicit_other) out.push_back(mirror_joint(j));
  }
  return out;
}

namespace {

using math::axis_index;

[[noreturn]] void fail_joint(const std::string& ctx, const std::string& what) { throw std::invalid_argument(ctx + ": " + what); }

void check_sequence(const std::string& seq, const std::string& ctx) {
  if (seq.empty() || seq.size() > 3) fail_joint(ctx, "sequence \"" + seq + "\" must name 1 to 3 axes");
  bool seen[3] = {false, false, false};
  for (char c : seq) {
    const int a = axis_index(c);
    if (a < 0) fail_joint(ctx, "sequence \"" + seq + "\" may only use the axes x, y, z");
    if (seen[a]) fail_joint(ctx, "sequence \"" + seq + "\" names an axis twice");
    seen[a] = true;
  }
}

// Frames agree when each axis is within 1° of the other's.
bool same_frame(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  const double c = std::cos(1.0 * 3.14159265358979323846 / 180.0);
  for (int k = 0; k < 3; ++k)
    if (a.col(k).dot(b.col(k)) < c) return false;
  return true;
}

struct Described {
  model::JointId id;
  const JointDescription* desc;
  std::string ctx;
};

}  // namespace

BuiltJointModel build_joint_model(const model::Skeleton& skeleton, const JointModelSet& set, const JointModelOptions& options) {
  BuiltJointModel out;
  out.limits = options.limits.value_or(set.limits);
  const std::vector<JointDescription> joints = set.expanded();
  std::vector<JointDofSpec> specs;
  std::vector<int> spec_of(skeleton.joint_count(), -1);
  if (options.others_move) {
    specs = default_joint_specs(skeleton);
    for (std::size_t i = 0; i < specs.size(); ++i) spec_of[i] = static_cast<int>(i);
  }
  std::vector<Described> described;
  for (std::size_t n = 0; n < joints.size(); ++n) {
    const JointDescription& d = joints[n];
    const std::string ctx = (d.origin.empty() ? std::string() : d.origin + ": ") + "joint " + d.joint;
    const auto id = skeleton.find_joint(d.joint);
    if (!id) {
      if (n >= set.joints.size()) {
        out.warnings.push_back(ctx + ": the model has no such joint, so this mirror image is not used");
        continue;
      }
      fail_joint(ctx, "the model has no such joint");
    }
    if (std::any_of(described.begin(), described.end(), [&](const Described& x) { return x.id == *id; }))
      fail_joint(ctx, "the joint is described twice");
    const model::Joint& joint = skeleton.joint(*id);
    JointDofSpec spec = default_joint_spec(skeleton, *id);
    const bool hanim_limited = joint.llimit.size() == 3 && joint.ulimit.size() == 3;
    const Eigen::Matrix3d hanim_frame = joint.limit_orientation.normalized().toRotationMatrix();
    const std::array<Range, 3> hanim_limits = spec.limits;
    if (!d.frame.empty()) {
      const JointFrame f = evaluate_frame(d.frame, skeleton, ctx);
      spec.frame = f.basis;
      if (f.reversed_axis)
        out.warnings.push_back(ctx + ": axis " + std::string(1, *f.reversed_axis) +
                               " of the recipe gives a left-handed frame; it is reversed to make the frame right-handed");
    }
    if (!d.sequence.empty()) spec.sequence = d.sequence;
    check_sequence(spec.sequence, ctx);
    const bool hanim_usable = hanim_limited && same_frame(hanim_frame, spec.frame);
    if (hanim_limited && !hanim_usable && !d.frame.empty())
      out.warnings.push_back(ctx + ": its H-Anim llimit/ulimit are not used, because their limitOrientation differs from the "
                                   "joint's anatomical frame (give the ranges in the joint description)");
    spec.limits = {};
    for (int a = 0; a < 3; ++a)
      if (hanim_usable) spec.limits[static_cast<std::size_t>(a)] = hanim_limits[static_cast<std::size_t>(a)];
    bool listed[3] = {false, false, false};
    for (const DofDescription& dof : d.dofs) {
      const int a = axis_index(dof.axis);
      if (a < 0) fail_joint(ctx, std::string("\"") + dof.axis + "\" is not an axis x, y or z");
      if (listed[a]) fail_joint(ctx, std::string("DOF ") + dof.axis + " is described twice");
      listed[a] = true;
      if (spec.sequence.find(dof.axis) == std::string::npos)
        fail_joint(ctx, std::string("DOF ") + dof.axis + " is described but is not in the sequence \"" + spec.sequence + "\"");
      if (dof.range) {
        if (std::isnan(dof.range->lower) || std::isnan(dof.range->upper) || !(dof.range->lower <= dof.range->upper))
          fail_joint(ctx, std::string("DOF ") + dof.axis + ": the lower limit must not exceed the upper one");
        spec.limits[static_cast<std::size_t>(a)] = *dof.range;
      }
      if (dof.static_stiffness) {
        if (!(*dof.static_stiffness >= 0.0 && *dof.static_stiffness <= 1.0))
          fail_joint(ctx, std::string("DOF ") + dof.axis + ": the static stiffness must lie in [0, 1]");
        spec.static_stiffness[static_cast<std::size_t>(a)] = *dof.static_stiffness;
      }
    }
    if (spec_of[static_cast<std::size_t>(id->value)] >= 0) {
      specs[static_cast<std::size_t>(spec_of[static_cast<std::size_t>(id->value)])] = std::move(spec);
    } else {
      spec_of[static_cast<std::size_t>(id->value)] = static_cast<int>(specs.size());
      specs.push_back(std::move(spec));
    }
    described.push_back({*id, &d, ctx});
  }
  DofModelBuilder builder = [&] {
    try {
      return DofModelBuilder(skeleton, specs, options.others_move);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("joint description: ") + e.what());
    }
  }();
  // The stiffness below is compiled against the DOFs and reads their flips: both come first.
  const DofModel& dm = builder.current();
  for (const Described& x : described) {
    const JointDofs& jd = dm.joint(x.id);
    if (jd.count == 3 && x.desc->second_swing_flip)
      builder.set_flip(DofIndex{jd.first + 2}, DofIndex{jd.first + 1});
  }
  out.key_ranges.resize(dm.size());
  for (std::size_t i = 0; i < dm.size(); ++i) out.key_ranges[i] = Range{dm.dofs()[i].lower, dm.dofs()[i].upper};
  if (options.stiffness) {
    std::vector<DynamicStiffness::Input> inputs;
    for (const Described& x : described) {
      for (const DofDescription& dof : x.desc->dofs) {
        if (dof.stiffness.empty()) continue;
        const auto di = dm.find(skeleton, skeleton.joint(x.id).name, std::string(1, dof.axis));
        inputs.push_back({*di, dof.stiffness, x.ctx + ", DOF " + std::string(1, dof.axis)});
      }
    }
    if (!inputs.empty()) builder.set_stiffness_model(DynamicStiffness::compile(skeleton, dm, out.key_ranges, inputs));
  }
  out.dofs = std::move(builder).build();
  if (!out.limits) out.dofs = out.dofs.without_limits();
  return out;
}

math::EulerFrame joint_euler_frame(const DofModel& dm, model::JointId j) {
  const JointDofs& jd = dm.joint(j);
  if (jd.count != 3) throw std::invalid_argument("joint_euler_frame: the joint does not have three DOFs");
  const auto seq = math::parse_euler_sequence(jd.sequence);
  if (!seq) throw std::invalid_argument("joint_euler_frame: the joint's sequence is not an Euler sequence");
  return math::EulerFrame(*seq, jd.frame, math::EulerConvention::Extrinsic);
}

}  // namespace rameno::anatomy
