#include "rameno/anatomy/stiffness.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "rameno/math/euler.hpp"

namespace rameno::anatomy {

namespace {

// Segment of `keys` holding `key`: index i of its left key and the fraction t in [0, 1];
// constant beyond the ends.
void locate(std::span<const double> keys, double key, std::size_t& i, double& t) {
  const std::size_t n = keys.size();
  if (n < 2 || !(key > keys[0])) {
    i = 0;
    t = 0.0;
    return;
  }
  if (key >= keys[n - 1]) {
    i = n - 2;
    t = 1.0;
    return;
  }
  const auto it = std::upper_bound(keys.begin(), keys.end(), key);
  i = static_cast<std::size_t>(it - keys.begin()) - 1;
  t = (key - keys[i]) / (keys[i + 1] - keys[i]);
}

}  // namespace

double interpolate_1d(std::span<const double> keys, std::span<const double> values, double key) {
  if (keys.empty() || values.size() != keys.size()) throw std::invalid_argument("interpolate_1d: keys and values differ in size");
  std::size_t i = 0;
  double t = 0.0;
  locate(keys, key, i, t);
  if (keys.size() == 1) return values[0];
  return values[i] + t * (values[i + 1] - values[i]);
}

double interpolate_2d(std::span<const double> row_keys, std::span<const double> col_keys, std::span<const double> values,
                      double row_key, double col_key) {
  const std::size_t nr = row_keys.size(), nc = col_keys.size();
  if (nr == 0 || nc == 0 || values.size() != nr * nc) throw std::invalid_argument("interpolate_2d: the grid and its keys differ in size");
  std::size_t i = 0, j = 0;
  double t = 0.0, u = 0.0;
  locate(row_keys, row_key, i, t);
  locate(col_keys, col_key, j, u);
  const std::size_t i1 = nr > 1 ? i + 1 : i, j1 = nc > 1 ? j + 1 : j;
  const auto v = [&](std::size_t r, std::size_t c) { return values[r * nc + c]; };
  // Along the columns on both rows first, then between the two rows (§8.3.2).
  const double a = v(i, j) + u * (v(i, j1) - v(i, j));
  const double b = v(i1, j) + u * (v(i1, j1) - v(i1, j));
  return a + t * (b - a);
}

// ----------------------------------------------------------------------------------------------
// Fuzzy expression parser: recursive descent, postfix output.

namespace {

using Op = FuzzyExpression::Term::Op;

struct Parser {
  std::string_view s;
  std::size_t pos = 0;
  std::vector<FuzzyExpression::Term> out;
  std::string why;
  std::size_t err_at = 0;
  int nesting = 0;
  static constexpr int kMaxNesting = 64;  // refuses pathological input instead of deep recursion

  bool error(std::string msg, std::size_t at) {
    if (why.empty()) {
      why = std::move(msg);
      err_at = at;
    }
    return false;
  }

  void skip() {
    while (pos < s.size() && std::isspace(static_cast<unsigned char>(s[pos]))) ++pos;
  }

  static bool name_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
  static bool name_char(char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-';
  }

  // The next word without consuming it ("" when the next token is not a name).
  std::string_view peek_word() {
    skip();
    std::size_t e = pos;
    if (e < s.size() && name_start(s[e])) {
      while (e < s.size() && name_char(s[e])) ++e;
    }
    return s.substr(pos, e - pos);
  }

  static bool is_keyword(std::string_view w, std::string_view kw) {
    if (w.size() != kw.size()) return false;
    for (std::size_t i = 0; i < w.size(); ++i)
      if (std::toupper(static_cast<unsigned char>(w[i])) != kw[i]) return false;
    return true;
  }

  bool primary() {
    skip();
    if (pos >= s.size()) return error("expected a dependency name, a number or \"(\" but the expression ends", pos);
    const char c = s[pos];
    if (c == '(') {
      if (++nesting > kMaxNesting) return error("parentheses nested too deeply", pos);
      ++pos;
      if (!disjunction()) return false;
      skip();
      if (pos >= s.size() || s[pos] != ')') return error("expected \")\"", pos);
      ++pos;
      --nesting;
      return true;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') {
      const std::size_t start = pos;
      std::size_t e = pos;
      while (e < s.size() && (std::isdigit(static_cast<unsigned char>(s[e])) || s[e] == '.')) ++e;
      double v = 0.0;
      const auto r = std::from_chars(s.data() + start, s.data() + e, v);
      if (r.ec != std::errc() || r.ptr != s.data() + e) return error("\"" + std::string(s.substr(start, e - start)) + "\" is not a number", start);
      if (!(v >= 0.0 && v <= 1.0)) return error("a constant stiffness must lie in [0, 1]", start);
      out.push_back({Op::number, {}, v});
      pos = e;
      return true;
    }
    if (name_start(c)) {
      const std::string_view w = peek_word();
      if (is_keyword(w, "AND") || is_keyword(w, "OR"))
        return error("expected a dependency name before \"" + std::string(w) + "\"", pos);
      out.push_back({Op::name, std::string(w), 0.0});
      pos += w.size();
      return true;
    }
    return error(std::string("unexpected \"") + c + "\": expected a dependency name, a number or \"(\"", pos);
  }

