#include "rameno/anatomy/joint_frame.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "rameno/math/euler.hpp"

namespace rameno::anatomy {

AxisExpr AxisExpr::vector(PointRef from, PointRef to) {
  AxisExpr e;
  e.op = Op::vector;
  e.from = std::move(from);
  e.to = std::move(to);
  return e;
}

AxisExpr AxisExpr::fixed(const Eigen::Vector3d& direction) {
  AxisExpr e;
  e.op = Op::direction;
  e.direction = direction;
  return e;
}

AxisExpr AxisExpr::cross(AxisExpr a, AxisExpr b) {
  AxisExpr e;
  e.op = Op::cross;
  e.operands.push_back(std::move(a));
  e.operands.push_back(std::move(b));
  return e;
}

AxisExpr AxisExpr::axis_ref(char name) {
  AxisExpr e;
  e.op = Op::axis;
  e.axis = name;
  return e;
}

namespace {

using math::axis_index;

std::string prefix(std::string_view context) {
  return context.empty() ? std::string() : std::string(context) + ": ";
}

[[noreturn]] void fail(std::string_view context, std::size_t line, const std::string& what) {
  std::string msg = prefix(context);
  if (line > 0) msg += "axis on line " + std::to_string(line) + ": ";
  throw std::invalid_argument(msg + what);
}

struct Evaluator {
  const model::Skeleton& s;
  std::string_view context;
  std::size_t line = 0;
  std::array<std::optional<Eigen::Vector3d>, 3> defined{};

  Eigen::Vector3d point(const PointRef& p) const {
    if (p.kind == PointRef::Kind::joint) {
      const auto j = s.find_joint(p.name);
      if (!j) fail(context, line, "the model has no joint \"" + p.name + "\"");
      return s.joint(*j).center;
    }
    const auto st = s.find_site(p.name);
    if (!st) fail(context, line, "the model has no Site \"" + p.name + "\"");
    return s.site(*st).position;
  }

