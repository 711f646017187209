#include "rameno/io/motion_x3d.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <unordered_set>

#include "def_names.hpp"
#include "joint_contents.hpp"
#include "rameno/io/hanim.hpp"
#include "rameno/math/angle.hpp"
#include "rameno/math/euler.hpp"
#include "rameno/math/rotation.hpp"
#include "rameno/model/names.hpp"

namespace rameno::io {

using model::continuous_euler;
using model::KeyReduction;
using model::Keyframes;
using model::make_keyframes;

namespace {

using math::kDegPerRad;

// --- a small scene graph written in either encoding ---------------------------------------------

enum class Kind { sf, mf, string, strings };

struct Field {
  std::string name;
  Kind kind = Kind::sf;
  std::string value;                 // sf / mf: the numbers as text; string: the raw string
  std::vector<std::string> strings;  // strings
};

struct Node {
  std::string type, def, use;
  std::string container = "children";  // the parent's field this node belongs to
  std::vector<Field> fields;
  std::vector<Node> children;

  Node& sf(std::string name, std::string value) {
    fields.push_back({std::move(name), Kind::sf, std::move(value), {}});
    return *this;
  }
  Node& mf(std::string name, std::string value) {
    fields.push_back({std::move(name), Kind::mf, std::move(value), {}});
    return *this;
  }
  Node& str(std::string name, std::string value) {
    fields.push_back({std::move(name), Kind::string, std::move(value), {}});
    return *this;
  }
  Node& strs(std::string name, std::vector<std::string> values) {
    fields.push_back({std::move(name), Kind::strings, {}, std::move(values)});
    return *this;
  }
  Node& add(Node child, std::string field = "children") {
    child.container = std::move(field);
    children.push_back(std::move(child));
    return children.back();
  }
};

Node node(std::string type, std::string def = {}) {
  Node n;
  n.type = std::move(type);
  n.def = std::move(def);
  return n;
}

Node use(std::string type, std::string def) {
  Node n;
  n.type = std::move(type);
  n.use = std::move(def);
  return n;
}

// Fields holding a single node (SFNode); everything else that holds nodes is MFNode.
bool single_node_field(std::string_view f) {
  return f == "appearance" || f == "material" || f == "geometry" || f == "coord";
}

// X3D XML default containerField of the node types written here (19776-1 §5.1.2); HAnimMotion's
// ("motions") is written out all the same, since browsers older than X3D 4 do not know it.
std::string_view default_container(std::string_view type) {
  if (type == "Appearance") return "appearance";
  if (type == "Material") return "material";
  if (type == "Sphere" || type == "Cylinder") return "geometry";
  return "children";
}

std::string escape_single_quoted(std::string_view s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string string_literal(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + '"';
}

void indent(std::string& out, std::size_t level) { out.append(2 * std::min<std::size_t>(level, 60), ' '); }

void write_xml(const Node& n, std::string& out, std::size_t level) {
  indent(out, level);
  out += '<' + n.type;
  if (!n.def.empty()) out += " DEF='" + escape_single_quoted(n.def) + "'";
  if (!n.use.empty()) out += " USE='" + escape_single_quoted(n.use) + "'";
  for (const auto& f : n.fields) {
    std::string v;
    if (f.kind == Kind::strings) {
      for (const auto& s : f.strings) v += (v.empty() ? "" : " ") + string_literal(s);
    } else {
      v = f.value;
    }
    out += ' ' + f.name + "='" + escape_single_quoted(v) + "'";
  }
  if (n.container != default_container(n.type)) out += " containerField='" + n.container + "'";
  if (n.children.empty()) {
    out += "/>\n";
    return;
  }
  out += ">\n";
  for (const auto& c : n.children) write_xml(c, out, level + 1);
  indent(out, level);
  out += "</" + n.type + ">\n";
}

void write_vrml(const Node& n, std::string& out, std::size_t level) {
  if (!n.use.empty()) {
    out += "USE " + n.use + "\n";
    return;
  }
  if (!n.def.empty()) out += "DEF " + n.def + " ";
  out += n.type + " {\n";
  for (const auto& f : n.fields) {
    indent(out, level + 1);
    out += f.name + ' ';
    switch (f.kind) {
      case Kind::sf: out += f.value; break;
      case Kind::mf: out += "[ " + f.value + " ]"; break;
      case Kind::string: out += string_literal(f.value); break;
      case Kind::strings: {
        out += "[";
        for (const auto& s : f.strings) out += ' ' + string_literal(s);
        out += " ]";
        break;
      }
    }
    out += '\n';
  }
  // Children grouped by field, in the order the fields first appear.
  std::vector<std::string> order;
  for (const auto& c : n.children)
    if (std::find(order.begin(), order.end(), c.container) == order.end()) order.push_back(c.container);
  for (const auto& field : order) {
    indent(out, level + 1);
    if (single_node_field(field)) {
      out += field + ' ';
      for (const auto& c : n.children)
        if (c.container == field) write_vrml(c, out, level + 1);
      continue;
    }
    out += field + " [\n";
    for (const auto& c : n.children) {
      if (c.container != field) continue;
      indent(out, level + 2);
      write_vrml(c, out, level + 2);
    }
    indent(out, level + 1);
    out += "]\n";
  }
  indent(out, level);
  out += "}\n";
}

// --- numbers ----------------------------------------------------------------------------------

// Fixed-point with trailing zeros trimmed and no "-0".
std::string num(double v, int decimals) {
  std::string s = fmt::format("{:.{}f}", v, decimals);
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

std::string vec3_text(const Eigen::Vector3d& v, int decimals = 6) {
  return num(v.x(), decimals) + ' ' + num(v.y(), decimals) + ' ' + num(v.z(), decimals);
}

std::string numbers_text(const std::vector<double>& v, int decimals = 6) {
  std::string s;
  for (const double x : v) s += (s.empty() ? "" : " ") + num(x, decimals);
  return s;
}

std::string rotation(const Eigen::Quaterniond& q) {
  const Eigen::AngleAxisd aa = math::axis_angle_from_quat(q);
  if (aa.angle() == 0.0) return "0 0 1 0";
  return vec3_text(aa.axis(), 7) + ' ' + num(aa.angle(), 7);
}

std::string color(double r, double g, double b) { return num(r, 3) + ' ' + num(g, 3) + ' ' + num(b, 3); }

// --- the scene ----------------------------------------------------------------------------------

enum class Encoding { x3d, vrml97 };

struct Looks {
  std::string bone, joint, site, highlight, marker;  // DEF names of the shared Appearances
  std::unordered_set<std::string> defined;
};

Node shape(Looks& looks, const std::string& look, const Eigen::Vector3d& rgb, Node geometry) {
  Node s = node("Shape");
  if (looks.defined.insert(look).second) {
    Node a = node("Appearance", look);
    a.add(std::move(node("Material").sf("diffuseColor", color(rgb.x(), rgb.y(), rgb.z()))), "material");
    s.add(std::move(a), "appearance");
  } else {
    s.add(use("Appearance", look), "appearance");
  }
  s.add(std::move(geometry), "geometry");
  return s;
}

Node sphere(double r) { return std::move(node("Sphere").sf("radius", num(r, 4))); }

const Eigen::Vector3d kBone(0.86, 0.83, 0.74), kJoint(0.35, 0.37, 0.42), kSite(0.15, 0.42, 0.95),
    kHighlight(0.92, 0.12, 0.08), kMarker(1.0, 0.78, 0.0);

// The H-Anim 1.1 node PROTOs (Humanoid, Joint, Segment, Site) a VRML97 file declares before using them.
constexpr std::string_view kHanim11Protos = R"(PROTO Humanoid [
  field SFVec3f bboxCenter 0 0 0
  field SFVec3f bboxSize -1 -1 -1
  exposedField SFVec3f center 0 0 0
  exposedField MFNode humanoidBody [ ]
  exposedField MFString info [ ]
  exposedField MFNode joints [ ]
  exposedField SFString name ""
  exposedField SFRotation rotation 0 0 1 0
  exposedField SFVec3f scale 1 1 1
  exposedField SFRotation scaleOrientation 0 0 1 0
  exposedField MFNode segments [ ]
  exposedField MFNode sites [ ]
  exposedField SFVec3f translation 0 0 0
  exposedField SFString version "1.1"
  exposedField MFNode viewpoints [ ]
] {
  Transform {
    bboxCenter IS bboxCenter
    bboxSize IS bboxSize
    center IS center
    rotation IS rotation
    scale IS scale
    scaleOrientation IS scaleOrientation
    translation IS translation
    children [
      Group { children IS viewpoints }
      Group { children IS humanoidBody }
    ]
  }
}

PROTO Joint [
  exposedField SFVec3f center 0 0 0
  exposedField MFNode children [ ]
  exposedField MFFloat llimit [ ]
  exposedField SFRotation limitOrientation 0 0 1 0
  exposedField SFString name ""
  exposedField SFRotation rotation 0 0 1 0
  exposedField SFVec3f scale 1 1 1
  exposedField SFRotation scaleOrientation 0 0 1 0
  exposedField MFFloat stiffness [ 0 0 0 ]
  exposedField SFVec3f translation 0 0 0
  exposedField MFFloat ulimit [ ]
] {
  Transform {
    children IS children
    translation IS translation
    rotation IS rotation
    scale IS scale
    scaleOrientation IS scaleOrientation
    center IS center
  }
}

PROTO Segment [
  field SFVec3f bboxCenter 0 0 0
  field SFVec3f bboxSize -1 -1 -1
  exposedField SFVec3f centerOfMass 0 0 0
  exposedField MFNode children [ ]
  exposedField SFNode coord NULL
  exposedField MFNode displacers [ ]
  exposedField SFFloat mass 0
  exposedField MFFloat momentsOfInertia [ 0 0 0 0 0 0 0 0 0 ]
  exposedField SFString name ""
  eventIn MFNode addChildren
  eventIn MFNode removeChildren
] {
  Group {
    addChildren IS addChildren
    bboxCenter IS bboxCenter
    bboxSize IS bboxSize
    children IS children
    removeChildren IS removeChildren
  }
}

PROTO Site [
  eventIn MFNode addChildren
  eventIn MFNode removeChildren
  exposedField MFNode children [ ]
  exposedField SFString name ""
  exposedField SFVec3f center 0 0 0
  exposedField SFRotation rotation 0 0 1 0
  exposedField SFVec3f scale 1 1 1
  exposedField SFRotation scaleOrientation 0 0 1 0
  exposedField SFVec3f translation 0 0 0
  field SFVec3f bboxCenter 0 0 0
  field SFVec3f bboxSize -1 -1 -1
] {
  Transform {
    addChildren IS addChildren
    removeChildren IS removeChildren
    bboxCenter IS bboxCenter
    bboxSize IS bboxSize
    center IS center
    children IS children
    rotation IS rotation
    scale IS scale
    scaleOrientation IS scaleOrientation
    translation IS translation
  }
}

)";

// HAnimMotion finds joints by name, and X3D 4 browsers look the root up as humanoid_root (X_ITE
// maps HumanoidRoot to it and no other way round): with it, joints get their ISO 19774 names.
std::string written_name(const model::Joint& j, bool hanim_motion) {
  if (!hanim_motion) return j.name;
  const auto iso = model::joint_alias(j.name);
  const bool is_hanim1 = iso && std::any_of(model::joint_aliases().begin(), model::joint_aliases().end(),
                                            [&](const model::JointAlias& a) { return a.hanim1 == j.name; });
  return is_hanim1 ? std::string(*iso) : j.name;
}

bool listed(const std::vector<std::string>& v, const std::string& name) {
  return std::find(v.begin(), v.end(), name) != v.end();
}

using Route = std::array<std::string, 4>;  // from node, from field, to node, to field

/// One scene under construction: the humanoid's DEF names and node types, the keyframes, and the
/// nodes and ROUTEs gathered so far. DEF names are handed out in a fixed order (the humanoid's
/// joints, segments, sites, the humanoid, the looks, then the animation's nodes as they are
/// built): where two names collide that order decides which one gets the _2 suffix, so changing
/// it changes the file.
struct SceneBuilder {
  SceneBuilder(const model::Skeleton& skeleton, const model::Motion& motion, const MotionSceneOptions& options,
               Encoding enc)
      : s(skeleton), m(motion), o(options), x3d(enc == Encoding::x3d),
        hanim_motion(x3d && o.animation == X3dAnimation::hanim_motion),
        kf(make_keyframes(s, m, hanim_motion ? KeyReduction{} : o.reduction)), defs({}, x3d) {
    const auto& joints = s.joints();
    const auto& segs = s.segments();
    const auto& sites = s.sites();
    for (const auto& j : joints) joint_def.push_back(defs.make(o.def_prefix + j.name));
    for (std::size_t i = 0; i < segs.size(); ++i) {
      const std::string base = segs[i].name.empty() ? "segment_" + std::to_string(i) : segs[i].name;
      seg_def.push_back(defs.make(o.def_prefix + base));
    }
    for (const auto& site : sites) site_def.push_back(defs.make(o.def_prefix + site.name));
    humanoid_def = defs.make(o.def_prefix + (s.info().name.empty() ? std::string("humanoid") : s.info().name));
    looks = Looks{defs.make("rameno_bone_look"), defs.make("rameno_joint_look"), defs.make("rameno_site_look"),
                  defs.make("rameno_landmark_look"), defs.make("rameno_marker_look"), {}};

    JointContents contents = joint_contents(s);
    segs_of = std::move(contents.segments);
    direct_sites = std::move(contents.direct_sites);
    sites_of_seg = std::move(contents.segment_sites);
  }