  bool product() {
    if (!primary()) return false;
    for (;;) {
      skip();
      if (pos < s.size() && s[pos] == '*') {
        ++pos;
        if (!primary()) return false;
        out.push_back({Op::product, {}, 0.0});
      } else {
        return true;
      }
    }
  }

  bool conjunction() {
    if (!product()) return false;
    while (is_keyword(peek_word(), "AND")) {
      pos += 3;
      if (!product()) return false;
      out.push_back({Op::and_op, {}, 0.0});
    }
    return true;
  }

  bool disjunction() {
    if (!conjunction()) return false;
    while (is_keyword(peek_word(), "OR")) {
      pos += 2;
      if (!conjunction()) return false;
      out.push_back({Op::or_op, {}, 0.0});
    }
    return true;
  }
};

}  // namespace

std::optional<FuzzyExpression> FuzzyExpression::parse(std::string_view text, std::string* why, std::size_t* offset) {
  Parser p{text};
  bool ok = p.disjunction();
  if (ok) {
    p.skip();
    if (p.pos < text.size()) {
      const std::string_view w = p.peek_word();
      ok = p.error(w.empty() ? std::string("unexpected \"") + text[p.pos] + "\" after a complete expression"
                             : "expected AND, OR or \"*\" before \"" + std::string(w) + "\"",
                   p.pos);
    }
  }
  if (!ok) {
    if (why) *why = p.why;
    if (offset) *offset = p.err_at;
    return std::nullopt;
  }
  FuzzyExpression e;
  e.terms_ = std::move(p.out);
  return e;
}

FuzzyExpression FuzzyExpression::conjunction(const std::vector<std::string>& names) {
  FuzzyExpression e;
  for (std::size_t i = 0; i < names.size(); ++i) {
    e.terms_.push_back({Term::Op::name, names[i], 0.0});
    if (i > 0) e.terms_.push_back({Term::Op::and_op, {}, 0.0});
  }
  return e;
}

std::vector<std::string> FuzzyExpression::names() const {
  std::vector<std::string> n;
  for (const Term& t : terms_)
    if (t.op == Term::Op::name && std::find(n.begin(), n.end(), t.name) == n.end()) n.push_back(t.name);
  return n;
}

std::size_t FuzzyExpression::depth() const {
  std::size_t d = 0, m = 0;
  for (const Term& t : terms_) {
    if (t.op == Term::Op::name || t.op == Term::Op::number) m = std::max(m, ++d);
    else --d;
  }
  return m;
}

// ----------------------------------------------------------------------------------------------
// Compilation and evaluation.

namespace {

[[noreturn]] void fail_stiffness(const std::string& context, const std::string& what) {
  throw std::invalid_argument((context.empty() ? std::string() : context + ": ") + what);
}

using math::axis_index;

void check_keys(const std::vector<double>& keys, const std::string& context, const std::string& dep) {
  if (keys.empty()) fail_stiffness(context, "dependency " + dep + " has no keys");
  for (std::size_t i = 0; i < keys.size(); ++i) {
    if (!std::isfinite(keys[i])) fail_stiffness(context, "dependency " + dep + ": a key is not a finite number");
    if (i > 0 && !(keys[i] > keys[i - 1])) fail_stiffness(context, "dependency " + dep + ": keys must be strictly increasing");
  }
}

}  // namespace

std::shared_ptr<const DynamicStiffness> DynamicStiffness::compile(const model::Skeleton& skeleton, const DofModel& dm,
                                                                  std::span<const Range> key_ranges,
                                                                  const std::vector<Input>& inputs) {
  if (key_ranges.size() != dm.size()) throw std::invalid_argument("DynamicStiffness::compile: one key range per DOF is needed");
  auto out = std::shared_ptr<DynamicStiffness>(new DynamicStiffness());
  DynamicStiffness& m = *out;
  m.programs_.assign(dm.size(), Program{});
  m.ranges_.resize(dm.size());
  for (std::size_t d = 0; d < dm.size(); ++d) {
    m.ranges_[d].lower = key_ranges[d].lower;
    m.ranges_[d].upper = key_ranges[d].upper;
    const auto f = dm.flip_controller(DofIndex{static_cast<std::int32_t>(d)});
    m.ranges_[d].flip = f ? f->value : -1;
  }
  std::vector<bool> described(dm.size(), false);
  for (const Input& in : inputs) {
    const std::string& ctx = in.context;
    if (in.dof.value < 0 || static_cast<std::size_t>(in.dof.value) >= dm.size()) fail_stiffness(ctx, "stiffness for a DOF the model does not have");
    const auto di = static_cast<std::size_t>(in.dof.value);
    if (described[di]) fail_stiffness(ctx, "the stiffness of " + dm.label(skeleton, in.dof) + " is described twice");
    described[di] = true;
    const DofStiffness& spec = in.spec;
    if (spec.dependencies.empty()) continue;
    if (!(spec.floor >= 0.0 && spec.floor <= 1.0)) fail_stiffness(ctx, "the stiffness floor must lie in [0, 1]");
    Program& prog = m.programs_[di];
    prog.floor = spec.floor;
    prog.dep_first = static_cast<std::uint32_t>(m.deps_.size());
    std::vector<std::string> names;
    for (const Dependency& dep : spec.dependencies) {
      if (dep.name.empty()) fail_stiffness(ctx, "a dependency has no name");
      if (std::find(names.begin(), names.end(), dep.name) != names.end()) fail_stiffness(ctx, "two dependencies are named " + dep.name);
      names.push_back(dep.name);
      const std::size_t dims = dep.controllers.size();
      if (dims < 1 || dims > 2) fail_stiffness(ctx, "dependency " + dep.name + " must have one or two controlling DOFs");
      if (dep.keys.size() != dims) fail_stiffness(ctx, "dependency " + dep.name + " needs one key list per controlling DOF");
      Dep cd;
      cd.dims = static_cast<std::uint8_t>(dims);
      std::size_t cells = 1;
      for (std::size_t k = 0; k < dims; ++k) {
        const DofRef& c = dep.controllers[k];
        if (!skeleton.find_joint(c.joint)) fail_stiffness(ctx, "dependency " + dep.name + ": the model has no joint \"" + c.joint + "\"");
        if (axis_index(c.axis) < 0) fail_stiffness(ctx, "dependency " + dep.name + ": \"" + std::string(1, c.axis) + "\" is not an axis x, y or z");
        const auto ci = dm.find(skeleton, c.joint, std::string(1, c.axis));
        if (!ci) fail_stiffness(ctx, "dependency " + dep.name + ": " + c.to_string() + " is not a DOF of the model");
        const Range& r = key_ranges[static_cast<std::size_t>(ci->value)];
        if (!std::isfinite(r.lower) || !std::isfinite(r.upper) || !(r.upper > r.lower))
          fail_stiffness(ctx, "dependency " + dep.name + ": its controlling DOF " + c.to_string() +
                        " has no finite range, so its relative position is undefined (give the DOF a range)");
        check_keys(dep.keys[k], ctx, dep.name);
        cd.controller[k] = ci->value;
        cd.key_first[k] = static_cast<std::uint32_t>(m.keys_.size());
        cd.key_count[k] = static_cast<std::uint32_t>(dep.keys[k].size());
        m.keys_.insert(m.keys_.end(), dep.keys[k].begin(), dep.keys[k].end());
        cells *= dep.keys[k].size();
      }
      if (dep.values.size() != cells)
        fail_stiffness(ctx, "dependency " + dep.name + " has " + std::to_string(dep.values.size()) + " values for " + std::to_string(cells) +
                      (dims == 1 ? " keys" : " grid cells (rows × columns)"));
      for (double v : dep.values)
        if (!(v >= 0.0 && v <= 1.0)) fail_stiffness(ctx, "dependency " + dep.name + ": every value must lie in [0, 1]");
      cd.value_first = static_cast<std::uint32_t>(m.values_.size());
      m.values_.insert(m.values_.end(), dep.values.begin(), dep.values.end());
      m.deps_.push_back(cd);
    }
    prog.dep_count = static_cast<std::uint32_t>(spec.dependencies.size());
    FuzzyExpression expr;
    if (spec.expression.empty()) {
      expr = FuzzyExpression::conjunction(names);
    } else {
      std::string why;
      std::size_t at = 0;
      auto parsed = FuzzyExpression::parse(spec.expression, &why, &at);
      if (!parsed) fail_stiffness(ctx, "expression \"" + spec.expression + "\", character " + std::to_string(at + 1) + ": " + why);
      expr = std::move(*parsed);
    }
    if (expr.depth() > kMaxDepth) fail_stiffness(ctx, "the expression is too deeply nested");
    for (const auto& n : expr.names())
      if (std::find(names.begin(), names.end(), n) == names.end()) fail_stiffness(ctx, "the expression names an unknown dependency \"" + n + "\"");
    const auto used = expr.names();
    for (const auto& n : names)
      if (std::find(used.begin(), used.end(), n) == used.end()) fail_stiffness(ctx, "dependency " + n + " is not used by the expression");
    prog.instr_first = static_cast<std::uint32_t>(m.instrs_.size());
    for (const auto& t : expr.postfix()) {
      Instr ins{t.op, 0, t.number};
      if (t.op == FuzzyExpression::Term::Op::name)
        ins.dep = prog.dep_first + static_cast<std::uint32_t>(std::find(names.begin(), names.end(), t.name) - names.begin());
      m.instrs_.push_back(ins);
    }
    prog.instr_count = static_cast<std::uint32_t>(expr.postfix().size());
  }
  return out;
}

double DynamicStiffness::relative_position(DofIndex c, std::span<const double> q) const {
  const KeyRange& r = ranges_[static_cast<std::size_t>(c.value)];
  double lo = r.lower, hi = r.upper;
  if (r.flip >= 0 && std::abs(std::remainder(q[static_cast<std::size_t>(r.flip)], 2 * std::numbers::pi)) > std::numbers::pi / 2) {
    // §8.3.2: the second swing's angle refers to the opposite end of the segment.
    lo += std::numbers::pi;
    hi += std::numbers::pi;
  }
  const double mid = 0.5 * (lo + hi);
  const double rep = mid + std::remainder(q[static_cast<std::size_t>(c.value)] - mid, 2 * std::numbers::pi);
  return (rep - lo) / (hi - lo);
}

double DynamicStiffness::dep_value(const Dep& dep, std::span<const double> q) const {
  const std::span<const double> k0(keys_.data() + dep.key_first[0], dep.key_count[0]);
  const double r0 = relative_position(DofIndex{dep.controller[0]}, q);
  if (dep.dims == 1) return interpolate_1d(k0, std::span<const double>(values_.data() + dep.value_first, dep.key_count[0]), r0);
  const std::span<const double> k1(keys_.data() + dep.key_first[1], dep.key_count[1]);
  const double r1 = relative_position(DofIndex{dep.controller[1]}, q);
  return interpolate_2d(k0, k1, std::span<const double>(values_.data() + dep.value_first, std::size_t{dep.key_count[0]} * dep.key_count[1]),
                        r0, r1);
}

double DynamicStiffness::evaluate(DofIndex d, std::span<const double> q) const {
  const Program& p = programs_[static_cast<std::size_t>(d.value)];
  if (p.instr_count == 0) return 1.0;
  std::array<double, kMaxDepth> st;
  std::size_t sp = 0;
  for (std::uint32_t i = p.instr_first; i < p.instr_first + p.instr_count; ++i) {
    const Instr& ins = instrs_[i];
    switch (ins.op) {
      case FuzzyExpression::Term::Op::name: st[sp++] = dep_value(deps_[ins.dep], q); break;
      case FuzzyExpression::Term::Op::number: st[sp++] = ins.number; break;
      case FuzzyExpression::Term::Op::and_op: --sp; st[sp - 1] = std::min(st[sp - 1], st[sp]); break;
      case FuzzyExpression::Term::Op::or_op: --sp; st[sp - 1] = std::max(st[sp - 1], st[sp]); break;
      case FuzzyExpression::Term::Op::product: --sp; st[sp - 1] *= st[sp]; break;
    }
  }
  return std::clamp(std::max(p.floor, st[0]), 0.0, 1.0);
}

double DynamicStiffness::dependency_value(DofIndex d, std::size_t k, std::span<const double> q) const {
  const Program& p = programs_.at(static_cast<std::size_t>(d.value));
  if (k >= p.dep_count) throw std::out_of_range("DynamicStiffness::dependency_value: no such dependency");
  return dep_value(deps_[p.dep_first + k], q);
}

std::size_t DynamicStiffness::dependency_count(DofIndex d) const {
  return programs_.at(static_cast<std::size_t>(d.value)).dep_count;
}

}  // namespace rameno::anatomy
