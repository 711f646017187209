// X3D XML encoding (ISO/IEC 19776-1) of H-Anim humanoids: the reader turns the XML element tree
// (pugixml) into the shared scene graph of hanim_ir.hpp, the writer emits X3D 4.0 with the HAnim
// component (ISO/IEC 19775-1 §26, ISO/IEC 19774-1 Annex D).

#include <pugixml.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include "def_names.hpp"
#include "hanim_ir.hpp"
#include "joint_contents.hpp"
#include "rameno/io/hanim.hpp"

namespace rameno::io {

namespace hanim_detail {

namespace {

// Elements that are statements or prototype machinery, not nodes of the scene.
bool is_statement(std::string_view name) {
  return name == "ROUTE" || name == "IS" || name == "connect" || name == "ProtoDeclare" || name == "ExternProtoDeclare" ||
         name == "ProtoInterface" || name == "ProtoBody" || name == "field" || name == "fieldValue" || name == "IMPORT" ||
         name == "EXPORT" || name == "head" || name == "meta" || name == "component" || name == "unit";
}

// The X3D default containerField of the node types that are not "children" (19776-1 §5.1.2).
// Only "children" matters for the humanoid; the rest keep geometry out of the hierarchy.
std::string default_container_field(std::string_view type) {
  if (type.substr(0, 8) == "Metadata") return "metadata";
  if (type == "Coordinate" || type == "CoordinateDouble") return "coord";
  if (type == "HAnimDisplacer") return "displacers";
  if (type == "Appearance") return "appearance";
  if (type == "Material" || type == "TwoSidedMaterial" || type == "PhysicalMaterial" || type == "UnlitMaterial") return "material";
  if (type == "Color" || type == "ColorRGBA") return "color";
  if (type == "Normal") return "normal";
  if (type == "TextureCoordinate" || type == "TextureCoordinateGenerator") return "texCoord";
  if (type == "ImageTexture" || type == "PixelTexture" || type == "MovieTexture" || type == "MultiTexture") return "texture";
  if (type == "TextureTransform") return "textureTransform";
  if (type == "FontStyle") return "fontStyle";
  static const std::unordered_set<std::string_view> geometry = {
      "Box", "Cone", "Cylinder", "Sphere", "IndexedFaceSet", "IndexedLineSet", "LineSet", "PointSet", "ElevationGrid",
      "Extrusion", "Text", "TriangleSet", "IndexedTriangleSet", "TriangleStripSet", "IndexedTriangleStripSet",
      "TriangleFanSet", "IndexedTriangleFanSet", "Arc2D", "ArcClose2D", "Circle2D", "Disk2D", "Polyline2D", "Polypoint2D",
      "Rectangle2D", "TriangleSet2D"};
  if (geometry.count(type)) return "geometry";
  return "children";
}

class XmlConverter {
 public:
  XmlConverter(const char* base, std::size_t size, const HanimReadOptions& options, Scene& scene)
      : base_(base), size_(size), opt_(options), sc_(scene) {}

  void convert_scene(const pugi::xml_node& scene_el) {
    for (const pugi::xml_node& c : scene_el.children()) {
      if (c.type() != pugi::node_element || is_statement(c.name())) continue;
      if (Node* n = element(c, 1)) sc_.roots.push_back(n);
    }
  }

  [[nodiscard]] Pos pos_of(const pugi::xml_node& el) const {
    const std::ptrdiff_t off = el.offset_debug();
    return off >= 0 && static_cast<std::size_t>(off) <= size_ ? sc_.lines.at(static_cast<std::size_t>(off)) : Pos{};
  }

 private:
  [[nodiscard]] std::size_t offset_of(const char* p) const {
    if (p >= base_ && p < base_ + size_) return static_cast<std::size_t>(p - base_);
    return static_cast<std::size_t>(-1);
  }

  Value attribute_value(const pugi::xml_attribute& a, const pugi::xml_node& el) const {
    Value v;
    v.xml = true;
    v.raw = a.value();
    v.raw_offset = offset_of(a.value());
    v.pos = v.raw_offset != static_cast<std::size_t>(-1) ? sc_.lines.at(v.raw_offset) : pos_of(el);
    return v;
  }