  std::string build(MotionSceneReport* report_out) {
    Node humanoid = humanoid_node();
    add_environment();
    const std::string clock = defs.make("rameno_clock");
    if (hanim_motion)
      add_hanim_motion(humanoid);
    else
      add_interpolators(clock);
    if (o.measured_markers) add_measured_markers(clock);

    MotionSceneReport report;
    report.position = kf.position_stats;
    report.rotation = kf.rotation_stats;
    for (const auto& n : scene)
      if (n.type.ends_with("Interpolator")) ++report.interpolators;
    report.routes = routes.size();
    std::string out = x3d ? x3d_document(humanoid) : vrml_document(humanoid);
    if (report_out) *report_out = report;
    return out;
  }

  Node site_node(std::size_t i) {
    const auto& site = s.sites()[i];
    Node n = node(T_site, site_def[i]);
    n.str("name", site.name).sf("translation", vec3_text(site.position));
    if (listed(o.highlighted_sites, site.name))
      n.add(shape(looks, looks.highlight, kHighlight, sphere(o.highlight_radius_m)));
    else if (listed(o.site_spheres, site.name))
      n.add(shape(looks, looks.site, kSite, sphere(o.site_radius_m)));
    return n;
  }

  // Stick-figure geometry carried by joint j: its sphere and the bones to its children.
  std::vector<Node> geometry_of(std::size_t j) {
    std::vector<Node> out;
    if (!o.stick_figure) return out;
    const auto& joint = s.joints()[j];
    const Eigen::Vector3d c = joint.center;
    Node ball = node("Transform");
    ball.sf("translation", vec3_text(c)).add(shape(looks, looks.joint, kJoint, sphere(o.joint_radius_m)));
    out.push_back(std::move(ball));
    for (const auto& child : joint.children) {
      const Eigen::Vector3d d = s.joint(child).center - c;
      const double len = d.norm();
      if (len < 1e-3) continue;  // coincident centres (HumanoidRoot and sacroiliac): no bone
      Node bone = node("Transform");
      bone.sf("translation", vec3_text(c + 0.5 * d))
          .sf("rotation", rotation(math::quat_from_two_vectors(Eigen::Vector3d::UnitY(), d)))
          .add(shape(looks, looks.bone, kBone,
                     std::move(node("Cylinder").sf("radius", num(o.bone_radius_m, 4)).sf("height", num(len, 6)))));
      out.push_back(std::move(bone));
    }
    return out;
  }

