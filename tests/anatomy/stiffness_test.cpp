#include "rameno/anatomy/stiffness.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <random>

namespace rameno::anatomy {
namespace {

using ::testing::HasSubstr;

double rad(double deg) { return deg * std::numbers::pi / 180.0; }

TEST(Interpolate1d, LinearBetweenKeysConstantBeyond) {
  const std::vector<double> k{0, 0.1, 0.95, 1}, v{0.1, 1, 1, 0.5};  // table 8.1
  EXPECT_DOUBLE_EQ(interpolate_1d(k, v, 0.0), 0.1);
  EXPECT_DOUBLE_EQ(interpolate_1d(k, v, 0.1), 1.0);
  EXPECT_NEAR(interpolate_1d(k, v, 0.05), 0.55, 1e-15);
  EXPECT_NEAR(interpolate_1d(k, v, 0.025), 0.1 + 0.25 * 0.9, 1e-15);
  EXPECT_NEAR(interpolate_1d(k, v, 0.975), 0.75, 1e-15);
  EXPECT_DOUBLE_EQ(interpolate_1d(k, v, 1.0), 0.5);
  EXPECT_DOUBLE_EQ(interpolate_1d(k, v, -3.0), 0.1);
  EXPECT_DOUBLE_EQ(interpolate_1d(k, v, 7.0), 0.5);
  const std::vector<double> one{0.5}, c{0.3};
  EXPECT_DOUBLE_EQ(interpolate_1d(one, c, -1.0), 0.3);
  EXPECT_DOUBLE_EQ(interpolate_1d(one, c, 2.0), 0.3);
  EXPECT_THROW((void)interpolate_1d(k, c, 0.5), std::invalid_argument);
}

TEST(Interpolate2d, BilinearByHand) {
  // Rows keyed 0 and 1, columns 0 and 0.5: v(r, c) = 1 + 2 r + 4 c + 8 r c on the corners, so the
  // bilinear interpolant is that function everywhere inside.
  const std::vector<double> rk{0, 1}, ck{0, 0.5};
  const auto f = [](double r, double c) { return 1 + 2 * r + 4 * c + 8 * r * c; };
  const std::vector<double> v{f(0, 0), f(0, 0.5), f(1, 0), f(1, 0.5)};
  for (const auto& [r, c] : {std::pair{0.3, 0.1}, {0.9, 0.45}, {0.0, 0.25}, {1.0, 0.5}})
    EXPECT_NEAR(interpolate_2d(rk, ck, v, r, c), f(r, c), 1e-14) << r << " " << c;
  // Beyond the edges: clamped to them.
  EXPECT_NEAR(interpolate_2d(rk, ck, v, -1.0, 2.0), f(0, 0.5), 1e-14);
  EXPECT_THROW((void)interpolate_2d(rk, ck, std::vector<double>{1, 2, 3}, 0, 0), std::invalid_argument);
}

TEST(Interpolate2d, EitherDimensionFirstGivesTheSameValue) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  const std::vector<double> rk{0, 0.2, 0.7, 1}, ck{0, 0.4, 1};
  std::vector<double> v(12), vt(12);
  for (auto& x : v) x = u(rng);
  for (std::size_t r = 0; r < 4; ++r)
    for (std::size_t c = 0; c < 3; ++c) vt[c * 4 + r] = v[r * 3 + c];
  for (int i = 0; i < 100; ++i) {
    const double r = u(rng), c = u(rng);
    EXPECT_NEAR(interpolate_2d(rk, ck, v, r, c), interpolate_2d(ck, rk, vt, c, r), 1e-14);
  }
}

double eval(const std::string& text, const std::map<std::string, double>& vals) {
  const auto e = FuzzyExpression::parse(text);
  EXPECT_TRUE(e.has_value()) << text;
  if (!e) return -1;
  return e->evaluate([&](const std::string& n) { return vals.at(n); });
}

TEST(FuzzyExpression, AndIsMinOrIsMaxProductMultiplies) {
  const std::map<std::string, double> v{{"A", 0.2}, {"B", 0.5}, {"C", 0.3}, {"D", 0.9}};
  EXPECT_DOUBLE_EQ(eval("A AND B", v), 0.2);
  EXPECT_DOUBLE_EQ(eval("A OR B", v), 0.5);
  EXPECT_DOUBLE_EQ(eval("A * B", v), 0.1);
  // AND binds tighter than OR: (A AND B) OR C = 0.3, whereas A AND (B OR C) = 0.2.
  EXPECT_DOUBLE_EQ(eval("A AND B OR C", v), 0.3);
  EXPECT_DOUBLE_EQ(eval("C OR A AND B", v), 0.3);
  EXPECT_DOUBLE_EQ(eval("A AND (B OR C)", v), 0.2);
  // * binds tighter than AND: min(B·D, C) = 0.3; (B AND D)·C = 0.15.
  EXPECT_DOUBLE_EQ(eval("B * D AND C", v), 0.3);
  EXPECT_DOUBLE_EQ(eval("(B AND D) * C", v), 0.15);
  EXPECT_DOUBLE_EQ(eval("b and d", {{"b", 0.5}, {"d", 0.9}}), 0.5);
  EXPECT_DOUBLE_EQ(eval("A OR 0.25", v), 0.25);
  EXPECT_DOUBLE_EQ(eval("  ((D))  ", v), 0.9);
  EXPECT_DOUBLE_EQ(eval("A OR B OR C OR D", v), 0.9);
  const auto e = FuzzyExpression::parse("SCx AND (SCz OR GHx OR GHz)");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->names(), (std::vector<std::string>{"SCx", "SCz", "GHx", "GHz"}));
  EXPECT_EQ(e->depth(), 3u);
}