  static void add_node(Node& parent, const std::string& field, Node* child, Pos pos) {
    for (auto& f : parent.fields)
      if (f.name == field && !f.value.xml) {
        f.value.nodes.push_back(child);
        return;
      }
    Field f;
    f.name = field;
    f.value.pos = pos;
    f.value.nodes.push_back(child);
    parent.fields.push_back(std::move(f));
  }

  Node* element(const pugi::xml_node& el, std::size_t depth) {
    const Pos pos = pos_of(el);
    if (depth > opt_.max_depth)
      fail(sc_.file, pos, "elements are nested deeper than " + std::to_string(opt_.max_depth) + " levels");
    const std::string_view tag = el.name();
    const bool proto_instance = tag == "ProtoInstance";
    std::string type(proto_instance && !std::string_view(el.attribute("name").value()).empty() ? el.attribute("name").value() : el.name());

    if (const pugi::xml_attribute use = el.attribute("USE"); use && *use.value()) {
      const std::string name = use.value();
      const auto it = defs_.find(name);
      if (it == defs_.end())
        fail(sc_.file, pos, "<" + std::string(tag) + " USE='" + name + "'>: no element was given DEF='" + name + "' before this point");
      if (open_.count(it->second))
        fail(sc_.file, pos, "<" + std::string(tag) + " USE='" + name + "'> inside the element DEF='" + name +
                                "' itself: the hierarchy would be a cycle");
      return it->second;
    }

    Node& n = sc_.add();
    n.type = std::move(type);
    n.pos = pos;
    n.def = el.attribute("DEF").value();
    if (!n.def.empty()) {
      defs_[n.def] = &n;
      open_.insert(&n);
    }
    const bool keep = keeps_values(n.type);
    if (keep && !proto_instance) {
      for (const pugi::xml_attribute& a : el.attributes()) {
        const std::string_view an = a.name();
        if (an == "DEF" || an == "USE" || an == "containerField" || an == "class" || an == "id" || an == "style") continue;
        n.fields.push_back(Field{std::string(an), attribute_value(a, el)});
      }
    }
    for (const pugi::xml_node& c : el.children()) {
      if (c.type() != pugi::node_element) continue;
      const std::string_view cname = c.name();
      if ((proto_instance && cname == "fieldValue") || cname == "field") {
        // <fieldValue name='center' value='0 1 0'/> of a ProtoInstance, or a Script's
        // <field name='n' type='SFNode'> holding nodes (whose DEFs later USEs may name).
        const std::string fname = c.attribute("name").value();
        if (fname.empty()) continue;
        if (const pugi::xml_attribute v = c.attribute("value"); v && keep && cname == "fieldValue")
          n.fields.push_back(Field{fname, attribute_value(v, c)});
        for (const pugi::xml_node& g : c.children())
          if (g.type() == pugi::node_element && !is_statement(g.name()))
            if (Node* child = element(g, depth + 1)) add_node(n, fname, child, pos_of(g));
        continue;
      }
      if (is_statement(cname)) continue;
      Node* child = element(c, depth + 1);
      const char* cf = c.attribute("containerField").value();
      add_node(n, *cf ? std::string(cf) : default_container_field(child->type), child, pos_of(c));
    }
    if (!n.def.empty()) open_.erase(&n);
    return &n;
  }

  const char* base_;
  std::size_t size_;
  const HanimReadOptions& opt_;
  Scene& sc_;
  std::unordered_map<std::string, Node*> defs_;
  std::unordered_set<const Node*> open_;
};

}  // namespace

void parse_x3d_xml(std::string_view text, const HanimReadOptions& options, Scene& scene) {
  // Parsed in place in a private copy, so that attribute values point into a buffer whose
  // offsets are those of the file (for line and column of a bad value).
  std::string buffer(text);
  pugi::xml_document doc;
  const pugi::xml_parse_result res = doc.load_buffer_inplace(buffer.data(), buffer.size(), pugi::parse_default, pugi::encoding_auto);
  if (!res)
    fail(scene.file, scene.lines.at(static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, res.offset))),
         std::string("not well-formed XML: ") + res.description());
  XmlConverter conv(buffer.data(), buffer.size(), options, scene);
  const pugi::xml_node root = doc.document_element();
  if (!root) fail(scene.file, Pos{1, 1}, "the XML document has no root element");
  if (std::string_view(root.name()) != "X3D")
    fail(scene.file, conv.pos_of(root), "the root element is <" + std::string(root.name()) + ">, expected <X3D>");
  const pugi::xml_node scene_el = root.child("Scene");
  if (!scene_el) fail(scene.file, conv.pos_of(root), "<X3D> has no <Scene> element");
  scene.scene_pos = conv.pos_of(scene_el);
  conv.convert_scene(scene_el);
}

}  // namespace hanim_detail