  // Joint j with its segments, sites and, recursively, its children.
  Node joint_node(std::size_t j) {
    const auto& jt = s.joints()[j];
    const auto& segs = s.segments();
    Node n = node(T_joint, joint_def[j]);
    n.str("name", written_name(jt, hanim_motion)).sf("center", vec3_text(jt.center));
    if (!jt.llimit.empty()) n.mf("llimit", numbers_text(jt.llimit, 9));
    if (!jt.ulimit.empty()) n.mf("ulimit", numbers_text(jt.ulimit, 9));
    if (math::rotation_angle(jt.limit_orientation) > 0.0)
      n.sf("limitOrientation", rotation(jt.limit_orientation));
    if (jt.stiffness[0] != 0.0 || jt.stiffness[1] != 0.0 || jt.stiffness[2] != 0.0)
      n.mf("stiffness", numbers_text({jt.stiffness[0], jt.stiffness[1], jt.stiffness[2]}, 9));
    std::vector<Node> geometry = geometry_of(j);
    bool placed = geometry.empty();
    for (const std::size_t g : segs_of[j]) {
      Node seg = node(T_segment, seg_def[g]);
      if (!segs[g].name.empty()) seg.str("name", segs[g].name);
      if (segs[g].mass != 0.0) seg.sf("mass", num(segs[g].mass, 6));
      if (segs[g].center_of_mass != Eigen::Vector3d::Zero()) seg.sf("centerOfMass", vec3_text(segs[g].center_of_mass));
      if (!placed) {
        for (auto& gn : geometry) seg.add(std::move(gn));
        placed = true;
      }
      for (const std::size_t i : sites_of_seg[g]) seg.add(site_node(i));
      n.add(std::move(seg));
    }
    if (!placed) {
      Node seg = node(T_segment);
      for (auto& gn : geometry) seg.add(std::move(gn));
      n.add(std::move(seg));
    }
    for (const std::size_t i : direct_sites[j]) n.add(site_node(i));
    for (const auto& c : jt.children) n.add(joint_node(static_cast<std::size_t>(c.value)));
    return n;
  }

