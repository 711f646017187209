#include "rameno/io/bvh.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "text_scan.hpp"
#include "rameno/math/angle.hpp"
#include "rameno/math/rotation.hpp"
#include "rameno/model/animation.hpp"

namespace rameno::io {

namespace {

using math::kDegPerRad;

struct Token {
  std::string_view text;
  std::size_t line = 0, column = 0;
};

// Whitespace-separated tokens with their places; '{' and '}' are tokens of their own.
class Scanner {
 public:
  Scanner(std::string_view text, const std::string& file) : text_(text), file_(file) {
    if (text_.starts_with("\xEF\xBB\xBF")) pos_ = 3;
  }

  bool next(Token& t) {
    skip_space();
    if (pos_ >= text_.size()) return false;
    t.line = line_;
    t.column = pos_ - line_start_ + 1;
    const std::size_t start = pos_;
    if (text_[pos_] == '{' || text_[pos_] == '}') {
      ++pos_;
    } else {
      while (pos_ < text_.size() && !is_space(text_[pos_]) && text_[pos_] != '{' && text_[pos_] != '}') ++pos_;
    }
    t.text = text_.substr(start, pos_ - start);
    return true;
  }

  // The rest of the current line (a joint name may hold spaces), trimmed, without a trailing '{'.
  Token rest_of_line() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t')) ++pos_;
    Token t;
    t.line = line_;
    t.column = pos_ - line_start_ + 1;
    const std::size_t start = pos_;
    while (pos_ < text_.size() && text_[pos_] != '\n' && text_[pos_] != '\r' && text_[pos_] != '{') ++pos_;
    t.text = text::trim(text_.substr(start, pos_ - start));
    return t;
  }

  // Moves to the start of the next line (after the current line's terminator).
  void next_line() {
    while (pos_ < text_.size() && text_[pos_] != '\n' && text_[pos_] != '\r') ++pos_;
    skip_eol();
  }

  [[nodiscard]] std::size_t position() const { return pos_; }
  [[nodiscard]] std::size_t line() const { return line_; }
  [[nodiscard]] std::size_t column() const { return pos_ - line_start_ + 1; }
  [[nodiscard]] std::string_view remaining() const { return text_.substr(pos_); }

  [[noreturn]] void fail(const Token& t, const std::string& message) const { throw ParseError{file_, t.line, t.column, {}, message}; }
  [[noreturn]] void fail_here(const std::string& message) const { throw ParseError{file_, line_, column(), {}, message}; }

 private:
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }
  void skip_eol() {
    if (pos_ < text_.size() && text_[pos_] == '\r') {
      ++pos_;
      if (pos_ < text_.size() && text_[pos_] == '\n') ++pos_;
    } else if (pos_ < text_.size() && text_[pos_] == '\n') {
      ++pos_;
    } else {
      return;
    }
    ++line_;
    line_start_ = pos_;
  }
  void skip_space() {
    while (pos_ < text_.size() && is_space(text_[pos_])) {
      if (text_[pos_] == '\n' || text_[pos_] == '\r')
        skip_eol();
      else
        ++pos_;
    }
  }

  std::string_view text_;
  const std::string& file_;
  std::size_t pos_ = 0, line_ = 1, line_start_ = 0;
};

double number(Scanner& sc, const Token& t) {
  double v = 0.0;
  const auto status = text::parse_double(t.text, v);
  if (status != text::Number::ok) sc.fail(t, text::number_problem(status, t.text));
  return v;
}

Token expect(Scanner& sc, std::string_view what) {
  Token t;
  if (!sc.next(t)) sc.fail_here("the file ends where \"" + std::string(what) + "\" was expected");
  if (t.text != what) sc.fail(t, "expected \"" + std::string(what) + "\", found " + text::quote(t.text));
  return t;
}

Eigen::Vector3d offset(Scanner& sc) {
  expect(sc, "OFFSET");
  Eigen::Vector3d v;
  for (int k = 0; k < 3; ++k) {
    Token t;
    if (!sc.next(t)) sc.fail_here("the file ends inside an OFFSET (three numbers expected)");
    v[k] = number(sc, t);
  }
  return v;
}

std::optional<BvhChannel> channel_of(std::string_view s) {
  static constexpr std::string_view names[] = {"Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation"};
  for (int i = 0; i < 6; ++i)
    if (text::iequals(s, names[i])) return static_cast<BvhChannel>(i);
  return std::nullopt;
}

bool is_rotation(BvhChannel c) { return c >= BvhChannel::x_rotation; }