// ---------------------------------------------------------------------------------------------
// Writer

namespace {

namespace hd = hanim_detail;

bool valid_xml_text(std::string_view s) {
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      if (c < 0x20 && c != '\t' && c != '\n' && c != '\r') return false;
      ++i;
      continue;
    }
    // UTF-8 sequence: lead byte, then 1-3 continuation bytes (no overlong check needed for XML).
    const int len = (c & 0xE0) == 0xC0 ? 2 : (c & 0xF0) == 0xE0 ? 3 : (c & 0xF8) == 0xF0 ? 4 : 0;
    if (len == 0 || i + static_cast<std::size_t>(len) > s.size()) return false;
    for (int k = 1; k < len; ++k)
      if ((static_cast<unsigned char>(s[i + static_cast<std::size_t>(k)]) & 0xC0) != 0x80) return false;
    i += static_cast<std::size_t>(len);
  }
  return true;
}

void escape_into(std::string& out, std::string_view s) {
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '\'': out += "&apos;"; break;
      case '\t': out += "&#9;"; break;  // XML would turn raw white space in attributes into spaces
      case '\n': out += "&#10;"; break;
      case '\r': out += "&#13;"; break;
      default: out += c;
    }
  }
}

void attr(std::string& out, std::string_view name, std::string_view value) {
  out += ' ';
  out += name;
  out += "='";
  escape_into(out, value);
  out += '\'';
}

std::string numbers(std::initializer_list<double> values) {
  std::string s;
  for (const double v : values) {
    if (!s.empty()) s += ' ';
    s += hd::format_number(v);
  }
  return s;
}
std::string numbers(const std::vector<double>& values) {
  std::string s;
  for (const double v : values) {
    if (!s.empty()) s += ' ';
    s += hd::format_number(v);
  }
  return s;
}
std::string vec3(const Eigen::Vector3d& v) { return numbers({v.x(), v.y(), v.z()}); }
std::string rotation(const Eigen::Quaterniond& q, hd::RotationBudget& budget) {
  const auto a = hd::axis_angle_for(q, budget);
  return numbers({a[0], a[1], a[2], a[3]});
}
bool identity(const Eigen::Quaterniond& q) { return q.w() == 1.0 && q.x() == 0.0 && q.y() == 0.0 && q.z() == 0.0; }

// X3D MFString in an XML attribute: each string in double quotes, \" and \\ escaped.
std::string mfstring(const std::vector<std::string>& values) {
  std::string s;
  for (const auto& v : values) {
    if (!s.empty()) s += ' ';
    s += '"';
    for (const char c : v) {
      if (c == '"' || c == '\\') s += '\\';
      s += c;
    }
    s += '"';
  }
  return s;
}

bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

}  // namespace

