#include "rameno/io/mot.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>

#include "support/synthetic_solve.hpp"
#include "rameno/anatomy/dof_angles.hpp"
#include "rameno/ik/motion.hpp"
#include "rameno/model/animation.hpp"
#include "rameno/report/export.hpp"

namespace rameno::report {
namespace {

using namespace rameno::io;     // the formats under test
using namespace rameno::model;  // Motion and its curves

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::vector<std::string> split_tabs(const std::string& l) {
  std::vector<std::string> out;
  std::istringstream in(l);
  for (std::string f; std::getline(in, f, '\t');) out.push_back(f);
  return out;
}

TEST(Mot, HeaderIsOpenSimsAndAnglesAreDegrees) {
  static const testing::SyntheticSolve sy(20);
  const SolveRecord rec = sy.record();
  const model::Motion m = motion_from_solve(rec);
  const auto cols = solved_dofs(rec);
  const auto lines = lines_of(format_mot(sy.skeleton, sy.dofs, cols, m, sy.solution.q));
  // OpenSim 4's IK output header, line by line.
  ASSERT_GE(lines.size(), 11u);
  EXPECT_EQ(lines[0], "Coordinates");
  EXPECT_EQ(lines[1], "version=1");
  EXPECT_EQ(lines[2], "nRows=20");
  EXPECT_EQ(lines[3], "nColumns=" + std::to_string(cols.size() + 7));
  EXPECT_EQ(lines[4], "inDegrees=yes");
  EXPECT_EQ(lines[5], "");
  EXPECT_EQ(lines[6], "Units are S.I. units (second, meters, Newtons, ...)");
  EXPECT_EQ(lines[7].rfind("If the header above contains a line with 'inDegrees'", 0), 0u);
  EXPECT_EQ(lines[8], "");
  EXPECT_EQ(lines[9], "endheader");
  const auto labels = split_tabs(lines[10]);
  ASSERT_EQ(labels.size(), cols.size() + 7);
  EXPECT_EQ(labels[0], "time");
  EXPECT_EQ(labels[1], "root_tx");
  EXPECT_EQ(labels[7], sy.dofs.label(sy.skeleton, cols[0]));
  ASSERT_EQ(lines.size(), 11u + 20u);
  const std::size_t nd = sy.dofs.size();
  const Eigen::Vector3d c = sy.skeleton.joint(sy.skeleton.root()).center;
  for (std::size_t f = 0; f < 20; ++f) {
    const auto v = split_tabs(lines[11 + f]);
    ASSERT_EQ(v.size(), labels.size());
    EXPECT_NEAR(std::stod(v[0]), sy.solution.frames[f].time, 1e-8);
    const Eigen::Vector3d p = sy.solution.placement[f].rotation * c + sy.solution.placement[f].translation;
    EXPECT_NEAR(std::stod(v[1]), p.x(), 1e-8);
    EXPECT_NEAR(std::stod(v[3]), p.z(), 1e-8);
    for (std::size_t k = 0; k < cols.size(); ++k)
      EXPECT_NEAR(std::stod(v[7 + k]), sy.solution.q[f * nd + static_cast<std::size_t>(cols[k].value)] * 180.0 / std::numbers::pi, 1e-8);
    // The root orientation columns recompose to the placement (Z, X, Y intrinsic, degrees).
    const double d = std::numbers::pi / 180.0;
    const Eigen::Quaterniond r = Eigen::AngleAxisd(std::stod(v[4]) * d, Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(std::stod(v[5]) * d, Eigen::Vector3d::UnitX()) *
                                 Eigen::AngleAxisd(std::stod(v[6]) * d, Eigen::Vector3d::UnitY());
    const Eigen::Quaterniond want = sy.solution.placement[f].rotation *
                                    sy.dofs.joint_rotation(sy.skeleton.root(), sy.solution.q_of(f));
    EXPECT_LT(r.angularDistance(want), 1e-7);
  }
}

}  // namespace
}  // namespace rameno::report
