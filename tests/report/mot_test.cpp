#include "rameno/io/mot.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "support/synthetic_solve.hpp"
#include "rameno/anatomy/dof_angles.hpp"
#include "rameno/ik/motion.hpp"
#include "rameno/model/animation.hpp"
#include "rameno/report/export.hpp"
#include "rameno/report/isb_angles.hpp"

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


// A CSV text as rows of cells (the frame, time and angle files rameno writes have no quoting).
std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& l : lines_of(text)) {
    std::vector<std::string> cells;
    std::istringstream in(l);
    for (std::string c; std::getline(in, c, ',');) cells.push_back(c);
    if (!l.empty() && l.back() == ',') cells.emplace_back();
    rows.push_back(cells);
  }
  return rows;
}
std::size_t column(const std::vector<std::string>& head, const std::string& name) {
  const auto it = std::find(head.begin(), head.end(), name);
  EXPECT_NE(it, head.end()) << name;
  return static_cast<std::size_t>(it - head.begin());
}

TEST(Mot, MoblArmsNamesAreTheCoordinatesOfTheSameAngles) {
  static const testing::SyntheticSolve sy(20);
  const SolveRecord rec = sy.record();
  const model::Motion m = motion_from_solve(rec);
  const auto cols = solved_dofs(rec);
  std::string why;
  const auto layout = mot_layout(rec, io::MotNames::mobl_arms, &why);
  ASSERT_TRUE(layout) << why;
  const auto mot = lines_of(format_mot(sy.skeleton, sy.dofs, cols, m, sy.solution.q, *layout));
  ASSERT_EQ(mot.size(), 11u + 20u);
  EXPECT_EQ(mot[3], "nColumns=" + std::to_string(cols.size() + 7 + 3));
  const auto head = split_tabs(mot[10]);
  ASSERT_EQ(head.size(), cols.size() + 10);
  // The three humerothoracic coordinates right after the root's, then the DOFs, r_elbow.z renamed.
  EXPECT_EQ(std::vector<std::string>(head.begin() + 7, head.begin() + 10),
            (std::vector<std::string>{"elv_angle", "shoulder_elv", "shoulder_rot"}));
  EXPECT_EQ(std::count(head.begin(), head.end(), "elbow_flexion"), 1);
  EXPECT_EQ(std::count(head.begin(), head.end(), "r_elbow.z"), 0);
  // Every other DOF keeps rameno's name.
  for (std::size_t k = 0; k < cols.size(); ++k) {
    const std::string label = sy.dofs.label(sy.skeleton, cols[k]);
    EXPECT_EQ(head[10 + k], label == "r_elbow.z" ? "elbow_flexion" : label);
  }
  // The values are angles-isb.csv's and angles.csv's (their 4 decimals).
  const auto table = isb_angle_table(rec);
  ASSERT_TRUE(table);
  const auto isb = csv_rows(format_isb_angles_csv(rec, *table));
  const auto angles = csv_rows(format_angles_csv(rec));
  ASSERT_EQ(isb.size(), 21u);
  ASSERT_EQ(angles.size(), 21u);
  const std::pair<const char*, const char*> pairs[] = {
      {"elv_angle", "ht.plane_of_elevation"}, {"shoulder_elv", "ht.elevation"}, {"shoulder_rot", "ht.axial_rotation"}};
  for (std::size_t f = 0; f < 20; ++f) {
    const auto row = split_tabs(mot[11 + f]);
    for (const auto& [coordinate, isb_column] : pairs) {
      const std::string cell = isb[1 + f][column(isb[0], isb_column)];
      ASSERT_FALSE(cell.empty()) << f;
      EXPECT_NEAR(std::stod(row[column(head, coordinate)]), std::stod(cell), 0.6e-4) << coordinate << " frame " << f;
    }
    EXPECT_NEAR(std::stod(row[column(head, "elbow_flexion")]), std::stod(angles[1 + f][column(angles[0], "r_elbow.z")]), 0.6e-4)
        << f;
  }
  // The arm goes up to 86° of abduction: shoulder_elv follows it (elevation ≥ 0, near 86° at the top).
  const double top = std::stod(split_tabs(mot[11 + 10])[column(head, "shoulder_elv")]);
  EXPECT_GT(top, 70.0);
  EXPECT_LT(top, 100.0);
  // rameno's names: no extra column, nothing renamed.
  const auto plain = mot_layout(rec, io::MotNames::rameno);
  ASSERT_TRUE(plain);
  EXPECT_TRUE(plain->extra.empty());
  EXPECT_EQ(format_mot(sy.skeleton, sy.dofs, cols, m, sy.solution.q, *plain), format_mot(sy.skeleton, sy.dofs, cols, m, sy.solution.q));
  EXPECT_EQ(io::parse_mot_names("mobl-arms"), io::MotNames::mobl_arms);
  EXPECT_EQ(io::parse_mot_names("rameno"), io::MotNames::rameno);
  EXPECT_FALSE(io::parse_mot_names("MoBL"));
}

}  // namespace
}  // namespace rameno::report