std::optional<std::string> hanim_unwritable_reason(const model::Skeleton& s) {
  const auto& info = s.info();
  if (!valid_xml_text(info.name) || !valid_xml_text(info.version))
    return "the humanoid's name or version holds a byte XML cannot carry (a control character or invalid UTF-8)";
  for (const auto& [k, v] : info.info)
    if (!valid_xml_text(k) || !valid_xml_text(v)) return "the humanoid's info entry " + k + " holds a byte XML cannot carry";
  if (!finite(info.translation) || !info.rotation.coeffs().allFinite()) return "the humanoid's placement is not finite";
  if (s.joint_count() == 0) return "the skeleton has no joints";
  for (const auto& j : s.joints()) {
    if (!valid_xml_text(j.name)) return "joint '" + j.name + "' has a name XML cannot carry";
    if (!finite(j.center) || !j.limit_orientation.coeffs().allFinite() ||
        !std::all_of(j.llimit.begin(), j.llimit.end(), [](double x) { return std::isfinite(x); }) ||
        !std::all_of(j.ulimit.begin(), j.ulimit.end(), [](double x) { return std::isfinite(x); }) ||
        !std::all_of(j.stiffness.begin(), j.stiffness.end(), [](double x) { return std::isfinite(x); }))
      return "joint '" + j.name + "' has a number that is not finite";
  }
  for (const auto& g : s.segments()) {
    if (!valid_xml_text(g.name)) return "segment '" + g.name + "' has a name XML cannot carry";
    if (g.joint.value < 0 || static_cast<std::size_t>(g.joint.value) >= s.joint_count())
      return "segment '" + g.name + "' names no joint of the skeleton";
    if (!std::isfinite(g.mass) || !finite(g.center_of_mass)) return "segment '" + g.name + "' has a number that is not finite";
  }
  for (const auto& site : s.sites()) {
    if (!valid_xml_text(site.name)) return "site '" + site.name + "' has a name XML cannot carry";
    if (!finite(site.position)) return "site '" + site.name + "' has a position that is not finite";
    if (site.joint.value < 0 || static_cast<std::size_t>(site.joint.value) >= s.joint_count())
      return "site '" + site.name + "' names no joint of the skeleton";
    if (site.segment) {
      if (site.segment->value < 0 || static_cast<std::size_t>(site.segment->value) >= s.segments().size())
        return "site '" + site.name + "' names no segment of the skeleton";
      if (s.segment(*site.segment).joint != site.joint)
        return "site '" + site.name + "' is attached to segment '" + s.segment(*site.segment).name +
               "', which belongs to another joint than the site's";
    }
  }
  return std::nullopt;
}