  // The humanoid, at rest: its own placement is folded into the root joint's curves.
  Node humanoid_node() {
    const auto& info = s.info();
    Node humanoid = node(T_humanoid, humanoid_def);
    if (!info.name.empty()) humanoid.str("name", info.name);
    humanoid.str("version", x3d ? "2.0" : "1.1");
    if (x3d && info.loa >= 0) humanoid.sf("loa", std::to_string(info.loa));
    if (!info.info.empty()) {
      std::vector<std::string> entries;
      for (const auto& [k, v] : info.info) entries.push_back(k + "=" + v);
      humanoid.strs("info", entries);
    }
    humanoid.add(joint_node(0), x3d ? "skeleton" : "humanoidBody");
    for (std::size_t j = 0; j < s.joints().size(); ++j) humanoid.add(use(T_joint, joint_def[j]), "joints");
    for (std::size_t g = 0; g < s.segments().size(); ++g) humanoid.add(use(T_segment, seg_def[g]), "segments");
    for (std::size_t i = 0; i < s.sites().size(); ++i) humanoid.add(use(T_site, site_def[i]), "sites");
    return humanoid;
  }

  // Navigation, background, the title (VRML97), and viewpoints from the front and from the right
  // of the subject's mean position and heading.
  void add_environment() {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (const auto& v : kf.root_translation.values) centre += v;
    centre = centre / static_cast<double>(kf.root_translation.values.size()) + s.joint(s.root()).center;
    Eigen::Vector3d facing = kf.rotations.front().values.front() * Eigen::Vector3d::UnitZ();
    facing.y() = 0.0;
    if (facing.norm() < 1e-6) facing = Eigen::Vector3d::UnitZ();
    facing.normalize();
    const Eigen::Vector3d right = facing.cross(Eigen::Vector3d::UnitY());  // the subject's right (−X at rest)
    const auto viewpoint = [&](const std::string& description, const Eigen::Vector3d& from) {
      // 3.6 m away at the root's height: the default 45° field of view then holds the whole figure.
      const Eigen::Vector3d eye = centre + 3.6 * from;
      // A Viewpoint looks along −Z; turn it about +Y to look back along −from.
      const double yaw = std::atan2(from.x(), from.z());
      Node v = node("Viewpoint");
      v.str("description", description).sf("position", vec3_text(eye, 4)).sf("orientation", "0 1 0 " + num(yaw, 6));
      if (x3d) v.sf("centerOfRotation", vec3_text(centre, 4));
      return v;
    };
    scene.push_back(std::move(node("NavigationInfo").strs("type", {"EXAMINE", "ANY"})));
    scene.push_back(std::move(node("Background").mf("skyColor", color(0.95, 0.95, 0.93))));
    scene.push_back(viewpoint("Subject front", facing));
    scene.push_back(viewpoint("Subject right side", right));
    if (!x3d && !o.title.empty()) scene.push_back(std::move(node("WorldInfo").str("title", o.title)));
  }

