#include "rameno/io/sites_csv.hpp"

#include <gtest/gtest.h>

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

std::vector<std::string> split(const std::string& l, char d) {
  std::vector<std::string> out;
  std::istringstream in(l);
  for (std::string f; std::getline(in, f, d);) out.push_back(f);
  return out;
}

TEST(SitesCsv, EverySiteInTheLabsAxesInMetres) {
  // A skeleton with two sites, posed by hand, written for a +Z-up lab: model = (x, z, −y)_lab, so
  // lab = (x_model, −z_model, y_model).
  model::SkeletonBuilder b;
  model::Joint root;
  root.name = "HumanoidRoot";
  root.center = Eigen::Vector3d(0, 1, 0);
  b.add_joint(root);
  model::Joint arm;
  arm.name = "r_shoulder";
  arm.center = Eigen::Vector3d(-0.2, 1.4, 0);
  b.add_joint(arm, "HumanoidRoot");
  model::Site ts;
  ts.name = "r_trigonum_spinae";
  ts.position = Eigen::Vector3d(0, 1.3, -0.1);
  b.add_site(ts, "HumanoidRoot");
  model::Site hand;
  hand.name = "r_hand";
  hand.position = Eigen::Vector3d(-0.2, 0.9, 0);
  b.add_site(hand, "r_shoulder");
  const model::Skeleton s = std::move(b).build();
  model::Motion m(2, 2, 100.0);
  m.frame_numbers = {7, 8};
  m.root_translation[1] = Eigen::Vector3d(1, 0, 2);
  // Frame 1: arm abducted 90° (hand from below the shoulder to its side, −X).
  m.rotation(1, model::JointId{1}) = Eigen::AngleAxisd(-0.5 * std::numbers::pi, Eigen::Vector3d::UnitZ());
  const auto lines = split(format_sites_csv(s, m, mocap::LabAxes::z_up()), '\n');
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], "frame,time,r_trigonum_spinae.x,r_trigonum_spinae.y,r_trigonum_spinae.z,r_hand.x,r_hand.y,r_hand.z");
  EXPECT_EQ(lines[1], "7,0.000000,0.000000,0.100000,1.300000,-0.200000,0.000000,0.900000");
  // Frame 2, model: TS (1, 1.3, 1.9); hand at the shoulder (−0.2, 1.4, 0) + 0.5 m towards −X
  // = (−0.7, 1.4, 0), moved by (1, 0, 2) → (0.3, 1.4, 2). Lab: (x, −z, y).
  const auto v = split(lines[2], ',');
  ASSERT_EQ(v.size(), 8u);
  EXPECT_EQ(v[0], "8");
  EXPECT_NEAR(std::stod(v[1]), 0.01, 1e-12);
  const double want[6] = {1.0, -1.9, 1.3, 0.3, -2.0, 1.4};
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(std::stod(v[2 + k]), want[k], 1e-6) << k;
}

TEST(SitesCsv, MarkerSitesOfASolvedTrialComeBackToTheMeasuredLabPositions) {
  static const testing::SyntheticSolve sy(20);
  const model::Motion m = motion_from_solve(sy.record());
  const auto lines = split(format_sites_csv(sy.skeleton, m, sy.trial.lab_axes), '\n');
  const auto header = split(lines[0], ',');
  const auto col = static_cast<std::size_t>(std::find(header.begin(), header.end(), "r_hand.x") - header.begin());
  ASSERT_LT(col, header.size());
  const auto hand = *sy.trial.find_marker("r_hand");
  for (std::size_t f = 0; f < 20; ++f) {
    const auto v = split(lines[1 + f], ',');
    const Eigen::Vector3d lab(std::stod(v[col]), std::stod(v[col + 1]), std::stod(v[col + 2]));
    // The measured marker in lab axes (the trial keeps model axes: map back by hand, x, −z, y) is
    // as far from the Site as the solve says it is.
    const Eigen::Vector3d mk = sy.trial.at(f, hand);
    const double error = sy.solution.marker_error_m[f * sy.solution.marker_count + hand];
    EXPECT_NEAR((lab - Eigen::Vector3d(mk.x(), -mk.z(), mk.y())).norm(), error, 2e-6) << f;
  }
}

}  // namespace
}  // namespace rameno::report