struct Parser {
  Scanner& sc;
  const BvhReadOptions& opt;
  Bvh& out;
  std::size_t channels = 0;

  // After ROOT/JOINT and its name: { OFFSET CHANNELS (JOINT … | End Site …)* }
  void joint(std::string name, std::optional<std::size_t> parent, std::size_t depth, const Token& where) {
    if (depth > opt.max_depth) sc.fail(where, "the hierarchy nests deeper than " + std::to_string(opt.max_depth) + " joints");
    if (out.joints.size() >= opt.max_joints) sc.fail(where, "more than " + std::to_string(opt.max_joints) + " joints");
    if (name.empty()) sc.fail(where, "a joint without a name");
    const std::size_t me = out.joints.size();
    out.joints.push_back({});
    out.joints[me].name = std::move(name);
    out.joints[me].parent = parent;
    expect(sc, "{");
    out.joints[me].offset = offset(sc);
    Token t;
    if (!sc.next(t)) sc.fail_here("the file ends inside joint " + out.joints[me].name);
    if (t.text == "CHANNELS") {
      Token n;
      if (!sc.next(n)) sc.fail_here("the file ends after CHANNELS");
      std::uint64_t count = 0;
      if (!text::parse_u64(n.text, count) || count > 6) sc.fail(n, "expected a channel count from 0 to 6, found " + text::quote(n.text));
      out.joints[me].first_channel = channels;
      for (std::uint64_t k = 0; k < count; ++k) {
        Token c;
        if (!sc.next(c)) sc.fail_here("the file ends in the CHANNELS list of " + out.joints[me].name);
        const auto ch = channel_of(c.text);
        if (!ch)
          sc.fail(c, "expected a channel name (Xposition … Zrotation; CHANNELS says " + std::to_string(count) +
                         "), found " + text::quote(c.text));
        auto& list = out.joints[me].channels;
        if (std::find(list.begin(), list.end(), *ch) != list.end()) sc.fail(c, "the channel " + std::string(c.text) + " is listed twice");
        list.push_back(*ch);
      }
      channels += count;
      if (!sc.next(t)) sc.fail_here("the file ends inside joint " + out.joints[me].name);
    } else {
      out.joints[me].first_channel = channels;
    }
    for (;;) {
      if (t.text == "}") return;
      if (t.text == "JOINT") {
        const Token nm = sc.rest_of_line();
        joint(std::string(nm.text), me, depth + 1, nm);
      } else if (t.text == "End") {
        expect(sc, "Site");
        expect(sc, "{");
        const Eigen::Vector3d e = offset(sc);
        expect(sc, "}");
        if (out.joints[me].end_site) sc.fail(t, "joint " + out.joints[me].name + " has two End Sites");
        out.joints[me].end_site = e;
      } else {
        sc.fail(t, "expected JOINT, End Site or } in joint " + out.joints[me].name + ", found " + text::quote(t.text));
      }
      if (!sc.next(t)) sc.fail_here("the file ends inside joint " + out.joints[me].name + " (a } is missing)");
    }
  }
};

}  // namespace

std::string_view bvh_channel_name(BvhChannel c) {
  static constexpr std::string_view names[] = {"Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation"};
  return names[static_cast<int>(c)];
}

std::size_t Bvh::channel_count() const {
  std::size_t n = 0;
  for (const auto& j : joints) n += j.channels.size();
  return n;
}

