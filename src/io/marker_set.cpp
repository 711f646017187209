#include "rameno/io/marker_set.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

#include "text_scan.hpp"

namespace rameno::io {

namespace {

using json = nlohmann::json;
using mocap::MarkerRole;
using mocap::MarkerSet;
using mocap::MarkerSpec;

constexpr std::string_view kFormat = "rameno-markerset";
constexpr std::int64_t kVersion = 1;

/// A char iterator that publishes how far the JSON lexer has read, so the parse callback can
/// record where each key and object starts (nlohmann::json keeps no source positions).
class CountingIterator {
 public:
  using iterator_category = std::input_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;

  CountingIterator(const char* p, const char** cursor) : p_(p), cursor_(cursor) {}
  reference operator*() const { return *p_; }
  CountingIterator& operator++() {
    *cursor_ = ++p_;
    return *this;
  }
  CountingIterator operator++(int) {
    CountingIterator old = *this;
    ++*this;
    return old;
  }
  bool operator==(const CountingIterator& o) const { return p_ == o.p_; }
  bool operator!=(const CountingIterator& o) const { return p_ != o.p_; }

 private:
  const char* p_;
  const char** cursor_;
};

std::string pointer_escape(const std::string& key) {
  std::string s;
  for (const char c : key) {
    if (c == '~') s += "~0";
    else if (c == '/') s += "~1";
    else s += c;
  }
  return s;
}

/// Byte offsets of every key and array element by JSON pointer, and keys repeated in one object.
struct SourceMap {
  std::map<std::string, std::size_t> offset;
  std::optional<std::pair<std::string, std::size_t>> duplicate_key;  // pointer, offset
};

/// A SAX pass over the text that records where things are (nlohmann::json's DOM keeps no source
/// positions, and its callback parser is quadratic in the length of an array of objects). The
/// DOM is built by a second, plain parse once this pass has accepted the text.
class PositionSax {
 public:
  PositionSax(std::string_view text, const char* const* cursor, SourceMap& map) : text_(text), cursor_(cursor), map_(map) {}

  bool null() { return scalar(); }
  bool boolean(bool) { return scalar(); }
  bool number_integer(json::number_integer_t) { return scalar(); }
  bool number_unsigned(json::number_unsigned_t) { return scalar(); }
  bool number_float(json::number_float_t, const json::string_t&) { return scalar(); }
  bool string(json::string_t&) { return scalar(); }
  bool binary(json::binary_t&) { return scalar(); }
  bool start_object(std::size_t) { return open(false); }
  bool start_array(std::size_t) { return open(true); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }
  bool key(json::string_t& k) {
    Frame& top = stack_.back();
    top.key = k;
    const std::string path = top.path + "/" + pointer_escape(top.key);
    const std::size_t at = key_start(consumed());
    if (!top.seen.insert(top.key).second && !map_.duplicate_key) map_.duplicate_key = std::make_pair(path, at);
    map_.offset.emplace(path, at);
    return true;
  }
  bool parse_error(std::size_t position, const std::string& /*last_token*/, const nlohmann::detail::exception& e) {
    error_byte = position;
    error_message = e.what();
    return false;
  }

  std::size_t error_byte = 0;
  std::string error_message;

 private:
  struct Frame {
    bool array = false;
    std::size_t next = 0;
    std::string key;
    std::string path;
    std::unordered_set<std::string> seen;
  };

  [[nodiscard]] std::size_t consumed() const { return static_cast<std::size_t>(*cursor_ - text_.data()); }
  bool open(bool array) {
    const std::size_t c = consumed();
    std::string path = element_path(c > 0 ? c - 1 : 0);
    stack_.push_back(Frame{array, 0, {}, std::move(path), {}});
    return true;
  }
  bool close() {
    if (!stack_.empty()) stack_.pop_back();
    return true;
  }
  bool scalar() {
    if (!stack_.empty() && stack_.back().array) element_path(value_start(consumed()));
    return true;
  }