  // One value row per frame: the root's translation and ZXY angles, then every moving joint's.
  void add_hanim_motion(Node& humanoid) {
    std::string channels, joint_names;
    std::vector<std::vector<Eigen::Vector3d>> euler;
    for (const auto& rk : kf.rotations) {
      const std::string name = written_name(s.joint(rk.joint), hanim_motion);
      if (std::any_of(name.begin(), name.end(), [](char c) { return std::isspace(static_cast<unsigned char>(c)); }))
        throw std::invalid_argument("format_motion_x3d: HAnimMotion cannot name the joint \"" + name +
                                    "\" (its joints field is a space-separated list)");
      joint_names += (joint_names.empty() ? "" : " ") + name;
      channels += (channels.empty() ? "" : " ");
      channels += rk.joint == s.root() ? "6 Xposition Yposition Zposition Zrotation Xrotation Yrotation"
                                       : "3 Zrotation Xrotation Yrotation";
      euler.push_back(continuous_euler(rk.values, math::kZXY));
    }
    std::string values;
    const std::size_t n = kf.root_translation.values.size();
    values.reserve(n * euler.size() * 30);
    for (std::size_t f = 0; f < n; ++f) {
      for (std::size_t r = 0; r < euler.size(); ++r) {
        if (kf.rotations[r].joint == s.root()) values += vec3_text(kf.root_translation.values[f]) + ' ';
        values += num(euler[r][f].x() * kDegPerRad, 5) + ' ' + num(euler[r][f].y() * kDegPerRad, 5) + ' ' +
                  num(euler[r][f].z() * kDegPerRad, 5) + (f + 1 == n && r + 1 == euler.size() ? "" : " ");
      }
    }
    Node motion = node("HAnimMotion", defs.make("rameno_motion"));
    motion.str("description", o.title.empty() ? std::string("rameno solve") : o.title)
        .str("joints", joint_names)
        .str("channels", channels)
        .mf("values", values)
        .sf("frameDuration", num(n > 1 ? m.duration() / static_cast<double>(n - 1) : 1.0, 9))
        .sf("loop", "true")
        .sf("enabled", "true");
    humanoid.add(std::move(motion), "motions");
    humanoid.sf("motionsEnabled", "true");
  }

