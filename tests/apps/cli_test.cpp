// Runs the built `rameno` binary as a user would: exit codes, messages, files written.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "rameno/anatomy/defaults.hpp"
#include "rameno/io/hanim.hpp"
#include "rameno/io/qualisys_tsv.hpp"
#include "rameno/model/pose.hpp"
#include "cli_support.hpp"

namespace fs = std::filesystem;
using rameno::clitest::slurp;

namespace {

using CliRun = rameno::clitest::CliResult;

CliRun run(const std::string& args) {
  const fs::path dir = fs::temp_directory_path() / ("rameno-cli-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return rameno::clitest::cli(dir, args);
}

const std::string kModel = std::string(RAMENO_DATA_DIR) + "/models/rameno-humanoid.x3d";

// A trial of the thesis's marker set made by forward kinematics of the default humanoid: the
// subject turns and walks while abducting the right arm. Written as a Qualisys TSV (+Z up, mm).
fs::path synthetic_trial(const fs::path& dir, std::size_t frames = 40) {
  using namespace rameno;
  const model::Skeleton s = io::read_hanim(kModel).value();
  const anatomy::DofModel dm = anatomy::default_dof_model(s);
  const auto t = clitest::fk_trial(s, dm, clitest::kThesisRightArm, frames, 200,
                                   [&](double u, std::vector<double>& q, Eigen::Vector3d& root, Eigen::Quaterniond& turn) {
                                     clitest::dof_angle(s, dm, q, "r_shoulder", "z") = -1.5 * std::sin(std::numbers::pi * u);
                                     clitest::dof_angle(s, dm, q, "r_elbow", "x") = 0.4 * u;
                                     clitest::dof_angle(s, dm, q, "vt6", "x") = 0.05 * u;
                                     root = Eigen::Vector3d(0.3 * u, 0.0, 0.5 - u);
                                     turn = Eigen::AngleAxisd(0.6 * u, Eigen::Vector3d::UnitY());
                                   });
  const fs::path p = dir / "walk.tsv";
  EXPECT_TRUE(io::write_qualisys_tsv(p.string(), t).ok());
  return p;
}

class Cli : public ::testing::Test {
 protected:
  fs::path dir;
  void SetUp() override {
    dir = fs::temp_directory_path() / ("rameno-cli-test-" + std::to_string(::getpid()) + "-" +
                                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
};

TEST_F(Cli, HelpAndVersion) {
  const CliRun h = run("--help");
  EXPECT_EQ(h.code, 0);
  EXPECT_NE(h.out.find("solve"), std::string::npos);
  EXPECT_NE(h.out.find("info"), std::string::npos);
  const CliRun v = run("--version");
  EXPECT_EQ(v.code, 0);
  EXPECT_NE(v.out.find("rameno "), std::string::npos);
}

TEST_F(Cli, BadUsageExitsWithTwo) {
  EXPECT_EQ(run("").code, 2);
  EXPECT_EQ(run("info").code, 2);
  EXPECT_EQ(run("frobnicate").code, 2);
  const fs::path t = synthetic_trial(dir, 5);
  const CliRun r = run("solve " + t.string() + " --frames 10:5 -o " + (dir / "o").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--frames"), std::string::npos);
}

TEST_F(Cli, FileErrorsExitWithOneAndNameTheFile) {
  const CliRun r = run("info " + (dir / "missing.tsv").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("missing.tsv"), std::string::npos);
  std::ofstream(dir / "broken.tsv") << "NO_OF_FRAMES\t2\nMARKER_NAMES\ta\n1\t2\tx\n";
  const CliRun b = run("info " + (dir / "broken.tsv").string());
  EXPECT_EQ(b.code, 1);
  EXPECT_NE(b.err.find("broken.tsv:3"), std::string::npos) << b.err;
}

TEST_F(Cli, InfoJsonForAModelAndATrial) {
  const CliRun m = run("info --json " + kModel);
  ASSERT_EQ(m.code, 0) << m.err;
  const auto jm = nlohmann::json::parse(m.out);
  EXPECT_EQ(jm["kind"], "model");
  EXPECT_EQ(jm["joints"], 94);
  EXPECT_GT(jm["sites"].get<int>(), 30);
  const fs::path t = synthetic_trial(dir, 12);
  const CliRun r = run("info --json " + t.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto jt = nlohmann::json::parse(r.out);
  EXPECT_EQ(jt["kind"], "trial");
  EXPECT_EQ(jt["frames"], 12);
  EXPECT_EQ(jt["markers"].size(), 11u);
  EXPECT_EQ(jt["rate_hz"], 200.0);
}

TEST_F(Cli, SolveWritesAnglesResidualsAndSummary) {
  const fs::path t = synthetic_trial(dir);
  const fs::path out = dir / "out";
  const CliRun r = run("solve " + t.string() + " --markers thesis --protocol thesis --frames 3:39:2 --threads 2 -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("marker error: RMS"), std::string::npos);
  const auto summary = nlohmann::json::parse(slurp(out / "summary.json"));
  EXPECT_EQ(summary["frames"], 19);  // 3, 5, …, 39
  EXPECT_EQ(summary["converged"].get<int>() + summary["failed"].get<int>(), 19);
  for (const char* k : {"iterations", "marker_error_m", "solve_seconds", "frames_per_second"})
    EXPECT_TRUE(summary.contains(k)) << k;
  EXPECT_EQ(summary["converged"], 19);
  EXPECT_LE(summary["marker_error_m"]["max"].get<double>(), 0.02 + 1e-6);
  const std::string angles = slurp(out / "angles.csv");
  const std::string header = angles.substr(0, angles.find('\n'));
  EXPECT_EQ(header.rfind("frame,time,", 0), 0u);
  EXPECT_NE(header.find("r_shoulder.z"), std::string::npos);
  EXPECT_NE(angles.find("\n3,0.010000,"), std::string::npos);  // the file's own frame numbers, 1-based
  const std::string res = slurp(out / "residuals.csv");
  EXPECT_NE(res.find("r_elbow_lat_mm"), std::string::npos);
  // The outputs were renamed into place: no temporary file is left in the folder.
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  for (const char* f : {"angles.csv", "residuals.csv", "summary.json"}) EXPECT_TRUE(fs::exists(out / f)) << f;
}

TEST_F(Cli, SolveRefusesToWriteOverItsInput) {
  const fs::path t = synthetic_trial(dir, 5);
  fs::copy_file(t, dir / "angles.csv");
  const CliRun r = run("solve " + (dir / "angles.csv").string() + " --markers thesis -o " + dir.string());
  EXPECT_NE(r.code, 0);
}

TEST_F(Cli, ExcludedMarkersAreReportedNotTracked) {
  const fs::path t = synthetic_trial(dir, 10);
  const fs::path out = dir / "out";
  const CliRun r = run("solve " + t.string() + " --markers thesis --exclude-markers r_hand -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto summary = nlohmann::json::parse(slurp(out / "summary.json"));
  EXPECT_TRUE(summary["markers"]["r_hand"]["excluded"].get<bool>());
  const std::string res = slurp(out / "residuals.csv");
  EXPECT_NE(res.find("r_hand_excluded_mm"), std::string::npos);
  for (const auto& c : summary["chains"]) EXPECT_NE(c["name"], "r_wrist");  // no chain ends at the hand
}

}  // namespace