TEST(FuzzyExpression, ErrorsNameThePlace) {
  const auto fails_at = [](const std::string& text, std::size_t where, const std::string& what) {
    std::string why;
    std::size_t at = 99;
    EXPECT_FALSE(FuzzyExpression::parse(text, &why, &at).has_value()) << text;
    EXPECT_EQ(at, where) << text << ": " << why;
    EXPECT_THAT(why, HasSubstr(what)) << text;
  };
  fails_at("A AND", 5, "ends");
  fails_at("AND A", 0, "before \"AND\"");
  fails_at("A B", 2, "expected AND, OR or \"*\" before \"B\"");
  fails_at("(A OR B", 7, "\")\"");
  fails_at("A)", 1, "after a complete expression");
  fails_at("ACx AND/OR B", 7, "\"/\"");  // §8.4 prints "AND/OR" as an either-or, not as an operator
  fails_at("A OR 1.5", 5, "[0, 1]");
  fails_at("", 0, "ends");
  fails_at(std::string(100, '(') + "A" + std::string(100, ')'), 64, "nested too deeply");
}

// A joint with DOFs x, y, z about the model axes; y limited to −30…60°, z to −90…90°.
struct Fixture {
  model::Skeleton s;
  DofModel dm;
  std::vector<Range> ranges;
  Fixture() {
    model::SkeletonBuilder b;
    b.add_joint(model::Joint{.name = "root", .center = {0, 0, 0}});
    b.add_joint(model::Joint{.name = "j", .center = {0, 1, 0}}, std::string_view("root"));
    s = std::move(b).build();
    JointDofSpec spec;
    spec.joint = "j";
    spec.sequence = "xzy";
    spec.limits[0] = Range{rad(-10), rad(10)};
    spec.limits[1] = Range{rad(-30), rad(60)};
    spec.limits[2] = Range{rad(-90), rad(90)};
    dm = DofModelBuilder(s, {spec}, false).build();
    for (const auto& d : dm.dofs()) ranges.push_back(Range{d.lower, d.upper});
  }
  DofIndex d(char a) const { return *dm.find(s, "j", std::string(1, a)); }
  std::shared_ptr<const DynamicStiffness> compile(std::vector<Dependency> deps, std::string expr = {}, double floor = 0,
                                                  char on = 'x') const {
    DynamicStiffness::Input in{d(on), {}, "test"};
    in.spec.dependencies = std::move(deps);
    in.spec.expression = std::move(expr);
    in.spec.floor = floor;
    return DynamicStiffness::compile(s, dm, ranges, {in});
  }
};