  Eigen::Vector3d eval(const AxisExpr& e) const {
    switch (e.op) {
      case AxisExpr::Op::vector: {
        const Eigen::Vector3d v = point(e.to) - point(e.from);
        // Two model points closer than 1 µm cannot give a direction.
        if (!(v.norm() > 1e-6))
          fail(context, line, "the points " + e.from.name + " and " + e.to.name + " coincide, so they give no direction");
        return v;
      }
      case AxisExpr::Op::direction:
        if (!e.direction.allFinite() || !(e.direction.norm() > 1e-12)) fail(context, line, "a fixed direction must be a non-zero vector");
        return e.direction;
      case AxisExpr::Op::cross: {
        if (e.operands.size() != 2) fail(context, line, "a cross product needs exactly two operands");
        const Eigen::Vector3d a = eval(e.operands[0]), b = eval(e.operands[1]);
        const Eigen::Vector3d c = a.cross(b);
        // |a × b| = |a||b| sin(angle): operands within about 0.06° of parallel give no direction.
        if (!(c.norm() > 1e-3 * a.norm() * b.norm()))
          fail(context, line, "the operands of the cross product are parallel, so it gives no direction");
        return c;
      }
      case AxisExpr::Op::axis: {
        const int i = axis_index(e.axis);
        if (i < 0) fail(context, line, std::string("there is no axis \"") + e.axis + "\" (axes are x, y, z)");
        if (!defined[static_cast<std::size_t>(i)])
          fail(context, line, std::string("axis ") + e.axis + " is used before it is defined");
        return *defined[static_cast<std::size_t>(i)];
      }
    }
    fail(context, line, "unknown axis expression");
  }
};

// Sign of the completion: e_c = sign · (e_a × e_b) for the axis indices a, b, c of a frame.
double completion_sign(int a, int b) { return ((b - a + 3) % 3 == 1) ? 1.0 : -1.0; }

double skew(const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
  return std::asin(std::min(1.0, std::abs(u.normalized().dot(v.normalized()))));
}

}  // namespace

JointFrame evaluate_frame(const FrameRecipe& recipe, const model::Skeleton& skeleton, std::string_view context) {
  if (recipe.axes.size() < 2 || recipe.axes.size() > 3)
    fail(context, 0, "a joint frame needs two or three axes, the recipe defines " + std::to_string(recipe.axes.size()));
  Evaluator ev{skeleton, context};
  std::array<int, 3> order{-1, -1, -1};
  for (std::size_t k = 0; k < recipe.axes.size(); ++k) {
    const AxisDefinition& def = recipe.axes[k];
    ev.line = def.line;
    const int i = axis_index(def.name);
    if (i < 0) fail(context, def.line, std::string("there is no axis \"") + def.name + "\" (axes are x, y, z)");
    if (ev.defined[static_cast<std::size_t>(i)]) fail(context, def.line, std::string("axis ") + def.name + " is defined twice");
    ev.defined[static_cast<std::size_t>(i)] = ev.eval(def.expr).normalized();
    order[k] = i;
  }
  const auto at = [&](int i) -> const Eigen::Vector3d& { return *ev.defined[static_cast<std::size_t>(i)]; };
  JointFrame f;
  const int a = order[0], b = order[1];
  const int c = 3 - a - b;
  const Eigen::Vector3d& u = at(a);
  f.skew_rad = skew(u, at(b));
  const Eigen::Vector3d along = at(b) - at(b).dot(u) * u;
  if (!(along.norm() > 1e-3))
    fail(context, recipe.axes[1].line,
         std::string("axes ") + recipe.axes[0].name + " and " + recipe.axes[1].name + " are parallel, so they span no frame");
  const Eigen::Vector3d v = along.normalized();
  const Eigen::Vector3d w = completion_sign(a, b) * u.cross(v);
  if (recipe.axes.size() == 3) {
    const Eigen::Vector3d& given = at(c);
    f.skew_rad = std::max({f.skew_rad, skew(u, given), skew(at(b), given)});
    if (given.dot(w) < 0.0) {
      if (!recipe.complete_right_handed) {
        ev.line = recipe.axes[2].line;
        fail(context, ev.line,
             std::string("axes x, y, z form a left-handed frame: axis ") + recipe.axes[2].name +
                 " points opposite to the right-handed completion of " + recipe.axes[0].name + " and " +
                 recipe.axes[1].name + " (swap the operands of its cross product, or reverse its vector)");
      }
      f.reversed_axis = recipe.axes[2].name;
    }
  }
  if (f.skew_rad > kMaxAxisSkewRad)
  {
    char deg[32];
    std::snprintf(deg, sizeof deg, "%.1f", f.skew_rad * 180.0 / 3.14159265358979323846);
    fail(context, 0,
         std::string("the recipe's axes are ") + deg + "° from perpendicular; they should be (nearly) orthogonal by construction");
  }
  f.basis.col(a) = u;
  f.basis.col(b) = v;
  f.basis.col(c) = w;
  return f;
}

std::string mirror_name(std::string_view name) {
  if (name.size() > 2 && name[1] == '_') {
    if (name[0] == 'r') return "l" + std::string(name.substr(1));
    if (name[0] == 'l') return "r" + std::string(name.substr(1));
  }
  return std::string(name);
}

namespace {

// Mirrors an expression without any reversal; returns true when its value is a polar vector
// (mirrors to M·e) and false for an axial one (mirrors to −M·e).
bool mirror_expr(AxisExpr& e, const std::function<std::string(std::string_view)>& rename) {
  switch (e.op) {
    case AxisExpr::Op::vector:
      e.from.name = rename(e.from.name);
      e.to.name = rename(e.to.name);
      return true;
    case AxisExpr::Op::direction:
      e.direction.x() = -e.direction.x();
      return true;
    case AxisExpr::Op::axis:
      return false;
    case AxisExpr::Op::cross: {
      bool polar_a = true, polar_b = true;
      if (e.operands.size() == 2) {
        polar_a = mirror_expr(e.operands[0], rename);
        polar_b = mirror_expr(e.operands[1], rename);
      }
      // (s_a M a) × (s_b M b) = −s_a s_b M (a × b): polar × polar and axial × axial are axial.
      return polar_a != polar_b;
    }
  }
  return true;
}

}  // namespace

FrameRecipe mirror_frame(const FrameRecipe& recipe, const std::function<std::string(std::string_view)>& rename) {
  FrameRecipe out = recipe;
  for (auto& def : out.axes) {
    if (!mirror_expr(def.expr, rename)) continue;
    // A polar value mirrors to M·a, but a frame axis must mirror to −M·a: reverse it.
    switch (def.expr.op) {
      case AxisExpr::Op::vector: std::swap(def.expr.from, def.expr.to); break;
      case AxisExpr::Op::direction: def.expr.direction = -def.expr.direction; break;
      case AxisExpr::Op::cross:
        if (def.expr.operands.size() == 2) std::swap(def.expr.operands[0], def.expr.operands[1]);
        break;
      case AxisExpr::Op::axis: break;
    }
  }
  return out;
}

}  // namespace rameno::anatomy