Result<Bvh> parse_bvh(std::string_view data, const std::string& file, const BvhReadOptions& options,
                      std::vector<Warning>* warnings) {
  if (auto e = text::check_text(data, file, "a BVH motion file")) return *e;
  Bvh out;
  try {
    Scanner sc(data, file);
    expect(sc, "HIERARCHY");
    const Token root = expect(sc, "ROOT");
    const Token name = sc.rest_of_line();
    Parser p{sc, options, out};
    p.joint(std::string(name.text), std::nullopt, 0, name);
    (void)root;
    expect(sc, "MOTION");
    expect(sc, "Frames:");
    Token t;
    if (!sc.next(t)) sc.fail_here("the file ends after \"Frames:\"");
    std::uint64_t frames = 0;
    if (!text::parse_u64(t.text, frames)) sc.fail(t, "expected the number of frames, found " + text::quote(t.text));
    expect(sc, "Frame");
    expect(sc, "Time:");
    if (!sc.next(t)) sc.fail_here("the file ends after \"Frame Time:\"");
    out.frame_time_s = number(sc, t);
    if (!(out.frame_time_s > 0.0)) sc.fail(t, "the frame time must be a positive number of seconds");
    sc.next_line();
    const std::size_t nc = p.channels;
    // Each value needs at least two bytes (a digit and a separator): refuse a count the rest of
    // the file cannot hold before reserving memory for it.
    const std::uint64_t room = sc.remaining().size() / 2 + 1;
    if (nc > 0 && frames > room / nc)
      sc.fail(t, "Frames: says " + std::to_string(frames) + " frames of " + std::to_string(nc) +
                     " values, more than the rest of the file can hold");
    out.frame_count = static_cast<std::size_t>(frames);
    out.values.reserve(out.frame_count * nc);
    text::LineReader lines(sc.remaining());
    const std::size_t first_line = sc.line();
    text::Line line;
    std::size_t f = 0;
    std::vector<std::string_view> fields;
    while (lines.next(line)) {
      const std::size_t number_in_file = first_line + line.number - 1;
      if (text::is_blank(line.text)) continue;
      if (f == out.frame_count) {
        if (warnings)
          warnings->push_back({file, number_in_file,
                               "the file has more frame lines than Frames: says (" + std::to_string(out.frame_count) +
                                   "); the rest is ignored"});
        break;
      }
      fields.clear();
      std::size_t i = 0;
      const std::string_view s = line.text;
      while (i < s.size()) {
        while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
        if (i >= s.size()) break;
        const std::size_t b = i;
        while (i < s.size() && s[i] != ' ' && s[i] != '\t') ++i;
        fields.push_back(s.substr(b, i - b));
      }
      if (fields.size() != nc)
        throw ParseError{file, number_in_file, 1, {},
                         "frame " + std::to_string(f + 1) + " has " + std::to_string(fields.size()) + " values, the hierarchy has " +
                             std::to_string(nc) + " channels"};
      for (const auto& fl : fields) {
        double v = 0.0;
        const auto status = text::parse_double(fl, v);
        if (status != text::Number::ok)
          throw ParseError{file, number_in_file, text::column_of(s, fl), {}, text::number_problem(status, fl)};
        out.values.push_back(v);
      }
      ++f;
    }
    if (f < out.frame_count)
      throw ParseError{file, first_line + line.number, 1, {},
                       "the file ends after " + std::to_string(f) + " frames; Frames: says " + std::to_string(out.frame_count)};
  } catch (const ParseError& e) {
    return e;
  }
  return out;
}

Result<Bvh> read_bvh(const std::string& path, const BvhReadOptions& options, std::vector<Warning>* warnings) {
  auto bytes = read_file_bytes(path);
  if (!bytes.ok()) return bytes.error();
  return parse_bvh(*bytes, path, options, warnings);
}

std::string format_bvh(const Bvh& b, int decimals) {
  if (b.joints.empty()) throw std::invalid_argument("format_bvh: no joints");
  const std::size_t nc = b.channel_count();
  if (b.values.size() != b.frame_count * nc) throw std::invalid_argument("format_bvh: values is not frames × channels");
  const auto num = [decimals](double v) {
    std::string s = fmt::format("{:.{}f}", v, decimals);
    if (s.find('.') != std::string::npos) {
      while (s.back() == '0') s.pop_back();
      if (s.back() == '.') s.pop_back();
    }
    return s == "-0" ? std::string("0") : s;
  };
  const auto vec = [&](const Eigen::Vector3d& v) { return num(v.x()) + ' ' + num(v.y()) + ' ' + num(v.z()); };
  std::string out = "HIERARCHY\n";
  std::vector<std::size_t> depth(b.joints.size(), 0);
  std::vector<std::size_t> open;  // the joints whose braces are open
  const auto pad = [](std::size_t d) { return std::string(2 * std::min<std::size_t>(d, 60), ' '); };
  const auto close_to = [&](std::size_t d) {
    while (open.size() > d) {
      const std::size_t j = open.back();
      open.pop_back();
      if (b.joints[j].end_site) {
        out += pad(depth[j] + 1) + "End Site\n" + pad(depth[j] + 1) + "{\n";
        out += pad(depth[j] + 2) + "OFFSET " + vec(*b.joints[j].end_site) + "\n" + pad(depth[j] + 1) + "}\n";
      }
      out += pad(depth[j]) + "}\n";
    }
  };
  for (std::size_t j = 0; j < b.joints.size(); ++j) {
    const auto& jt = b.joints[j];
    if (jt.parent) {
      if (*jt.parent >= j) throw std::invalid_argument("format_bvh: joints are not in pre-order");
      depth[j] = depth[*jt.parent] + 1;
    } else if (j != 0) {
      throw std::invalid_argument("format_bvh: only the first joint may be the root");
    }
    close_to(depth[j]);
    out += pad(depth[j]) + (jt.parent ? "JOINT " : "ROOT ") + jt.name + "\n" + pad(depth[j]) + "{\n";
    out += pad(depth[j] + 1) + "OFFSET " + vec(jt.offset) + "\n";
    out += pad(depth[j] + 1) + "CHANNELS " + std::to_string(jt.channels.size());
    for (const auto c : jt.channels) out += ' ' + std::string(bvh_channel_name(c));
    out += '\n';
    open.push_back(j);
  }
  close_to(0);
  out += "MOTION\n";
  out += "Frames: " + std::to_string(b.frame_count) + "\n";
  out += "Frame Time: " + fmt::format("{:.9g}", b.frame_time_s) + "\n";
  for (std::size_t f = 0; f < b.frame_count; ++f) {
    for (std::size_t c = 0; c < nc; ++c) {
      if (c) out += ' ';
      out += num(b.values[f * nc + c]);
    }
    out += '\n';
  }
  return out;
}