Dependency dep(std::string name, char axis, std::vector<double> keys, std::vector<double> values) {
  Dependency d;
  d.name = std::move(name);
  d.controllers = {DofRef{"j", axis}};
  d.keys = {std::move(keys)};
  d.values = std::move(values);
  return d;
}

TEST(DynamicStiffness, KeysAreRelativePositionsInTheRange) {
  Fixture f;
  const auto st = f.compile({dep("Y", 'y', {0, 0.5, 1}, {0.2, 1, 0.4})});
  std::vector<double> q(f.dm.size(), 0.0);
  // y = 0 in −30…60 is key 1/3: 0.2 + (1/3)/0.5 · 0.8.
  EXPECT_NEAR(st->relative_position(f.d('y'), q), 1.0 / 3.0, 1e-15);
  EXPECT_NEAR(st->evaluate(f.d('x'), q), 0.2 + (2.0 / 3.0) * 0.8, 1e-12);
  q[static_cast<std::size_t>(f.d('y').value)] = rad(60);
  EXPECT_NEAR(st->evaluate(f.d('x'), q), 0.4, 1e-12);
  // Angles are periodic: 60° + 360° is the same key.
  q[static_cast<std::size_t>(f.d('y').value)] = rad(420);
  EXPECT_NEAR(st->relative_position(f.d('y'), q), 1.0, 1e-12);
  // Beyond the range the end value holds (damping with a floor, §8.3.6).
  q[static_cast<std::size_t>(f.d('y').value)] = rad(100);
  EXPECT_NEAR(st->relative_position(f.d('y'), q), 130.0 / 90.0, 1e-12);
  EXPECT_NEAR(st->evaluate(f.d('x'), q), 0.4, 1e-12);
  // DOFs without a description are free.
  EXPECT_EQ(st->evaluate(f.d('z'), q), 1.0);
  EXPECT_EQ(st->dependency_count(f.d('x')), 1u);
  EXPECT_EQ(st->dependency_count(f.d('z')), 0u);
}

TEST(DynamicStiffness, SecondSwingLookUpShiftsBy180Degrees) {
  Fixture f;
  f.dm = DofModelBuilder(f.dm).set_flip(f.d('y'), f.d('z')).build();  // sequence xzy: y is swing 2, z swing 1
  const auto st = f.compile({dep("Y", 'y', {0, 1}, {0, 1})});
  std::vector<double> q(f.dm.size(), 0.0);
  q[static_cast<std::size_t>(f.d('y').value)] = rad(200);
  // With swing 1 at 0, 200° is (200 − 360 + 30)/90 = −1.444 below the range.
  EXPECT_NEAR(st->relative_position(f.d('y'), q), (200.0 - 360.0 + 30.0) / 90.0, 1e-12);
  // Beyond 90° of swing 1 the look-up subtracts 180°: (200 − 180 + 30) / 90.
  q[static_cast<std::size_t>(f.d('z').value)] = rad(95);
  EXPECT_NEAR(st->relative_position(f.d('y'), q), 50.0 / 90.0, 1e-12);
  EXPECT_NEAR(st->evaluate(f.d('x'), q), 50.0 / 90.0, 1e-12);
  q[static_cast<std::size_t>(f.d('z').value)] = rad(-95);
  EXPECT_NEAR(st->relative_position(f.d('y'), q), 50.0 / 90.0, 1e-12);
}

