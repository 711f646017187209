#include "rameno/io/motion_x3d.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <pugixml.hpp>
#include <set>
#include <iterator>
#include <sstream>

#include "rameno/model/animation.hpp"
#include "rameno/report/export.hpp"
#include "support/synthetic_solve.hpp"
#include "rameno/io/hanim.hpp"
#include "rameno/math/euler.hpp"
#include "rameno/math/rotation.hpp"
#include "rameno/math/slerp.hpp"

namespace rameno::report {
namespace {

using namespace rameno::io;     // the formats under test
using namespace rameno::model;  // Motion and its curves

constexpr double kDeg = std::numbers::pi / 180.0;

const testing::SyntheticSolve& solve() {
  static const testing::SyntheticSolve s;
  return s;
}

std::vector<double> parse_numbers(const std::string& text) {
  std::string t = text;
  std::replace(t.begin(), t.end(), ',', ' ');
  std::istringstream in(t);
  std::vector<double> v;
  double x;
  while (in >> x) v.push_back(x);
  return v;
}

// The fields of the X3D 4 nodes rameno writes (ISO/IEC 19775-1:2023 and the HAnim component,
// 19775-1 §26), with the DEF/USE/containerField attributes every node has. An attribute outside
// this list is not X3D 4.
const std::map<std::string, std::set<std::string>> kFields = {
    {"HAnimHumanoid", {"name", "version", "loa", "info", "motionsEnabled", "translation", "rotation"}},
    {"HAnimJoint", {"name", "center", "llimit", "ulimit", "limitOrientation", "stiffness", "rotation", "translation"}},
    {"HAnimSegment", {"name", "mass", "centerOfMass"}},
    {"HAnimSite", {"name", "translation"}},
    {"HAnimMotion", {"description", "joints", "channels", "values", "frameDuration", "loop", "enabled"}},
    {"Transform", {"translation", "rotation"}},
    {"Shape", {}},
    {"Appearance", {}},
    {"Material", {"diffuseColor"}},
    {"Sphere", {"radius"}},
    {"Cylinder", {"radius", "height"}},
    {"TimeSensor", {"cycleInterval", "loop"}},
    {"PositionInterpolator", {"key", "keyValue"}},
    {"OrientationInterpolator", {"key", "keyValue"}},
    {"NavigationInfo", {"type"}},
    {"Background", {"skyColor"}},
    {"Viewpoint", {"description", "position", "orientation", "centerOfRotation"}},
    {"ROUTE", {"fromNode", "fromField", "toNode", "toField"}},
};
// Allowed containerField values per node type (where not the default).
const std::map<std::string, std::set<std::string>> kContainers = {
    {"HAnimJoint", {"children", "skeleton", "joints"}},
    {"HAnimSegment", {"children", "segments"}},
    {"HAnimSite", {"children", "sites"}},
    {"HAnimMotion", {"motions"}},
};
// ROUTE endpoints: (node type, field) → event type.
const std::map<std::pair<std::string, std::string>, std::string> kOut = {
    {{"TimeSensor", "fraction_changed"}, "SFFloat"},
    {{"PositionInterpolator", "value_changed"}, "SFVec3f"},
    {{"OrientationInterpolator", "value_changed"}, "SFRotation"},
};
const std::map<std::pair<std::string, std::string>, std::string> kIn = {
    {{"PositionInterpolator", "set_fraction"}, "SFFloat"},
    {{"OrientationInterpolator", "set_fraction"}, "SFFloat"},
    {{"HAnimJoint", "set_translation"}, "SFVec3f"},
    {{"HAnimJoint", "set_rotation"}, "SFRotation"},
    {{"Transform", "set_translation"}, "SFVec3f"},
};

struct Checked {
  std::map<std::string, pugi::xml_node> defs;
  std::size_t routes = 0;
};

// Structural validation against the X3D 4 subset above; returns the DEF table.
Checked validate_x3d(const pugi::xml_document& doc) {
  Checked c;
  const pugi::xml_node x3d = doc.child("X3D");
  EXPECT_STREQ(x3d.attribute("version").value(), "4.0");
  EXPECT_STREQ(x3d.attribute("profile").value(), "Immersive");
  bool hanim_component = false;
  for (const auto comp : x3d.child("head").children("component"))
    hanim_component |= std::string(comp.attribute("name").value()) == "HAnim";
  EXPECT_TRUE(hanim_component);
  const pugi::xml_node scene = x3d.child("Scene");
  EXPECT_TRUE(scene);
  std::vector<pugi::xml_node> routes;
  // Document order, as a browser reads it: a USE must come after its DEF.
  const auto visit = [&](auto&& self, pugi::xml_node n) -> void {
    for (const auto child : n.children()) {
      if (child.type() != pugi::node_element) continue;
      const std::string type = child.name();
      const auto f = kFields.find(type);
      EXPECT_NE(f, kFields.end()) << "unexpected element <" << type << ">";
      if (f == kFields.end()) continue;
      for (const auto a : child.attributes()) {
        const std::string an = a.name();
        if (an == "DEF" || an == "USE") continue;
        if (an == "containerField") {
          const auto allowed = kContainers.find(type);
          EXPECT_TRUE(allowed != kContainers.end() && allowed->second.count(a.value())) << type << " in " << a.value();
          continue;
        }
        EXPECT_TRUE(f->second.count(an)) << type << "." << an << " is not a field rameno may write";
      }
      if (type == "ROUTE") {
        routes.push_back(child);
        continue;
      }
      if (const char* def = child.attribute("DEF").value(); *def) {
        EXPECT_FALSE(c.defs.count(def)) << "DEF " << def << " twice";
        c.defs[def] = child;
      }
      if (const char* u = child.attribute("USE").value(); *u) {
        EXPECT_TRUE(c.defs.count(u)) << "USE " << u << " before its DEF";
        if (c.defs.count(u)) {
          EXPECT_STREQ(c.defs[u].name(), child.name());
        }
      }
      self(self, child);
    }
  };
  visit(visit, scene);
  for (const auto r : routes) {
    const std::string from = r.attribute("fromNode").value(), to = r.attribute("toNode").value();
    EXPECT_TRUE(c.defs.count(from)) << from;
    EXPECT_TRUE(c.defs.count(to)) << to;
    if (!c.defs.count(from) || !c.defs.count(to)) continue;
    const auto out = kOut.find({c.defs[from].name(), r.attribute("fromField").value()});
    const auto in = kIn.find({c.defs[to].name(), r.attribute("toField").value()});
    EXPECT_NE(out, kOut.end()) << from << "." << r.attribute("fromField").value();
    EXPECT_NE(in, kIn.end()) << to << "." << r.attribute("toField").value();
    if (out == kOut.end() || in == kIn.end()) continue;
    EXPECT_EQ(out->second, in->second) << "ROUTE " << from << " -> " << to;
    ++c.routes;
  }
  return c;
}

MotionSceneOptions options(const model::Skeleton& s) {
  MotionSceneOptions o;
  o.highlighted_sites = scapula_sites(s);
  for (const auto& m : testing::SyntheticSolve::kMarkers) o.site_spheres.push_back(m);
  o.reduction.rotation_rad = 0.5 * kDeg;
  o.reduction.position_m = 0.001;
  o.title = "synthetic ABD";
  return o;
}

TEST(MotionX3d, IsWellFormedX3d4WithInterpolatorsAndRoutes) {
  const auto& sy = solve();
  const model::Motion m = motion_from_solve(sy.record());
  MotionSceneReport rep;
  const std::string text = format_motion_x3d(sy.skeleton, m, options(sy.skeleton), &rep);
  pugi::xml_document doc;
  const auto res = doc.load_string(text.c_str());
  ASSERT_TRUE(res) << res.description() << " at byte " << res.offset;
  const Checked c = validate_x3d(doc);
  EXPECT_EQ(c.routes, rep.routes);

  const pugi::xml_node scene = doc.child("X3D").child("Scene");
  const pugi::xml_node clock = scene.find_child_by_attribute("TimeSensor", "DEF", "rameno_clock");
  ASSERT_TRUE(clock);
  EXPECT_NEAR(clock.attribute("cycleInterval").as_double(), m.duration(), 1e-9);
  EXPECT_STREQ(clock.attribute("loop").value(), "true");
  // One PositionInterpolator on the root joint, one OrientationInterpolator per moving joint.
  std::size_t moving = 0;
  for (std::size_t j = 1; j < sy.skeleton.joint_count(); ++j) moving += m.joint_moves(model::JointId{static_cast<std::int32_t>(j)}, 1e-9);
  std::size_t orientation = 0, to_root_translation = 0;
  for (const auto r : scene.children("ROUTE")) {
    if (std::string(r.attribute("toField").value()) == "set_rotation") ++orientation;
    if (std::string(r.attribute("toNode").value()) == "hanim_HumanoidRoot" &&
        std::string(r.attribute("toField").value()) == "set_translation")
      ++to_root_translation;
  }
  EXPECT_EQ(orientation, moving + 1);
  EXPECT_EQ(to_root_translation, 1u);
  // Every interpolator: as many keys as values, keys in [0, 1] from 0 to 1, non-decreasing.
  for (const char* type : {"PositionInterpolator", "OrientationInterpolator"}) {
    for (const auto in : scene.children(type)) {
      const auto keys = parse_numbers(in.attribute("key").value());
      const auto values = parse_numbers(in.attribute("keyValue").value());
      ASSERT_FALSE(keys.empty());
      EXPECT_EQ(values.size(), keys.size() * (std::string(type) == "PositionInterpolator" ? 3 : 4)) << in.attribute("DEF").value();
      EXPECT_EQ(keys.front(), 0.0);
      EXPECT_EQ(keys.back(), 1.0);
      EXPECT_TRUE(std::is_sorted(keys.begin(), keys.end()));
    }
  }
  // The scapula landmarks are drawn: a sphere inside each of their HAnimSites.
  for (const auto& name : scapula_sites(sy.skeleton)) {
    const pugi::xml_node site = doc.find_node([&](pugi::xml_node n) {
      return std::string(n.name()) == "HAnimSite" && name == n.attribute("name").value();
    });
    ASSERT_TRUE(site) << name;
    EXPECT_TRUE(site.child("Shape").child("Sphere")) << name;
  }
  EXPECT_LT(rep.rotation.keys, rep.rotation.samples);
}

TEST(MotionX3d, TheWrittenKeysReplayTheMotionWithinTheThreshold) {
  // Read the r_shoulder interpolator back from the text, interpolate as a browser does (SLERP on
  // the axis–angle values, linear in the key), and compare with every solved frame.
  const auto& sy = solve();
  const model::Motion m = motion_from_solve(sy.record());
  const std::string text = format_motion_x3d(sy.skeleton, m, options(sy.skeleton));
  pugi::xml_document doc;
  ASSERT_TRUE(doc.load_string(text.c_str()));
  const auto scene = doc.child("X3D").child("Scene");
  const auto oi = scene.find_child_by_attribute("OrientationInterpolator", "DEF", "rameno_turn_r_shoulder");
  ASSERT_TRUE(oi);
  const auto keys = parse_numbers(oi.attribute("key").value());
  const auto kv = parse_numbers(oi.attribute("keyValue").value());
  std::vector<Eigen::Quaterniond> values;
  for (std::size_t i = 0; i < keys.size(); ++i)
    values.push_back(math::quat_from_axis_angle(Eigen::Vector3d(kv[4 * i], kv[4 * i + 1], kv[4 * i + 2]), kv[4 * i + 3]));
  const model::JointId sh = sy.skeleton.joint_id("r_shoulder");
  double worst = 0.0;
  for (std::size_t f = 0; f < m.frame_count(); ++f) {
    const double u = (m.times[f] - m.times.front()) / m.duration();
    std::size_t i = 0;
    while (i + 2 < keys.size() && keys[i + 1] < u) ++i;
    const double s = std::clamp((u - keys[i]) / (keys[i + 1] - keys[i]), 0.0, 1.0);
    worst = std::max(worst, math::angle_between(math::slerp(values[i], values[i + 1], s), m.rotation(f, sh)));
  }
  EXPECT_LE(worst, 0.5 * kDeg + 1e-6);  // 7 significant digits in the file
  EXPECT_LT(keys.size(), m.frame_count());
}

TEST(MotionX3d, ReadsBackAsTheSameSkeleton) {
  const auto& sy = solve();
  const model::Motion m = motion_from_solve(sy.record());
  for (const bool vrml : {false, true}) {
    const std::string text = vrml ? format_motion_vrml(sy.skeleton, m, options(sy.skeleton))
                                  : format_motion_x3d(sy.skeleton, m, options(sy.skeleton));
    std::vector<Warning> w;
    auto back = parse_hanim(text, vrml ? "motion.wrl" : "motion.x3d", {}, &w);
    ASSERT_TRUE(back.ok()) << back.error().to_string();
    ASSERT_EQ(back->joint_count(), sy.skeleton.joint_count());
    for (std::size_t j = 0; j < sy.skeleton.joint_count(); ++j) {
      EXPECT_EQ(back->joints()[j].name, sy.skeleton.joints()[j].name);
      EXPECT_LT((back->joints()[j].center - sy.skeleton.joints()[j].center).norm(), 1e-6);
    }
    ASSERT_EQ(back->site_count(), sy.skeleton.site_count());
    for (std::size_t i = 0; i < sy.skeleton.site_count(); ++i) {
      EXPECT_EQ(back->sites()[i].name, sy.skeleton.sites()[i].name);
      EXPECT_LT((back->sites()[i].position - sy.skeleton.sites()[i].position).norm(), 1e-6);
    }
    EXPECT_EQ(back->segments().size(), sy.skeleton.segments().size());
  }
}

TEST(MotionVrml, DeclaresTheHanimProtosAndRoutesEveryInterpolator) {
  const auto& sy = solve();
  const model::Motion m = motion_from_solve(sy.record());
  MotionSceneReport rep;
  const std::string text = format_motion_vrml(sy.skeleton, m, options(sy.skeleton), &rep);
  EXPECT_TRUE(text.starts_with("#VRML V2.0 utf8\n"));
  for (const char* proto : {"PROTO Humanoid [", "PROTO Joint [", "PROTO Segment [", "PROTO Site ["})
    EXPECT_NE(text.find(proto), std::string::npos) << proto;
  std::size_t routes = 0, pos = 0;
  while ((pos = text.find("\nROUTE ", pos)) != std::string::npos) {
    ++routes;
    ++pos;
  }
  EXPECT_EQ(routes, rep.routes);
  EXPECT_EQ(rep.routes, 2 * rep.interpolators);
  EXPECT_NE(text.find("TimeSensor {"), std::string::npos);
  EXPECT_NE(text.find("ROUTE rameno_turn_r_shoulder.value_changed TO hanim_r_shoulder.set_rotation"), std::string::npos);
  // VRML97 identifiers may not hold '.'.
  EXPECT_EQ(text.find("DEF hanim_r_shoulder."), std::string::npos);
}

TEST(MotionX3d, HanimMotionCarriesBvhStyleChannelsForEveryFrame) {
  const auto& sy = solve();
  const model::Motion m = motion_from_solve(sy.record());
  MotionSceneOptions o = options(sy.skeleton);
  o.animation = X3dAnimation::hanim_motion;
  const std::string text = format_motion_x3d(sy.skeleton, m, o);
  pugi::xml_document doc;
  ASSERT_TRUE(doc.load_string(text.c_str()));
  validate_x3d(doc);
  const auto head = doc.child("X3D").child("head");
  EXPECT_STREQ(head.find_child_by_attribute("component", "name", "HAnim").attribute("level").value(), "2");
  const auto motion = doc.find_node([](pugi::xml_node n) { return std::string(n.name()) == "HAnimMotion"; });
  ASSERT_TRUE(motion);
  EXPECT_STREQ(motion.attribute("containerField").value(), "motions");
  std::istringstream jn(motion.attribute("joints").value());
  std::vector<std::string> joints{std::istream_iterator<std::string>(jn), {}};
  ASSERT_FALSE(joints.empty());
  EXPECT_EQ(joints.front(), "humanoid_root");  // ISO 19774 names, as HAnimMotion looks them up
  const auto values = parse_numbers(motion.attribute("values").value());
  const std::size_t per_frame = 6 + 3 * (joints.size() - 1);
  ASSERT_EQ(values.size(), per_frame * m.frame_count());
  EXPECT_NEAR(motion.attribute("frameDuration").as_double(), m.duration() / static_cast<double>(m.frame_count() - 1), 1e-9);
  // No interpolators compete with it for the joints.
  EXPECT_FALSE(doc.child("X3D").child("Scene").child("OrientationInterpolator"));
  // Rebuild r_shoulder's rotation from its Z, X, Y degrees: R = Rz Rx Ry.
  const auto it = std::find(joints.begin(), joints.end(), "r_shoulder");
  ASSERT_NE(it, joints.end());
  const std::size_t col = 6 + 3 * static_cast<std::size_t>(it - joints.begin() - 1);
  const model::JointId sh = sy.skeleton.joint_id("r_shoulder");
  const Eigen::Vector3d c = sy.skeleton.joint(sy.skeleton.root()).center;
  for (std::size_t f = 0; f < m.frame_count(); ++f) {
    const double* row = values.data() + f * per_frame;
    const Eigen::Quaterniond r = Eigen::AngleAxisd(row[col] * kDeg, Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(row[col + 1] * kDeg, Eigen::Vector3d::UnitX()) *
                                 Eigen::AngleAxisd(row[col + 2] * kDeg, Eigen::Vector3d::UnitY());
    EXPECT_LT(math::angle_between(r, m.rotation(f, sh)), 1e-6);
    // The root's position channels are its translation field, T + P c − c.
    const Eigen::Vector3d t = m.root_translation[f] + m.root_rotation[f] * c - c;
    EXPECT_LT((Eigen::Vector3d(row[0], row[1], row[2]) - t).norm(), 1e-6);
  }
}

TEST(MotionX3d, RefusesAMotionOfAnotherSkeleton) {
  const auto& sy = solve();
  model::Motion m(3, 2, 10.0);
  EXPECT_THROW((void)format_motion_x3d(sy.skeleton, m), std::invalid_argument);
  EXPECT_THROW((void)format_motion_vrml(sy.skeleton, m), std::invalid_argument);
}

}  // namespace
}  // namespace rameno::report