  // The clock of every interpolator: one cycle plays the whole motion.
  Node time_sensor(const std::string& clock) const {
    Node t = node("TimeSensor", clock);
    t.sf("cycleInterval", num(kf.cycle_interval_s, 9)).sf("loop", x3d ? "true" : "TRUE");
    return t;
  }

  // The clock, the root's path, and an OrientationInterpolator per moving joint.
  void add_interpolators(const std::string& clock) {
    scene.push_back(time_sensor(clock));
    const auto fractions = [](const std::vector<double>& k) { return numbers_text(k, 7); };
    Node path = node("PositionInterpolator", defs.make("rameno_root_path"));
    std::string kv;
    for (const auto& v : kf.root_translation.values) kv += (kv.empty() ? "" : ", ") + vec3_text(v);
    path.mf("key", fractions(kf.root_translation.keys)).mf("keyValue", kv);
    routes.push_back({clock, "fraction_changed", path.def, "set_fraction"});
    routes.push_back({path.def, "value_changed", joint_def[0], "set_translation"});
    scene.push_back(std::move(path));
    for (const auto& rk : kf.rotations) {
      Node oi = node("OrientationInterpolator", defs.make("rameno_turn_" + s.joint(rk.joint).name));
      std::string values;
      for (const auto& q : rk.values) values += (values.empty() ? "" : ", ") + rotation(q);
      oi.mf("key", fractions(rk.keys)).mf("keyValue", values);
      routes.push_back({clock, "fraction_changed", oi.def, "set_fraction"});
      routes.push_back({oi.def, "value_changed", joint_def[static_cast<std::size_t>(rk.joint.value)], "set_rotation"});
      scene.push_back(std::move(oi));
    }
  }

  void add_measured_markers(const std::string& clock) {
    // Measured markers move by their own interpolators, even with HAnimMotion (which animates
    // joints only), so they need the clock too.
    if (hanim_motion) scene.push_back(time_sensor(clock));
    for (const auto& [name, pk] : kf.markers) {
      Node t = node("Transform", defs.make("rameno_marker_" + name));
      t.sf("translation", vec3_text(pk.values.front())).add(shape(looks, looks.marker, kMarker, sphere(o.marker_radius_m)));
      Node pi = node("PositionInterpolator", defs.make("rameno_marker_path_" + name));
      std::string kv;
      for (const auto& v : pk.values) kv += (kv.empty() ? "" : ", ") + vec3_text(v);
      pi.mf("key", numbers_text(pk.keys, 7)).mf("keyValue", kv);
      routes.push_back({clock, "fraction_changed", pi.def, "set_fraction"});
      routes.push_back({pi.def, "value_changed", t.def, "set_translation"});
      scene.push_back(std::move(t));
      scene.push_back(std::move(pi));
    }
  }