Bvh bvh_from_motion(const model::Skeleton& s, const model::Motion& m, const BvhWriteOptions& o) {
  m.validate();
  if (m.joint_count != s.joint_count()) throw std::invalid_argument("bvh_from_motion: the motion does not fit the skeleton");
  if (!(o.unit_m > 0.0) || !std::isfinite(o.unit_m)) throw std::invalid_argument("bvh_from_motion: unit_m must be positive");
  const std::size_t nj = s.joint_count(), nf = m.frame_count();
  const double to_unit = 1.0 / o.unit_m;
  Bvh b;
  b.frame_count = nf;
  b.frame_time_s = nf > 1 ? m.duration() / static_cast<double>(nf - 1) : 1.0 / 30.0;
  if (!(b.frame_time_s > 0.0)) b.frame_time_s = 1.0 / 30.0;

  // Rotation curves in world-parallel joint frames: the root's carries the placement.
  std::vector<std::vector<Eigen::Quaterniond>> curves(nj);
  for (std::size_t j = 0; j < nj; ++j) curves[j] = m.joint_curve(model::JointId{static_cast<std::int32_t>(j)});
  for (std::size_t f = 0; f < nf; ++f) curves[0][f] = (m.root_rotation[f] * curves[0][f]).normalized();

  std::vector<math::EulerSequence> order(nj, o.order);
  if (o.auto_order) {
    for (std::size_t j = 0; j < nj; ++j) {
      double best = -1.0;
      for (std::size_t k = 0; k < 6; ++k) {  // the six Tait–Bryan sequences
        const math::EulerSequence seq = math::kAllEulerSequences[k];
        double worst = std::numbers::pi;
        for (const auto& q : curves[j]) {
          const Eigen::Vector3d a = math::euler_decompose(seq, math::matrix_from_quat(q));
          worst = std::min(worst, math::gimbal_lock_margin(seq, a.y()));
        }
        if (worst > best + 1e-12) {
          best = worst;
          order[j] = seq;
        }
      }
    }
  }
  const auto channel = [](math::Axis a) { return static_cast<BvhChannel>(3 + static_cast<int>(a)); };
  for (std::size_t j = 0; j < nj; ++j) {
    const auto& jt = s.joints()[j];
    BvhJoint bj;
    bj.name = jt.name;
    if (jt.parent) bj.parent = static_cast<std::size_t>(jt.parent->value);
    bj.offset = (jt.parent ? jt.center - s.joint(*jt.parent).center : jt.center) * to_unit;
    if (!jt.parent) bj.channels = {BvhChannel::x_position, BvhChannel::y_position, BvhChannel::z_position};
    for (std::size_t k = 0; k < 3; ++k) bj.channels.push_back(channel(order[j][k]));
    if (jt.children.empty()) {
      Eigen::Vector3d far = Eigen::Vector3d::Zero();
      for (const auto site : s.sites_of(model::JointId{static_cast<std::int32_t>(j)})) {
        const Eigen::Vector3d d = s.site(site).position - jt.center;
        if (d.norm() > far.norm()) far = d;
      }
      bj.end_site = far * to_unit;
    }
    bj.first_channel = b.joints.empty() ? 0 : b.joints.back().first_channel + b.joints.back().channels.size();
    b.joints.push_back(std::move(bj));
  }
  std::vector<std::vector<Eigen::Vector3d>> euler(nj);
  for (std::size_t j = 0; j < nj; ++j) euler[j] = model::continuous_euler(curves[j], order[j]);
  const std::size_t nc = b.channel_count();
  b.values.resize(nf * nc);
  const Eigen::Vector3d c0 = s.joint(s.root()).center;
  for (std::size_t f = 0; f < nf; ++f) {
    double* row = b.values.data() + f * nc;
    const Eigen::Vector3d p = (m.root_translation[f] + m.root_rotation[f] * c0) * to_unit;
    row[0] = p.x();
    row[1] = p.y();
    row[2] = p.z();
    for (std::size_t j = 0; j < nj; ++j) {
      double* r = row + b.joints[j].first_channel + (j == 0 ? 3 : 0);
      for (int k = 0; k < 3; ++k) r[k] = euler[j][f][k] * kDegPerRad;
    }
  }
  return b;
}