std::string format_hanim_x3d(const model::Skeleton& s, const HanimWriteOptions& options) {
  if (const auto reason = hanim_unwritable_reason(s)) throw std::invalid_argument("format_hanim_x3d: " + *reason);
  const auto& joints = s.joints();
  const auto& segs = s.segments();
  const auto& sites = s.sites();

  hd::RotationBudget budget;
  DefNames defs(options.def_prefix);
  std::vector<std::string> joint_def, seg_def, site_def;
  for (const auto& j : joints) joint_def.push_back(defs.make(j.name));
  for (std::size_t i = 0; i < segs.size(); ++i)
    seg_def.push_back(defs.make(segs[i].name.empty() ? "segment_" + std::to_string(i) : segs[i].name));
  for (const auto& site : sites) site_def.push_back(defs.make(site.name));
  const std::string humanoid_def = defs.make(s.info().name.empty() ? std::string("humanoid") : s.info().name);

  // What each joint holds, in the canonical order of hanim.hpp.
  const JointContents contents = joint_contents(s);
  const auto& segs_of = contents.segments;
  const auto& direct_sites = contents.direct_sites;
  const auto& sites_of_seg = contents.segment_sites;
  std::vector<std::size_t> depth(joints.size(), 0);
  for (std::size_t i = 0; i < joints.size(); ++i)
    if (joints[i].parent) depth[i] = depth[static_cast<std::size_t>(joints[i].parent->value)] + 1;
  // Indentation stops growing at 60 levels, so that a very deep chain cannot blow the file up.
  const auto indent = [](std::string& out, std::size_t level) { out.append(2 * std::min<std::size_t>(level, 60), ' '); };

  std::string out;
  out.reserve(512 + 256 * (joints.size() + segs.size() + sites.size()));
  out += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<!DOCTYPE X3D PUBLIC \"ISO//Web3D//DTD X3D 4.0//EN\" \"https://www.web3d.org/specifications/x3d-4.0.dtd\">\n";
  out += "<X3D profile='Immersive' version='4.0' xmlns:xsd='http://www.w3.org/2001/XMLSchema-instance' "
         "xsd:noNamespaceSchemaLocation='https://www.web3d.org/specifications/x3d-4.0.xsd'>\n";
  out += "  <head>\n";
  out += "    <component level='1' name='HAnim'/>\n";
  out += "    <meta content='rameno' name='generator'/>\n";
  out += "  </head>\n";
  out += "  <Scene>\n";

  const auto& info = s.info();
  out += "    <HAnimHumanoid";
  attr(out, "DEF", humanoid_def);
  if (!info.name.empty()) attr(out, "name", info.name);
  if (!info.version.empty()) attr(out, "version", info.version);
  if (info.loa >= 0) attr(out, "loa", std::to_string(info.loa));
  if (!info.info.empty()) {
    std::vector<std::string> entries;
    for (const auto& [k, v] : info.info) entries.push_back(k + "=" + v);
    attr(out, "info", mfstring(entries));
  }
  if (info.translation != Eigen::Vector3d::Zero()) attr(out, "translation", vec3(info.translation));
  if (!identity(info.rotation)) attr(out, "rotation", rotation(info.rotation, budget));
  out += ">\n";

  constexpr std::size_t base = 3;  // indentation level of the root joint
  const auto site_element = [&](std::size_t i, std::size_t level) {
    indent(out, level);
    out += "<HAnimSite";
    attr(out, "DEF", site_def[i]);
    attr(out, "name", sites[i].name);
    attr(out, "translation", vec3(sites[i].position));
    out += "/>\n";
  };

  // Depth-first, iteratively (a skeleton built in code may be deeper than the reader allows).
  struct Item {
    std::size_t joint;
    bool close;
  };
  std::vector<Item> stack{{0, false}};
  while (!stack.empty()) {
    const Item it = stack.back();
    stack.pop_back();
    const std::size_t level = base + depth[it.joint];
    if (it.close) {
      indent(out, level);
      out += "</HAnimJoint>\n";
      continue;
    }
    const auto& j = joints[it.joint];
    indent(out, level);
    out += "<HAnimJoint";
    attr(out, "DEF", joint_def[it.joint]);
    attr(out, "name", j.name);
    attr(out, "center", vec3(j.center));
    if (!j.parent) attr(out, "containerField", "skeleton");
    if (!j.llimit.empty()) attr(out, "llimit", numbers(j.llimit));
    if (!j.ulimit.empty()) attr(out, "ulimit", numbers(j.ulimit));
    if (!identity(j.limit_orientation)) attr(out, "limitOrientation", rotation(j.limit_orientation, budget));
    if (j.stiffness[0] != 0.0 || j.stiffness[1] != 0.0 || j.stiffness[2] != 0.0)
      attr(out, "stiffness", numbers({j.stiffness[0], j.stiffness[1], j.stiffness[2]}));
    const bool empty = segs_of[it.joint].empty() && direct_sites[it.joint].empty() && j.children.empty();
    if (empty) {
      out += "/>\n";
      continue;
    }
    out += ">\n";
    for (const std::size_t g : segs_of[it.joint]) {
      indent(out, level + 1);
      out += "<HAnimSegment";
      attr(out, "DEF", seg_def[g]);
      if (!segs[g].name.empty()) attr(out, "name", segs[g].name);
      if (segs[g].mass != 0.0) attr(out, "mass", hd::format_number(segs[g].mass));
      if (segs[g].center_of_mass != Eigen::Vector3d::Zero()) attr(out, "centerOfMass", vec3(segs[g].center_of_mass));
      if (sites_of_seg[g].empty()) {
        out += "/>\n";
        continue;
      }
      out += ">\n";
      for (const std::size_t i : sites_of_seg[g]) site_element(i, level + 2);
      indent(out, level + 1);
      out += "</HAnimSegment>\n";
    }
    for (const std::size_t i : direct_sites[it.joint]) site_element(i, level + 1);
    stack.push_back({it.joint, true});
    for (auto c = j.children.rbegin(); c != j.children.rend(); ++c) stack.push_back({static_cast<std::size_t>(c->value), false});
  }

  if (options.reference_lists) {
    for (const auto& d : joint_def) out += "      <HAnimJoint USE='" + d + "' containerField='joints'/>\n";
    for (const auto& d : seg_def) out += "      <HAnimSegment USE='" + d + "' containerField='segments'/>\n";
    for (const auto& d : site_def) out += "      <HAnimSite USE='" + d + "' containerField='sites'/>\n";
  }
  out += "    </HAnimHumanoid>\n";
  out += "  </Scene>\n";
  out += "</X3D>\n";
  return out;
}

Result<void> write_hanim_x3d(const std::string& path, const model::Skeleton& skeleton,
                                           const HanimWriteOptions& options, const std::vector<std::string>& inputs) {
  if (const auto reason = hanim_unwritable_reason(skeleton))
    return ParseError{{}, 0, 0, {}, "cannot write " + path + " as X3D: " + *reason};
  return write_file_atomic(path, format_hanim_x3d(skeleton, options), inputs);
}

}  // namespace rameno::io
