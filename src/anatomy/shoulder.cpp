#include "rameno/anatomy/shoulder.hpp"

#include <numbers>
#include <stdexcept>

namespace rameno::anatomy {

std::string_view to_string(ShoulderModel m) {
  switch (m) {
    case ShoulderModel::none: return "none";
    case ShoulderModel::model1: return "model1";
    case ShoulderModel::model2: return "model2";
  }
  return "none";
}

std::optional<ShoulderModel> parse_shoulder_model(std::string_view name) {
  if (name == "none") return ShoulderModel::none;
  if (name == "model1") return ShoulderModel::model1;
  if (name == "model2") return ShoulderModel::model2;
  return std::nullopt;
}

namespace {

constexpr const char* kSC = "r_sternoclavicular";
constexpr const char* kAC = "r_acromioclavicular";
constexpr const char* kGH = "r_shoulder";

Range deg(double lo, double hi) { return Range{lo * std::numbers::pi / 180.0, hi * std::numbers::pi / 180.0}; }

Dependency dep1(const char* name, const char* joint, char axis, std::vector<double> keys, std::vector<double> values,
                const char* source) {
  Dependency d;
  d.name = name;
  d.controllers = {DofRef{joint, axis}};
  d.keys = {std::move(keys)};
  d.values = std::move(values);
  d.source = source;
  return d;
}

// Tables 8.1–8.11 (§8.3.8), keys and values exactly as printed; the angle rows of the tables are
// these keys on the ranges of §8.2.
Dependency t81() { return dep1("SCx", kSC, 'x', {0, 0.1, 0.95, 1}, {0.1, 1, 1, 0.5}, "table 8.1"); }
Dependency t82() { return dep1("SCz", kSC, 'z', {0, 0.1, 0.25, 1}, {1, 1, 0.2, 0.2}, "table 8.2"); }
Dependency t83() { return dep1("GHx", kGH, 'x', {0, 0.58, 0.75, 1}, {0.1, 0.1, 1, 1}, "table 8.3"); }
Dependency t84() { return dep1("GHz", kGH, 'z', {0, 0.58, 0.75, 1}, {0.1, 0.1, 1, 1}, "table 8.4"); }
Dependency t85() { return dep1("SCy", kSC, 'y', {0, 0.1, 0.8, 1}, {0.1, 1, 1, 0.1}, "table 8.5"); }
Dependency t86() { return dep1("SCz", kSC, 'z', {0, 0.2, 0.9, 1}, {0.1, 1, 1, 0.1}, "table 8.6"); }
Dependency t87() { return dep1("ACx", kAC, 'x', {0, 0.2, 0.8, 1}, {0.1, 0.5, 0.5, 0.1}, "table 8.7"); }
Dependency t88() { return dep1("ACy", kAC, 'y', {0, 0.8, 1}, {0.5, 0.5, 0.1}, "table 8.8"); }
Dependency t89() { return dep1("ACz", kAC, 'z', {0, 0.2, 0.9, 1}, {0.1, 0.5, 0.5, 0.3}, "table 8.9"); }
Dependency t811() { return dep1("GHy", kGH, 'y', {0, 0.1, 0.9, 1}, {0.1, 1, 1, 0.1}, "table 8.11"); }

Dependency t810() {
  Dependency d;
  d.name = "GHxz";
  d.controllers = {DofRef{kGH, 'x'}, DofRef{kGH, 'z'}};
  d.keys = {{0, 0.05, 0.2, 0.333, 0.5, 0.58, 0.95, 1},  // rows: GH x (flexion/extension)
            {0, 0.05, 0.3, 0.35, 0.75, 0.95, 1}};       // columns: GH z (abduction/adduction)
  d.values = {
      0.05, 0.05, 0.1, 0.1, 0.1, 0.1, 0.1,  //
      0.05, 0.05, 0.1, 0.5, 0.5, 0.5, 0.1,  //
      0.05, 0.05, 0.5, 1,   1,   1,   0.1,  //
      0.05, 0.2,  0.5, 1,   1,   1,   0.1,  //
      0.1,  0.5,  0.8, 1,   1,   1,   0.1,  //
      0.1,  1,    1,   1,   1,   1,   0.1,  //
      0.1,  1,    1,   1,   1,   1,   0.1,  //
      0.1,  0.1,  0.1, 0.1, 0.1, 0.1, 0.1,  //
  };
  d.source = "table 8.10";
  return d;
}

DofDescription dof(char axis, Range range, std::string meaning) {
  DofDescription d;
  d.axis = axis;
  d.range = range;
  d.meaning = std::move(meaning);
  return d;
}

void stiff(DofDescription& d, std::vector<Dependency> deps, std::string expression = {}) {
  d.stiffness.dependencies = std::move(deps);
  d.stiffness.expression = std::move(expression);
}

JointDescription sternoclavicular() {
  JointDescription j;
  j.joint = kSC;
  j.comment = "clavicle (§8.1.2): x along the clavicle, z = x × vertical, y = z × x";
  j.frame.axes = {
      {'x', AxisExpr::vector(PointRef::joint(kAC), PointRef::joint(kSC))},
      {'z', AxisExpr::cross(AxisExpr::axis_ref('x'), AxisExpr::vertical())},
      {'y', AxisExpr::cross(AxisExpr::axis_ref('z'), AxisExpr::axis_ref('x'))},
  };
  j.sequence = "xzy";
  j.dofs = {dof('x', deg(-30, 0), "axial rotation: the rotation of arm elevation (posterior rotation of the clavicle) -"),
            dof('z', deg(-45, 15), "depression + / elevation -"),
            dof('y', deg(-15, 45), "protraction + / retraction -")};
  return j;
}

JointDescription acromioclavicular() {
  JointDescription j;
  j.joint = kAC;
  j.comment = "scapula (§8.1.2, fig. 8.2): x = AC->TS, z normal to the plane AC-TS-AI, y = z × x";
  j.frame.axes = {
      {'x', AxisExpr::vector(PointRef::joint(kAC), PointRef::site("r_trigonum_spinae"))},
      {'z', AxisExpr::cross(AxisExpr::vector(PointRef::joint(kAC), PointRef::site("r_angulus_inferior")),
                            AxisExpr::vector(PointRef::joint(kAC), PointRef::site("r_trigonum_spinae")))},
      {'y', AxisExpr::cross(AxisExpr::axis_ref('z'), AxisExpr::axis_ref('x'))},
  };
  j.sequence = "xzy";
  j.dofs = {dof('x', deg(-15, 15), "anterior tilt + / posterior tilt - (about the spine of the scapula)"),
            dof('z', deg(-30, 0), "upward rotation of the scapula - / downward rotation +"),
            dof('y', deg(0, 15), "opening of the clavicle-scapula angle + (protraction of the scapula)")};
  return j;
}

JointDescription glenohumeral() {
  JointDescription j;
  j.joint = kGH;
  j.comment = "humerus (§8.1.2): y along the humerus, z normal to the plane GH-EM-EL, x = y × z";
  j.frame.axes = {
      {'y', AxisExpr::vector(PointRef::joint("r_elbow"), PointRef::joint(kGH))},
      {'z', AxisExpr::cross(AxisExpr::vector(PointRef::joint(kGH), PointRef::site("r_elbow_med")),
                            AxisExpr::vector(PointRef::joint(kGH), PointRef::site("r_elbow_lat")))},
      {'x', AxisExpr::cross(AxisExpr::axis_ref('y'), AxisExpr::axis_ref('z'))},
  };
  j.sequence = "yzx";
  j.dofs = {dof('y', deg(-90, 95), "internal rotation + / external rotation -"),
            dof('z', deg(-60, 120), "abduction + / adduction -"),
            dof('x', deg(-45, 90), "flexion + / extension -")};
  return j;
}

DofDescription& find(JointDescription& j, char axis) {
  for (auto& d : j.dofs)
    if (d.axis == axis) return d;
  return j.dofs.front();  // unreachable: every axis is listed above
}

}  // namespace

JointModelSet thesis_shoulder(ShoulderModel m) {
  JointModelSet set;
  set.name = std::string(to_string(m));
  set.mirror = true;
  JointDescription sc = sternoclavicular(), ac = acromioclavicular(), gh = glenohumeral();
  switch (m) {
    case ShoulderModel::none:
      set.description = "Shoulder frames, sequences and ranges of Stepan (2009) §8.1-§8.2 without dynamic stiffness; "
                        "limits off unless asked for.";
      set.limits = false;
      break;
    case ShoulderModel::model1:
      set.description = "Shoulder model 1 of Stepan (2009) §8.3.8, §9.3.2: rotation limits of §8.2 and every "
                        "dependency of tables 8.1-8.11.";
      set.limits = true;
      // SC x and AC z move in the second phase of elevation (§8.3.3): damped near their own limits
      // (8.1, 8.9) AND freed by any of the three signs of that phase (8.2, 8.3, 8.4).
      stiff(find(sc, 'x'), {t81(), t82(), t83(), t84()}, "SCx AND (SCz OR GHx OR GHz)");
      stiff(find(sc, 'y'), {t85()});
      stiff(find(sc, 'z'), {t86()});
      stiff(find(ac, 'x'), {t87()});
      stiff(find(ac, 'y'), {t88()});
      stiff(find(ac, 'z'), {t89(), t82(), t83(), t84()}, "ACz AND (SCz OR GHx OR GHz)");
      stiff(find(gh, 'x'), {t810()});
      stiff(find(gh, 'z'), {t810()});
      stiff(find(gh, 'y'), {t811()});
      break;
    case ShoulderModel::model2:
      set.description = "Shoulder model 2 of Stepan (2009) §8.3.8, §9.3.2: no rotation limits; only the "
                        "dependencies controlled by GH (tables 8.3, 8.4, 8.10, 8.11).";
      set.limits = false;
      stiff(find(sc, 'x'), {t83(), t84()}, "GHx OR GHz");
      stiff(find(ac, 'z'), {t83(), t84()}, "GHx OR GHz");
      stiff(find(gh, 'x'), {t810()});
      stiff(find(gh, 'z'), {t810()});
      stiff(find(gh, 'y'), {t811()});
      break;
  }
  set.joints = {std::move(sc), std::move(ac), std::move(gh)};
  return set;
}

JointModelSet default_joint_model_set(const model::Skeleton& skeleton, std::vector<Warning>* warnings) {
  const JointModelSet all = thesis_shoulder(ShoulderModel::none);
  JointModelSet set = all;
  set.mirror = false;
  set.joints.clear();
  for (const auto& j : all.expanded()) {
    if (!skeleton.find_joint(j.joint)) continue;
    try {
      (void)evaluate_frame(j.frame, skeleton, j.joint);
      set.joints.push_back(j);
    } catch (const std::invalid_argument& e) {
      if (warnings) warnings->push_back(warning(std::string(e.what()) + "; " + j.joint + " keeps its default frame"));
    }
  }
  return set;
}

}  // namespace rameno::anatomy