  /// Path of the value starting at `at`, recorded when it is an array element.
  std::string element_path(std::size_t at) {
    if (stack_.empty()) return "";
    Frame& top = stack_.back();
    if (!top.array) return top.path + "/" + pointer_escape(top.key);
    std::string path = top.path + "/" + std::to_string(top.next++);
    map_.offset.emplace(path, at);
    return path;
  }
  /// The lexer stops right after a key's closing quote; walk back to its opening quote.
  [[nodiscard]] std::size_t key_start(std::size_t consumed) const {
    if (consumed < 2) return 0;
    std::size_t i = consumed - 2;
    while (i > 0 && !(text_[i] == '"' && text_[i - 1] != '\\')) --i;
    return i;
  }
  /// Start of the scalar that ends just before `consumed` (numbers cost one character of lookahead).
  [[nodiscard]] std::size_t value_start(std::size_t consumed) const {
    std::size_t i = std::min(consumed, text_.size());
    while (i > 0 && std::string_view(" \t\r\n,]}").find(text_[i - 1]) != std::string_view::npos) --i;
    if (i > 0 && text_[i - 1] == '"') {
      std::size_t j = i - 1;
      while (j > 0 && !(text_[j - 1] == '"' && (j < 2 || text_[j - 2] != '\\'))) --j;
      return j > 0 ? j - 1 : 0;
    }
    while (i > 0 && std::string_view(" \t\r\n,[:").find(text_[i - 1]) == std::string_view::npos) --i;
    return i;
  }