  std::string x3d_document(const Node& humanoid) const {
    std::string out;
    out.reserve(1 << 16);
    out += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    out += "<!DOCTYPE X3D PUBLIC \"ISO//Web3D//DTD X3D 4.0//EN\" \"https://www.web3d.org/specifications/x3d-4.0.dtd\">\n";
    out += "<X3D profile='Immersive' version='4.0' xmlns:xsd='http://www.w3.org/2001/XMLSchema-instance' "
           "xsd:noNamespaceSchemaLocation='https://www.web3d.org/specifications/x3d-4.0.xsd'>\n";
    out += "  <head>\n";
    out += std::string("    <component level='") + (hanim_motion ? "2" : "1") + "' name='HAnim'/>\n";
    if (!o.title.empty()) out += "    <meta content='" + escape_single_quoted(o.title) + "' name='title'/>\n";
    out += "    <meta content='rameno' name='generator'/>\n";
    out += "  </head>\n";
    out += "  <Scene>\n";
    for (const auto& n : scene) write_xml(n, out, 2);
    write_xml(humanoid, out, 2);
    for (const auto& r : routes)
      out += "    <ROUTE fromNode='" + r[0] + "' fromField='" + r[1] + "' toNode='" + r[2] + "' toField='" + r[3] + "'/>\n";
    out += "  </Scene>\n";
    out += "</X3D>\n";
    return out;
  }

  std::string vrml_document(const Node& humanoid) const {
    std::string out;
    out.reserve(1 << 16);
    out += "#VRML V2.0 utf8\n";
    out += "# rameno: an H-Anim 1.1 humanoid and its solved motion (TimeSensor, interpolators, ROUTEs).\n\n";
    out += kHanim11Protos;
    for (const auto& n : scene) write_vrml(n, out, 0);
    write_vrml(humanoid, out, 0);
    for (const auto& r : routes) out += "ROUTE " + r[0] + '.' + r[1] + " TO " + r[2] + '.' + r[3] + '\n';
    return out;
  }

  const model::Skeleton& s;
  const model::Motion& m;
  const MotionSceneOptions& o;
  const bool x3d, hanim_motion;
  const Keyframes kf;
  DefNames defs;
  std::vector<std::string> joint_def, seg_def, site_def;
  std::string humanoid_def;
  Looks looks;
  // Node types: X3D's HAnim component, or the H-Anim 1.1 PROTOs declared in the VRML97 file.
  const std::string T_humanoid = x3d ? "HAnimHumanoid" : "Humanoid";
  const std::string T_joint = x3d ? "HAnimJoint" : "Joint";
  const std::string T_segment = x3d ? "HAnimSegment" : "Segment";
  const std::string T_site = x3d ? "HAnimSite" : "Site";
  // Per joint its segments and the sites it carries directly; per segment its sites.
  std::vector<std::vector<std::size_t>> segs_of, direct_sites, sites_of_seg;
  std::vector<Node> scene;  // written before the humanoid
  std::vector<Route> routes;
};

std::string build(const model::Skeleton& s, const model::Motion& m, const MotionSceneOptions& o, Encoding enc,
                  MotionSceneReport* report_out) {
  if (const auto why = hanim_unwritable_reason(s)) throw std::invalid_argument("format_motion: " + *why);
  if (m.joint_count != s.joint_count())
    throw std::invalid_argument("format_motion: the motion is for " + std::to_string(m.joint_count) +
                                " joints, the skeleton has " + std::to_string(s.joint_count()));
  return SceneBuilder(s, m, o, enc).build(report_out);
}

}  // namespace

std::string format_motion_x3d(const model::Skeleton& s, const model::Motion& m, const MotionSceneOptions& o,
                              MotionSceneReport* report) {
  return build(s, m, o, Encoding::x3d, report);
}

std::string format_motion_vrml(const model::Skeleton& s, const model::Motion& m, const MotionSceneOptions& o,
                               MotionSceneReport* report) {
  return build(s, m, o, Encoding::vrml97, report);
}

std::vector<std::string> scapula_sites(const model::Skeleton& s) {
  std::vector<std::string> out;
  for (const char* side : {"r_", "l_"})
    for (const char* landmark : {"trigonum_spinae", "angulus_inferior", "angulus_acromialis"}) {
      const std::string name = std::string(side) + landmark;
      if (s.find_site(name)) out.push_back(name);
    }
  return out;
}

}  // namespace rameno::io
