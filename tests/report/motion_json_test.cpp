#include "rameno/report/motion_json.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "support/synthetic_solve.hpp"
#include "rameno/anatomy/dof_angles.hpp"
#include "rameno/ik/motion.hpp"
#include "rameno/model/animation.hpp"
#include "rameno/report/export.hpp"
#include "rameno/io/motion_x3d.hpp"

namespace rameno::report {
namespace {

using namespace rameno::io;     // the formats under test
using namespace rameno::model;  // Motion and its curves

TEST(MotionJson, HoldsWhatTheViewerShowsFrameByFrame) {
  static const testing::SyntheticSolve sy(30);
  const SolveRecord rec = sy.record();
  const model::Motion m = motion_from_solve(rec);
  MotionJsonOptions o;
  o.scapula = scapula_sites(sy.skeleton);
  o.title = "abd";
  // Through text, as the viewer gets it.
  const nlohmann::json j = nlohmann::json::parse(format_motion_json(rec, m, sy.solution.q, o));
  const std::size_t nf = 30;
  EXPECT_EQ(j["format"], "rameno-motion");
  EXPECT_EQ(j["version"], 1);
  EXPECT_TRUE(j["smoothing_hz"].is_null());
  ASSERT_EQ(j["frames"].size(), nf);
  ASSERT_EQ(j["times"].size(), nf);
  const auto& joints = j["skeleton"]["joints"];
  ASSERT_EQ(joints.size(), sy.skeleton.joint_count());
  EXPECT_EQ(joints[0]["parent"], -1);
  for (std::size_t k = 1; k < joints.size(); ++k)
    EXPECT_EQ(joints[k]["parent"], sy.skeleton.joints()[k].parent->value);
  std::size_t scapula = 0, marker = 0;
  for (const auto& s : j["skeleton"]["sites"]) {
    scapula += s["kind"] == "scapula";
    marker += s["kind"] == "marker";
  }
  EXPECT_EQ(scapula, o.scapula.size());
  EXPECT_EQ(marker, testing::SyntheticSolve::kMarkers.size());
  EXPECT_EQ(j["root"]["translation"].size(), 3 * nf);
  EXPECT_EQ(j["root"]["rotation"].size(), 4 * nf);
  const auto& moving = j["rotations"]["joints"];
  EXPECT_EQ(j["rotations"]["values"].size(), 4 * nf * moving.size());
  EXPECT_EQ(j["markers"]["names"].size(), testing::SyntheticSolve::kMarkers.size());
  EXPECT_EQ(j["markers"]["positions"].size(), 3 * nf * testing::SyntheticSolve::kMarkers.size());
  EXPECT_EQ(j["errors"]["rms_mm"].size(), nf);
  EXPECT_EQ(j["iterations"].size(), nf);
  ASSERT_FALSE(j["angles"]["labels"].empty());
  EXPECT_EQ(j["angles"]["degrees"][0].size(), nf);
  // Values are those of the solve: frame 5's r_hand measured position and error.
  const std::size_t nm = testing::SyntheticSolve::kMarkers.size();
  const std::size_t hand = 10;  // r_hand is the 11th marker of the plan
  ASSERT_EQ(j["markers"]["names"][hand], "r_hand");
  EXPECT_NEAR(j["markers"]["positions"][(5 * nm + hand) * 3 + 1].get<double>(), m.marker(5, hand).y(), 1e-6);
  EXPECT_NEAR(j["errors"]["per_marker_mm"][5 * nm + hand].get<double>(),
              sy.solution.marker_error_m[5 * sy.solution.marker_count + hand] * 1000.0, 1e-3);
  // The root rotation is a unit quaternion in every frame.
  for (std::size_t f = 0; f < nf; ++f) {
    double n2 = 0.0;
    for (int c = 0; c < 4; ++c) n2 += std::pow(j["root"]["rotation"][4 * f + static_cast<std::size_t>(c)].get<double>(), 2);
    EXPECT_NEAR(n2, 1.0, 1e-5);
  }
}

}  // namespace
}  // namespace rameno::report
