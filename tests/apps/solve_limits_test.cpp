// Runs the built `rameno` binary with the thesis's shoulder models (§8.3.8, §9.3): with model 1 and
// limits on no output angle leaves its range (the second-swing rule included), and model 2 gives
// other angles than no stiffness at all. Also `rameno convert` of joint descriptions.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "rameno/anatomy/joint_model.hpp"
#include "rameno/anatomy/shoulder.hpp"
#include "rameno/io/hanim.hpp"
#include "rameno/io/joint_description.hpp"
#include "rameno/io/qualisys_tsv.hpp"
#include "rameno/model/pose.hpp"
#include "cli_support.hpp"

namespace fs = std::filesystem;
using rameno::clitest::CliResult;
using rameno::clitest::cli;
using rameno::clitest::slurp;
using namespace rameno;

namespace {

const std::string kModel = std::string(RAMENO_DATA_DIR) + "/models/rameno-humanoid.x3d";
const std::string kJoints = std::string(RAMENO_DATA_DIR) + "/joints/";

double rad(double deg) { return deg * std::numbers::pi / 180.0; }

const model::Skeleton& humanoid() {
  static const model::Skeleton s = io::read_hanim(kModel).value();
  return s;
}

// The thesis's marker set on the default humanoid moved by forward kinematics through shoulder
// angles (anatomical frames) that go beyond the ranges of §8.2 — abduction past 90° (the
// second-swing rule), extension past −45°, AC opening past 15° — written as a Qualisys TSV.
fs::path synthetic_trial(const fs::path& dir, std::size_t frames) {
  const model::Skeleton& s = humanoid();
  const anatomy::DofModel dm = anatomy::build_joint_model(s, anatomy::thesis_shoulder(anatomy::ShoulderModel::none)).dofs;
  const auto t = clitest::fk_trial(s, dm, clitest::kThesisRightArm, frames, 100,
                                   [&](double u, std::vector<double>& q, Eigen::Vector3d& root, Eigen::Quaterniond&) {
    const double up = std::sin(std::numbers::pi * u), wave = std::sin(2 * std::numbers::pi * u);
    const auto set = [&](const char* j, const char* a, double deg) { clitest::dof_angle(s, dm, q, j, a) = rad(deg); };
    set("r_shoulder", "z", 115 * up);
    set("r_shoulder", "x", 20 + 55 * wave);
    set("r_shoulder", "y", 40 * wave);
    set("r_sternoclavicular", "z", -30 * up);
    set("r_sternoclavicular", "y", 20 * up);
    set("r_sternoclavicular", "x", -25 * up);
    set("r_acromioclavicular", "z", -20 * up);
    set("r_acromioclavicular", "y", 22 * up);
    set("r_acromioclavicular", "x", 8 * wave);
    set("r_elbow", "z", 50 * u);
    root = Eigen::Vector3d(0.1 * u, 0.0, 0.2 * u);
  });
  const fs::path p = dir / "elevation.tsv";
  EXPECT_TRUE(io::write_qualisys_tsv(p.string(), t).ok());
  return p;
}

// angles.csv: the header's DOF labels and one row of degrees per frame.
struct Angles {
  std::vector<std::string> labels;
  std::vector<std::vector<double>> rows;
};

Angles read_angles(const fs::path& p) {
  Angles a;
  std::istringstream in(slurp(p));
  std::string line;
  std::getline(in, line);
  std::istringstream h(line);
  std::string cell;
  for (int i = 0; std::getline(h, cell, ','); ++i)
    if (i >= 2 && cell != "quality") a.labels.push_back(cell);  // the last column: the frame's quality flag
  while (std::getline(in, line)) {
    std::istringstream r(line);
    std::vector<double> row;
    for (int i = 0; std::getline(r, cell, ','); ++i)
      if (i >= 2 && row.size() < a.labels.size()) row.push_back(std::stod(cell));
    if (!row.empty()) a.rows.push_back(row);
  }
  return a;
}

class SolveLimits : public ::testing::Test {
 protected:
  fs::path dir;
  void SetUp() override {
    dir = fs::temp_directory_path() / ("rameno-solve-limits-" + std::to_string(::getpid()) + "-" +
                                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
};

TEST_F(SolveLimits, Model1NeverOutputsAnAngleOutsideItsLimits) {
  const fs::path trial = synthetic_trial(dir, 30);
  const CliResult r = cli(dir, "solve " + trial.string() + " --stiffness model1 --limits on --quiet -o " + (dir / "m1").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json summary = nlohmann::json::parse(slurp(dir / "m1" / "summary.json"));
  EXPECT_EQ(summary["settings"]["stiffness"], "model1");
  EXPECT_EQ(summary["settings"]["limits"], "on");
  EXPECT_EQ(summary["settings"]["joints"], kJoints + "shoulder-model1.xml");

  // The same DOF model as the run: the shipped model 1 on the default humanoid, limits on.
  const model::Skeleton& s = humanoid();
  const anatomy::DofModel dm = anatomy::build_joint_model(s, io::read_joint_description(kJoints + "shoulder-model1.xml").value()).dofs;
  const Angles a = read_angles(dir / "m1" / "angles.csv");
  ASSERT_EQ(a.rows.size(), 30u);
  std::vector<anatomy::DofIndex> dofs;
  for (const auto& l : a.labels) {
    const auto dot = l.rfind('.');
    const auto d = dm.find(s, l.substr(0, dot), l.substr(dot + 1));
    ASSERT_TRUE(d.has_value()) << l;
    dofs.push_back(*d);
  }
  std::size_t checked = 0, at_limit = 0;
  for (const auto& row : a.rows) {
    std::vector<double> q(dm.size(), 0.0);
    for (std::size_t c = 0; c < dofs.size(); ++c) q[static_cast<std::size_t>(dofs[c].value)] = rad(row[c]);
    for (std::size_t c = 0; c < dofs.size(); ++c) {
      const anatomy::Dof& d = dm.dof(dofs[c]);
      if (!d.limited()) continue;
      const anatomy::Range rg = dm.range(dofs[c], q);  // with the second-swing shift where it applies
      const double lo = rg.lower * 180 / std::numbers::pi, hi = rg.upper * 180 / std::numbers::pi;
      EXPECT_GE(row[c], lo - 1e-3) << a.labels[c];
      EXPECT_LE(row[c], hi + 1e-3) << a.labels[c];
      ++checked;
      if (std::min(std::abs(row[c] - lo), std::abs(row[c] - hi)) < 1e-3) ++at_limit;
    }
  }
  // Every shoulder DOF of the chains was checked in every frame, and the limits did bite.
  EXPECT_GE(checked, 9u * 30u);
  EXPECT_GT(at_limit, 0u);
}

TEST_F(SolveLimits, Model2GivesOtherAnglesThanNoStiffness) {
  const fs::path trial = synthetic_trial(dir, 20);
  // CCD: stiffness changes the path of its steps, so the posture it stops at (the whole-body
  // solve's optimum of a determined problem does not depend on the path).
  const CliResult m2 = cli(dir, "solve " + trial.string() + " --solver ccd --stiffness model2 --quiet -o " + (dir / "m2").string());
  ASSERT_EQ(m2.code, 0) << m2.err;
  const CliResult none = cli(dir, "solve " + trial.string() + " --solver ccd --stiffness none --quiet -o " + (dir / "none").string());
  ASSERT_EQ(none.code, 0) << none.err;
  EXPECT_EQ(nlohmann::json::parse(slurp(dir / "m2" / "summary.json"))["settings"]["limits"], "off");
  EXPECT_EQ(nlohmann::json::parse(slurp(dir / "none" / "summary.json"))["settings"]["joints"], "builtin:none");
  const Angles a = read_angles(dir / "m2" / "angles.csv"), b = read_angles(dir / "none" / "angles.csv");
  ASSERT_EQ(a.labels, b.labels);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  // The damped SC x, AC z and GH DOFs take other paths to the targets.
  double largest = 0.0;
  for (std::size_t f = 0; f < a.rows.size(); ++f)
    for (std::size_t c = 0; c < a.labels.size(); ++c)
      if (a.labels[c].find("r_sternoclavicular") == 0 || a.labels[c].find("r_acromioclavicular") == 0)
        largest = std::max(largest, std::abs(a.rows[f][c] - b.rows[f][c]));
  EXPECT_GT(largest, 1.0) << "degrees";
  // The shoulder's columns are the anatomical DOFs of SPEC §7.
  for (const char* l : {"r_sternoclavicular.x", "r_sternoclavicular.y", "r_sternoclavicular.z", "r_acromioclavicular.x",
                        "r_acromioclavicular.y", "r_acromioclavicular.z", "r_shoulder.x", "r_shoulder.y", "r_shoulder.z"})
    EXPECT_NE(std::find(a.labels.begin(), a.labels.end(), l), a.labels.end()) << l;
}

TEST_F(SolveLimits, BadChoicesAreReported) {
  const fs::path trial = synthetic_trial(dir, 3);
  const CliResult bad = cli(dir, "solve " + trial.string() + " --limits sometimes -o " + (dir / "o").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--limits"), std::string::npos);
  const CliResult missing = cli(dir, "solve " + trial.string() + " --stiffness " + (dir / "nope.xml").string() + " -o " + (dir / "o").string());
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.err.find("nope.xml"), std::string::npos);
  // A description naming a Site the model lacks fails with the file and line.
  std::ofstream(dir / "broken.xml") << "<?xml version=\"1.0\"?>\n<rameno-joints version=\"1\">\n"
                                       "  <joint name=\"r_elbow\">\n    <frame>\n"
                                       "      <axis name=\"x\"><vector><from joint=\"r_elbow\"/><to site=\"r_nowhere\"/></vector></axis>\n"
                                       "      <axis name=\"y\"><direction>0 1 0</direction></axis>\n    </frame>\n  </joint>\n"
                                       "</rameno-joints>\n";
  const CliResult broken = cli(dir, "solve " + trial.string() + " --stiffness " + (dir / "broken.xml").string() + " -o " + (dir / "o").string());
  EXPECT_EQ(broken.code, 1);
  EXPECT_NE(broken.err.find("broken.xml:3: joint r_elbow"), std::string::npos) << broken.err;
  EXPECT_NE(broken.err.find("r_nowhere"), std::string::npos) << broken.err;
}

TEST_F(SolveLimits, ConvertJointsBothWays) {
  const std::string legacy = (dir / "m1.txt").string(), xml = (dir / "m1.xml").string();
  const CliResult a = cli(dir, "convert builtin:model1 " + legacy + " --model default");
  ASSERT_EQ(a.code, 0) << a.err;
  EXPECT_NE(slurp(legacy).find("<joint_coords>"), std::string::npos);
  const CliResult b = cli(dir, "convert " + legacy + " " + xml);
  ASSERT_EQ(b.code, 0) << b.err;
  const auto back = io::read_joint_description(xml);
  ASSERT_TRUE(back.ok()) << back.error().to_string();
  EXPECT_EQ(back->joints, anatomy::thesis_shoulder(anatomy::ShoulderModel::model1).expanded());
  // The shipped legacy example converts to the shipped XML model.
  const CliResult c = cli(dir, "convert " + kJoints + "shoulder-model1-legacy.txt " + xml);
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_EQ(io::read_joint_description(xml)->joints, io::read_joint_description(kJoints + "shoulder-model1.xml")->expanded());
  EXPECT_EQ(cli(dir, "convert " + xml + " " + xml).code, 1) << "never writes over its input";
  EXPECT_EQ(cli(dir, "convert builtin:model9 " + xml).code, 2);
}

}  // namespace