  std::string_view text_;
  const char* const* cursor_;
  SourceMap& map_;
  std::vector<Frame> stack_;
};

/// 1-based line and column of a byte offset.
std::pair<std::size_t, std::size_t> line_col(std::string_view text, std::size_t offset) {
  offset = std::min(offset, text.size());
  std::size_t line = 1, col = 1;
  for (std::size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return {line, col};
}

/// The format nests four levels (set, markers, entry, aliases). Deeper input is refused before
/// parsing, so that nesting cannot cost more than linear memory (every open level keeps its path).
constexpr std::size_t kMaxDepth = 16;

/// Offset of the first '[' or '{' nested deeper than `limit`, skipping strings and comments.
std::optional<std::size_t> too_deep(std::string_view s, std::size_t limit) {
  std::size_t depth = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (c == '"') {
      for (++i; i < s.size() && s[i] != '"'; ++i)
        if (s[i] == '\\') ++i;
    } else if (c == '/' && i + 1 < s.size() && s[i + 1] == '/') {
      while (i < s.size() && s[i] != '\n') ++i;
    } else if (c == '/' && i + 1 < s.size() && s[i + 1] == '*') {
      const std::size_t end = s.find("*/", i + 2);
      if (end == std::string_view::npos) return std::nullopt;
      i = end + 1;
    } else if (c == '[' || c == '{') {
      if (++depth > limit) return i;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return std::nullopt;
}

class SetReader {
 public:
  SetReader(std::string_view text, const std::string& file, std::vector<Warning>* w) : text_(text), file_(file), warnings_(w) {}
  Result<MarkerSet> run();

 private:
  ParseError error(const std::string& path, std::string message) const {
    const auto [line, col] = where(path);
    return ParseError{file_, line, col, {}, std::move(message) + (path.empty() ? "" : " (at " + path + ")")};
  }
  void warn(const std::string& path, std::string message) {
    if (warnings_) warnings_->push_back(Warning{file_, where(path).first, std::move(message)});
  }
  [[nodiscard]] std::pair<std::size_t, std::size_t> where(const std::string& path) const {
    // The nearest recorded ancestor: a missing member is reported at its object.
    std::string p = path;
    while (true) {
      const auto it = map_.offset.find(p);
      if (it != map_.offset.end()) return line_col(text_, it->second);
      const std::size_t slash = p.rfind('/');
      if (slash == std::string::npos || p.empty()) break;
      p.resize(slash);
    }
    const std::size_t first = text_.find_first_not_of(" \t\r\n");
    return line_col(text_, first == std::string_view::npos ? 0 : first);
  }
  std::optional<ParseError> string_member(const json& obj, const std::string& path, const char* key, std::string& out,
                                          bool required);
  std::optional<ParseError> marker(const json& obj, const std::string& path, MarkerSpec& m);
  std::optional<ParseError> scaling(const json& arr, MarkerSet& set);
  std::optional<ParseError> probes(const json& arr, MarkerSet& set);

  std::string_view text_;
  const std::string& file_;
  std::vector<Warning>* warnings_;
  SourceMap map_;
};

const char* type_name(const json& j) {
  switch (j.type()) {
    case json::value_t::null: return "null";
    case json::value_t::object: return "an object";
    case json::value_t::array: return "an array";
    case json::value_t::string: return "a string";
    case json::value_t::boolean: return "true/false";
    case json::value_t::binary: return "binary data";
    case json::value_t::discarded: return "nothing";
    default: return "a number";
  }
}

std::optional<ParseError> SetReader::string_member(const json& obj, const std::string& path, const char* key,
                                                   std::string& out, bool required) {
  const auto it = obj.find(key);
  if (it == obj.end()) {
    if (required) return error(path, std::string("missing \"") + key + "\": expected a string");
    return std::nullopt;
  }
  if (!it->is_string())
    return error(path + "/" + key, std::string("\"") + key + "\" must be a string, found " + type_name(*it));
  out = it->get<std::string>();
  return std::nullopt;
}

std::optional<ParseError> SetReader::marker(const json& obj, const std::string& path, MarkerSpec& m) {
  if (!obj.is_object())
    return error(path, std::string("each entry of \"markers\" must be an object, found ") + type_name(obj));
  for (const auto& [key, value] : obj.items()) {
    static constexpr std::string_view known[] = {"name",        "site",    "weight", "short", "role",   "landmark",
                                                 "aliases",     "description", "segment", "place", "cluster",
                                                 "group"};
    if (std::find(std::begin(known), std::end(known), key) == std::end(known))
      warn(path + "/" + pointer_escape(key),
           "unknown key \"" + key + "\" in a marker entry is ignored (known: name, site, weight, short, role, "
           "landmark, aliases, description, segment, place, cluster, group)");
    (void)value;
  }
  if (auto e = string_member(obj, path, "name", m.name, true)) return e;
  if (m.name.empty()) return error(path + "/name", "\"name\" must not be empty");
  m.site = m.name;
  if (auto e = string_member(obj, path, "site", m.site, false)) return e;
  if (m.site.empty()) return error(path + "/site", "\"site\" must not be empty (leave it out to use the marker name)");
  if (const auto it = obj.find("weight"); it != obj.end()) {
    if (!it->is_number())
      return error(path + "/weight", std::string("\"weight\" must be a number, found ") + type_name(*it));
    m.weight = it->get<double>();
    if (!std::isfinite(m.weight) || m.weight < 0.0)
      return error(path + "/weight", fmt::format("\"weight\" must be a finite number >= 0, found {}", m.weight));
  }
  if (obj.contains("short")) {
    std::string s;
    if (auto e = string_member(obj, path, "short", s, false)) return e;
    if (s.empty()) return error(path + "/short", "\"short\" must not be empty (leave it out for no short name)");
    m.short_name = s;
  }
  if (obj.contains("role")) {
    std::string r;
    if (auto e = string_member(obj, path, "role", r, false)) return e;
    const auto role = mocap::parse_marker_role(r);
    if (!role) return error(path + "/role", "unknown role \"" + r + "\": expected \"root\" or \"none\"");
    m.role = *role;
  }
  if (const auto it = obj.find("landmark"); it != obj.end()) {
    if (!it->is_boolean())
      return error(path + "/landmark", std::string("\"landmark\" must be true or false, found ") + type_name(*it));
    m.landmark = it->get<bool>();
  }
  if (const auto it = obj.find("aliases"); it != obj.end()) {
    if (!it->is_array())
      return error(path + "/aliases", std::string("\"aliases\" must be an array of strings, found ") + type_name(*it));
    for (std::size_t i = 0; i < it->size(); ++i) {
      const json& a = (*it)[i];
      const std::string p = path + "/aliases/" + std::to_string(i);
      if (!a.is_string()) return error(p, std::string("each alias must be a string, found ") + type_name(a));
      if (a.get<std::string>().empty()) return error(p, "an alias must not be empty");
      m.aliases.push_back(a.get<std::string>());
    }
  }
  if (auto e = string_member(obj, path, "description", m.description, false)) return e;
  if (obj.contains("group")) {
    if (auto e = string_member(obj, path, "group", m.group, false)) return e;
    if (m.group.empty()) return error(path + "/group", "\"group\" must not be empty (leave it out for the segment's group)");
  }
  if (obj.contains("segment")) {
    std::string seg;
    if (auto e = string_member(obj, path, "segment", seg, false)) return e;
    if (seg.empty()) return error(path + "/segment", "\"segment\" must not be empty (leave it out when the model has the site)");
    m.segment = seg;
  }
  if (const auto it = obj.find("place"); it != obj.end()) {
    if (!it->is_boolean())
      return error(path + "/place", std::string("\"place\" must be true or false, found ") + type_name(*it));
    m.place = it->get<bool>();
  }
  if (const auto it = obj.find("cluster"); it != obj.end()) {
    if (!it->is_array() || it->size() < 3)
      return error(path + "/cluster", std::string("\"cluster\" must be an array of three or more marker names, found ") +
                                          (it->is_array() ? fmt::format("{} names", it->size()) : type_name(*it)));
    for (std::size_t i = 0; i < it->size(); ++i) {
      const json& c = (*it)[i];
      if (!c.is_string() || c.get<std::string>().empty())
        return error(path + "/cluster/" + std::to_string(i),
                     std::string("a cluster marker must be a non-empty string, found ") +
                         (c.is_string() ? "an empty string" : type_name(c)));
      m.cluster.push_back(c.get<std::string>());
    }
  }
  return std::nullopt;
}

std::optional<ParseError> SetReader::probes(const json& arr, MarkerSet& set) {
  if (!arr.is_array())
    return error("/probes", std::string("\"probes\" must be an array of probe definitions, found ") + type_name(arr));
  auto vec3 = [&](const json& v, const std::string& path, const std::string& what,
                  Eigen::Vector3d& out) -> std::optional<ParseError> {
    if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number())
      return error(path, what + " must be an array of three numbers [x, y, z] in metres, found " + type_name(v));
    out = Eigen::Vector3d(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
    if (!out.allFinite()) return error(path, what + " must be finite");
    return std::nullopt;
  };
  for (std::size_t i = 0; i < arr.size(); ++i) {
    const std::string path = "/probes/" + std::to_string(i);
    const json& obj = arr[i];
    if (!obj.is_object()) return error(path, std::string("each probe must be an object, found ") + type_name(obj));
    for (const auto& [key, value] : obj.items()) {
      static constexpr std::string_view known[] = {"name", "description", "tip", "markers"};
      if (std::find(std::begin(known), std::end(known), key) == std::end(known))
        warn(path + "/" + pointer_escape(key),
             "unknown key \"" + key + "\" in a probe is ignored (known: name, description, tip, markers)");
      (void)value;
    }
    mocap::ProbeDefinition p;
    p.source_path = file_;
    if (auto e = string_member(obj, path, "name", p.name, true)) return e;
    if (p.name.empty()) return error(path + "/name", "\"name\" must not be empty");
    for (const auto& q : set.probes)
      if (q.name == p.name) return error(path + "/name", "probe \"" + p.name + "\" is defined twice");
    const auto tip = obj.find("tip");
    if (tip == obj.end()) return error(path, "missing \"tip\": expected the tip's [x, y, z] in the probe's frame, metres");
    if (auto e = vec3(*tip, path + "/tip", "\"tip\"", p.tip)) return e;
    const auto markers = obj.find("markers");
    if (markers == obj.end() || !markers->is_array() || markers->size() < 3)
      return error(markers == obj.end() ? path : path + "/markers",
                   "\"markers\" must be an array of three or more {\"name\": ..., \"position\": [x, y, z]} entries");
    for (std::size_t k = 0; k < markers->size(); ++k) {
      const std::string mp = path + "/markers/" + std::to_string(k);
      const json& m = (*markers)[k];
      if (!m.is_object()) return error(mp, std::string("each probe marker must be an object, found ") + type_name(m));
      std::string name;
      if (auto e = string_member(m, mp, "name", name, true)) return e;
      if (name.empty()) return error(mp + "/name", "\"name\" must not be empty");
      for (const auto& n : p.markers)
        if (n == name) return error(mp + "/name", "probe marker \"" + name + "\" is named twice");
      const auto pos = m.find("position");
      if (pos == m.end()) return error(mp, "missing \"position\": expected [x, y, z] in the probe's frame, metres");
      Eigen::Vector3d v;
      if (auto e = vec3(*pos, mp + "/position", "\"position\"", v)) return e;
      p.markers.push_back(name);
      p.local.push_back(v);
    }
    set.probes.push_back(std::move(p));
  }
  return std::nullopt;
}

std::optional<ParseError> SetReader::scaling(const json& arr, MarkerSet& set) {
  if (!arr.is_array())
    return error("/scaling", std::string("\"scaling\" must be an array of scaling rules, found ") + type_name(arr));
  for (std::size_t i = 0; i < arr.size(); ++i) {
    const std::string path = "/scaling/" + std::to_string(i);
    const json& obj = arr[i];
    if (!obj.is_object())
      return error(path, std::string("each scaling rule must be an object, found ") + type_name(obj));
    for (const auto& [key, value] : obj.items()) {
      static constexpr std::string_view known[] = {"name", "joints", "pairs", "axes", "description"};
      if (std::find(std::begin(known), std::end(known), key) == std::end(known))
        warn(path + "/" + pointer_escape(key),
             "unknown key \"" + key + "\" in a scaling rule is ignored (known: name, joints, pairs, axes, description)");
      (void)value;
    }
    mocap::ScalingRule r;
    if (auto e = string_member(obj, path, "name", r.name, false)) return e;
    std::string description;
    if (auto e = string_member(obj, path, "description", description, false)) return e;
    if (const auto axes = obj.find("axes"); axes != obj.end()) {
      const std::string why = "\"axes\" must be \"xyz\" or a subset of x, y, z, or \"width\", \"height\", \"depth\" "
                              "(or an array of these)";
      std::array<bool, 3> on{false, false, false};
      auto add = [&](const std::string& v) {
        if (v == "width") return on[0] = true;
        if (v == "height") return on[1] = true;
        if (v == "depth") return on[2] = true;
        if (v.empty()) return false;
        for (const char ch : v) {
          if (ch < 'x' || ch > 'z' || on[static_cast<std::size_t>(ch - 'x')]) return false;
          on[static_cast<std::size_t>(ch - 'x')] = true;
        }
        return true;
      };
      bool ok = true;
      if (axes->is_string()) {
        ok = add(axes->get<std::string>());
      } else if (axes->is_array() && !axes->empty()) {
        for (const json& a : *axes) ok = ok && a.is_string() && add(a.get<std::string>());
      } else {
        ok = false;
      }
      if (!ok) return error(path + "/axes", why + ", found " + axes->dump());
      r.axes.clear();
      for (std::size_t k = 0; k < 3; ++k)
        if (on[k]) r.axes += static_cast<char>('x' + k);
    }
    const auto joints = obj.find("joints");
    if (joints == obj.end() || !joints->is_array() || joints->empty())
      return error(joints == obj.end() ? path : path + "/joints",
                   "\"joints\" must be a non-empty array of joint names (\"*\" = every joint no other rule names)");
    for (std::size_t k = 0; k < joints->size(); ++k) {
      const json& j = (*joints)[k];
      if (!j.is_string() || j.get<std::string>().empty())
        return error(path + "/joints/" + std::to_string(k), std::string("a joint must be a non-empty string, found ") +
                                                                 (j.is_string() ? "an empty string" : type_name(j)));
      r.joints.push_back(j.get<std::string>());
    }
    const auto pairs = obj.find("pairs");
    if (pairs == obj.end() || !pairs->is_array() || pairs->empty())
      return error(pairs == obj.end() ? path : path + "/pairs",
                   "\"pairs\" must be a non-empty array of [A, B] pairs of markers or \"joint:NAME\"");
    for (std::size_t k = 0; k < pairs->size(); ++k) {
      const json& pr = (*pairs)[k];
      const std::string pp = path + "/pairs/" + std::to_string(k);
      if (!pr.is_array() || pr.size() != 2 || !pr[0].is_string() || !pr[1].is_string())
        return error(pp, std::string("a pair must be an array of two strings [A, B], found ") + type_name(pr));
      mocap::ScalingPair sp{pr[0].get<std::string>(), pr[1].get<std::string>()};
      for (const std::string* end : {&sp.a, &sp.b})
        if (!mocap::scaling_joint(*end) && !set.find_by_marker(*end))
          return error(pp, "\"" + *end + "\" is neither a marker of this set nor \"joint:NAME\"");
      if (sp.a == sp.b) return error(pp, "a pair joins \"" + sp.a + "\" to itself");
      r.pairs.push_back(std::move(sp));
    }
    set.scaling.push_back(std::move(r));
  }
  return std::nullopt;
}

Result<MarkerSet> SetReader::run() {
  if (auto e = text::check_text(text_, file_, "a marker-set JSON file")) return *e;
  if (const auto at = too_deep(text_, kMaxDepth)) {
    const auto [line, col] = line_col(text_, *at);
    return ParseError{file_, line, col, {},
                      fmt::format("nesting deeper than {} levels: a marker set needs four (set, markers, entry, "
                                  "aliases)", kMaxDepth)};
  }
  const char* cursor = text_.data();
  PositionSax sax(text_, &cursor, map_);
  if (!json::sax_parse(CountingIterator(text_.data(), &cursor), CountingIterator(text_.data() + text_.size(), &cursor),
                       &sax, json::input_format_t::json, /*strict=*/true, /*ignore_comments=*/true)) {
    const std::size_t byte = sax.error_byte > 0 ? sax.error_byte - 1 : 0;
    const auto [line, col] = line_col(text_, byte);
    std::string what = sax.error_message;
    // nlohmann's text starts "[json.exception.parse_error.101] parse error at line 3, column 5: ".
    if (const std::size_t c = what.find("column"); c != std::string::npos)
      if (const std::size_t colon = what.find(": ", c); colon != std::string::npos) what = what.substr(colon + 2);
    return ParseError{file_, line, col, {}, "invalid JSON: " + what};
  }
  json root;
  try {
    root = json::parse(text_, nullptr, /*allow_exceptions=*/true, /*ignore_comments=*/true);
  } catch (const json::exception& e) {  // the SAX pass accepted the text: not expected
    return ParseError{file_, 1, 1, {}, std::string("invalid JSON: ") + e.what()};
  }
  if (map_.duplicate_key) {
    const auto [path, at] = *map_.duplicate_key;
    const auto [line, col] = line_col(text_, at);
    return ParseError{file_, line, col, {},
                      "key \"" + path.substr(path.rfind('/') + 1) + "\" is given twice in the same object (at " + path + ")"};
  }
  if (!root.is_object())
    return error("", std::string("a marker set must be a JSON object, found ") + type_name(root));

  MarkerSet set;
  set.source_path = file_;
  for (const auto& [key, value] : root.items()) {
    static constexpr std::string_view known[] = {"format",  "version", "name",   "description",
                                                 "markers", "scaling", "probes", "unmatched"};
    if (std::find(std::begin(known), std::end(known), key) == std::end(known))
      warn("/" + pointer_escape(key), "unknown key \"" + key + "\" is ignored (known: format, version, name, "
                                      "description, unmatched, markers, scaling, probes)");
    (void)value;
  }
  std::string format;
  if (auto e = string_member(root, "", "format", format, false)) return *e;
  if (root.contains("format") && format != kFormat)
    return error("/format", "\"format\" is \"" + format + "\": expected \"" + std::string(kFormat) + "\"");
  if (const auto it = root.find("version"); it != root.end()) {
    if (!it->is_number_integer())
      return error("/version", std::string("\"version\" must be a whole number, found ") + type_name(*it));
    const auto v = it->get<std::int64_t>();
    if (v > kVersion)
      return error("/version", fmt::format("marker-set format version {} is newer than this rameno reads ({})", v, kVersion));
    if (v < 1) return error("/version", fmt::format("\"version\" must be >= 1, found {}", v));
  }
  set.name = std::filesystem::path(file_).stem().string();
  if (auto e = string_member(root, "", "name", set.name, false)) return *e;
  if (auto e = string_member(root, "", "description", set.description, false)) return *e;
  if (const auto it = root.find("unmatched"); it != root.end()) {
    if (!it->is_array()) return error("/unmatched", std::string("\"unmatched\" must be an array of marker names, found ") + type_name(*it));
    for (std::size_t k = 0; k < it->size(); ++k) {
      const json& n = (*it)[k];
      if (!n.is_string() || n.get<std::string>().empty())
        return error("/unmatched/" + std::to_string(k), std::string("a marker name must be a non-empty string, found ") +
                                                            (n.is_string() ? "an empty string" : type_name(n)));
      set.unmatched.push_back(n.get<std::string>());
    }
  }

  const auto markers = root.find("markers");
  if (markers == root.end()) return error("", "missing \"markers\": expected an array of marker entries");
  if (!markers->is_array())
    return error("/markers", std::string("\"markers\" must be an array, found ") + type_name(*markers));
  if (markers->empty()) return error("/markers", "\"markers\" is empty: expected at least one marker entry");

  // Every key a user may type (name, alias, short name) must denote one entry only.
  std::unordered_map<std::string, std::size_t> owner;
  auto claim = [&](const std::string& key, std::size_t i, const std::string& path,
                   const char* what) -> std::optional<ParseError> {
    auto [it, inserted] = owner.emplace(key, i);
    if (!inserted && it->second != i)
      return error(path, fmt::format("{} \"{}\" is already used by marker \"{}\" (entry {})", what, key,
                                     set.markers[it->second].name, it->second + 1));
    return std::nullopt;
  };
  for (std::size_t i = 0; i < markers->size(); ++i) {
    const std::string path = "/markers/" + std::to_string(i);
    MarkerSpec m;
    if (auto e = marker((*markers)[i], path, m)) return *e;
    set.markers.push_back(std::move(m));
    if (auto e = claim(set.markers[i].name, i, path + "/name", "marker name")) return *e;
  }
  std::unordered_map<std::string, std::size_t> site_owner;
  for (std::size_t i = 0; i < set.markers.size(); ++i) {
    const std::string path = "/markers/" + std::to_string(i);
    const MarkerSpec& m = set.markers[i];
    for (std::size_t a = 0; a < m.aliases.size(); ++a)
      if (auto e = claim(m.aliases[a], i, path + "/aliases/" + std::to_string(a), "alias")) return *e;
    if (m.short_name)
      if (auto e = claim(*m.short_name, i, path + "/short", "short name")) return *e;
    auto [it, inserted] = site_owner.emplace(m.site, i);
    if (!inserted)
      warn(path + "/site",
           fmt::format("markers \"{}\" and \"{}\" both map to site \"{}\"", set.markers[it->second].name, m.name, m.site));
  }
  if (const auto it = root.find("scaling"); it != root.end())
    if (auto e = scaling(*it, set)) return *e;
  if (const auto it = root.find("probes"); it != root.end())
    if (auto e = probes(*it, set)) return *e;
  for (std::size_t i = 0; i < set.markers.size(); ++i)
    for (std::size_t k = 0; k < set.markers[i].cluster.size(); ++k)
      if (!set.find_by_marker(set.markers[i].cluster[k]))
        return error("/markers/" + std::to_string(i) + "/cluster/" + std::to_string(k),
                     "\"" + set.markers[i].cluster[k] + "\" is not a marker of this set");
  if (auto why = set.validate()) return error("/markers", *why);
  return set;
}

}  // namespace

Result<MarkerSet> parse_marker_set(std::string_view json_text, const std::string& file, std::vector<Warning>* warnings) {
  SetReader r(json_text, file, warnings);
  return r.run();
}

Result<MarkerSet> load_marker_set(const std::string& path, std::vector<Warning>* warnings) {
  // Marker sets are a few kilobytes; 1 MiB is far beyond any real one and bounds a wrong path.
  auto bytes = read_file_bytes(path, std::uint64_t{1} << 20);
  if (!bytes) return bytes.error();
  return parse_marker_set(*bytes, path, warnings);
}

std::string format_marker_set(const MarkerSet& set) {
  if (auto why = set.validate()) throw std::invalid_argument("cannot write marker set: " + *why);
  nlohmann::ordered_json root;
  root["format"] = kFormat;
  root["version"] = kVersion;
  if (!set.name.empty()) root["name"] = set.name;
  if (!set.description.empty()) root["description"] = set.description;
  if (!set.unmatched.empty()) root["unmatched"] = set.unmatched;
  root["markers"] = nlohmann::ordered_json::array();
  for (const MarkerSpec& m : set.markers) {
    nlohmann::ordered_json e;
    e["name"] = m.name;
    if (m.site != m.name) e["site"] = m.site;
    if (m.weight != 1.0) e["weight"] = m.weight;
    if (m.short_name) e["short"] = *m.short_name;
    if (m.role != MarkerRole::none) e["role"] = std::string(mocap::to_string(m.role));
    if (m.landmark) e["landmark"] = *m.landmark;
    if (!m.aliases.empty()) e["aliases"] = m.aliases;
    if (!m.description.empty()) e["description"] = m.description;
    if (m.segment) e["segment"] = *m.segment;
    if (m.place) e["place"] = *m.place;
    if (!m.cluster.empty()) e["cluster"] = m.cluster;
    if (!m.group.empty()) e["group"] = m.group;
    root["markers"].push_back(std::move(e));
  }
  if (!set.scaling.empty()) {
    root["scaling"] = nlohmann::ordered_json::array();
    for (const mocap::ScalingRule& r : set.scaling) {
      nlohmann::ordered_json e;
      if (!r.name.empty()) e["name"] = r.name;
      e["joints"] = r.joints;
      if (r.axes != "xyz") e["axes"] = r.axes;
      e["pairs"] = nlohmann::ordered_json::array();
      for (const auto& p : r.pairs) e["pairs"].push_back({p.a, p.b});
      root["scaling"].push_back(std::move(e));
    }
  }
  if (!set.probes.empty()) {
    root["probes"] = nlohmann::ordered_json::array();
    for (const mocap::ProbeDefinition& p : set.probes) {
      nlohmann::ordered_json e;
      e["name"] = p.name;
      e["tip"] = {p.tip.x(), p.tip.y(), p.tip.z()};
      e["markers"] = nlohmann::ordered_json::array();
      for (std::size_t k = 0; k < p.markers.size(); ++k)
        e["markers"].push_back({{"name", p.markers[k]}, {"position", {p.local[k].x(), p.local[k].y(), p.local[k].z()}}});
      root["probes"].push_back(std::move(e));
    }
  }
  return root.dump(2) + "\n";
}

// ---- binding ------------------------------------------------------------------------------------

}  // namespace rameno::io