TEST(DynamicStiffness, ExpressionsAndFloor) {
  Fixture f;
  const auto a = dep("A", 'y', {0, 1}, {0.2, 0.2}), b = dep("B", 'z', {0, 1}, {0.6, 0.6});
  std::vector<double> q(f.dm.size(), 0.0);
  EXPECT_NEAR(f.compile({a, b})->evaluate(f.d('x'), q), 0.2, 1e-15) << "AND of all without an expression";
  EXPECT_NEAR(f.compile({a, b}, "A OR B")->evaluate(f.d('x'), q), 0.6, 1e-15);
  EXPECT_NEAR(f.compile({a, b}, "A * B")->evaluate(f.d('x'), q), 0.12, 1e-15);
  EXPECT_NEAR(f.compile({a, b}, "A * B", 0.15)->evaluate(f.d('x'), q), 0.15, 1e-15) << "floor";
  EXPECT_NEAR(f.compile({a, b}, "A AND 0.1 OR B")->evaluate(f.d('x'), q), 0.6, 1e-15);
}

TEST(DynamicStiffness, TwoDimensionalDependency) {
  Fixture f;
  Dependency d;
  d.name = "YZ";
  d.controllers = {DofRef{"j", 'y'}, DofRef{"j", 'z'}};
  d.keys = {{0, 1}, {0, 1}};
  d.values = {0.0, 0.4, 0.8, 1.0};  // rows: y key 0, 1; columns: z key 0, 1
  const auto st = f.compile({d});
  std::vector<double> q(f.dm.size(), 0.0);
  q[static_cast<std::size_t>(f.d('y').value)] = rad(-30 + 0.25 * 90);  // y key 0.25
  q[static_cast<std::size_t>(f.d('z').value)] = rad(-90 + 0.5 * 180);  // z key 0.5
  // Along z on both rows: 0.2 and 0.9; then along y: 0.2 + 0.25 · 0.7.
  EXPECT_NEAR(st->evaluate(f.d('x'), q), 0.2 + 0.25 * 0.7, 1e-12);
}

TEST(DynamicStiffness, CompileErrors) {
  Fixture f;
  const auto message = [&](std::vector<Dependency> deps, std::string expr = {}) -> std::string {
    try {
      (void)f.compile(std::move(deps), std::move(expr));
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "(accepted)";
  };
  const auto good = dep("A", 'y', {0, 1}, {0, 1});
  Dependency unknown_joint = good;
  unknown_joint.controllers[0].joint = "nope";
  EXPECT_THAT(message({unknown_joint}), HasSubstr("no joint \"nope\""));
  Dependency unlimited = good;
  unlimited.controllers[0].axis = 'q';
  EXPECT_THAT(message({unlimited}), HasSubstr("not an axis"));
  EXPECT_THAT(message({dep("A", 'y', {0, 0}, {0, 1})}), HasSubstr("strictly increasing"));
  EXPECT_THAT(message({dep("A", 'y', {0, 1}, {0, 1, 1})}), HasSubstr("3 values for 2 keys"));
  EXPECT_THAT(message({dep("A", 'y', {0, 1}, {0, 1.5})}), HasSubstr("[0, 1]"));
  EXPECT_THAT(message({good, good}), HasSubstr("two dependencies are named A"));
  EXPECT_THAT(message({good}, "A OR B"), HasSubstr("unknown dependency \"B\""));
  EXPECT_THAT(message({good, dep("B", 'z', {0, 1}, {0, 1})}, "A"), HasSubstr("B is not used"));
  EXPECT_THAT(message({good}, "A AND"), HasSubstr("character 6"));
  // A controlling DOF needs a finite range for its relative position.
  std::vector<Range> ranges = f.ranges;
  ranges[static_cast<std::size_t>(f.d('y').value)] = Range{};
  DynamicStiffness::Input in{f.d('x'), {}, "ctx"};
  in.spec.dependencies = {good};
  try {
    (void)DynamicStiffness::compile(f.s, f.dm, ranges, {in});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("ctx: dependency A: its controlling DOF j.y has no finite range"));
  }
  EXPECT_THROW((void)DynamicStiffness::compile(f.s, f.dm, f.ranges, {in, in}), std::invalid_argument);
}

}  // namespace
}  // namespace rameno::anatomy