model::Skeleton skeleton_from_bvh(const Bvh& b, double unit_m) {
  if (b.joints.empty()) throw std::invalid_argument("skeleton_from_bvh: no joints");
  model::SkeletonBuilder sb;
  model::HumanoidInfo info;
  info.name = "bvh";
  sb.info(info);
  std::vector<Eigen::Vector3d> centre(b.joints.size());
  for (std::size_t j = 0; j < b.joints.size(); ++j) {
    const auto& bj = b.joints[j];
    centre[j] = (bj.parent ? centre[*bj.parent] : Eigen::Vector3d::Zero()) + bj.offset * unit_m;
    model::Joint jt;
    jt.name = bj.name;
    jt.center = centre[j];
    if (bj.parent)
      sb.add_joint(std::move(jt), b.joints[*bj.parent].name);
    else
      sb.add_joint(std::move(jt));
  }
  for (std::size_t j = 0; j < b.joints.size(); ++j) {
    if (!b.joints[j].end_site) continue;
    model::Site site;
    site.name = b.joints[j].name + "_end";
    site.position = centre[j] + *b.joints[j].end_site * unit_m;
    sb.add_site(std::move(site), b.joints[j].name);
  }
  return std::move(sb).build();
}

model::Motion motion_from_bvh(const Bvh& b, const model::Skeleton& s, double unit_m, std::vector<Warning>* warnings) {
  if (s.joint_count() != b.joints.size()) throw std::invalid_argument("motion_from_bvh: the skeleton is not the BVH's");
  const std::size_t nj = b.joints.size(), nf = b.frame_count, nc = b.channel_count();
  if (b.values.size() != nf * nc) throw std::invalid_argument("motion_from_bvh: values is not frames × channels");
  // Skeleton joints are in pre-order with children in file order, as a BVH hierarchy: the same
  // order, checked by name.
  for (std::size_t j = 0; j < nj; ++j)
    if (s.joints()[j].name != b.joints[j].name) throw std::invalid_argument("motion_from_bvh: joint order differs from the BVH's");
  model::Motion m(nf, nj);
  for (std::size_t f = 0; f < nf; ++f) m.times[f] = static_cast<double>(f) * b.frame_time_s;
  bool warned = false;
  const Eigen::Vector3d c0 = s.joint(s.root()).center;
  for (std::size_t f = 0; f < nf; ++f) {
    const double* row = b.frame(f);
    for (std::size_t j = 0; j < nj; ++j) {
      const auto& bj = b.joints[j];
      Eigen::Quaterniond r = Eigen::Quaterniond::Identity();
      Eigen::Vector3d p = c0;
      bool has_position = false;
      for (std::size_t k = 0; k < bj.channels.size(); ++k) {
        const double v = row[bj.first_channel + k];
        const BvhChannel c = bj.channels[k];
        if (is_rotation(c)) {
          const int axis = static_cast<int>(c) - 3;
          r = r * Eigen::Quaterniond(Eigen::AngleAxisd(v / kDegPerRad, Eigen::Vector3d::Unit(axis)));
        } else {
          has_position = true;  // replaces that coordinate of the rest offset
          p[static_cast<int>(c)] = v * unit_m;
        }
      }
      if (j == 0) {
        // world(x) = p + R (x − c0): the root frame at p, turned by R about the root centre.
        m.root_rotation[f] = r.normalized();
        m.root_translation[f] = p - m.root_rotation[f] * c0;
      } else {
        if (has_position && !warned && warnings) {
          warnings->push_back({{}, 0, "joint " + bj.name + " has position channels; a rameno motion keeps joints at their rest offsets, so they are ignored"});
          warned = true;
        }
        m.joint_rotations[f * nj + j] = r.normalized();
      }
    }
  }
  m.make_sign_continuous();
  return m;
}

}  // namespace rameno::io
