// Runs the built `rameno` binary with the Jacobian solvers (docs/SOLVERS.md) on the bundled
// synthetic abduction trial: --solver and --rhythm are checked, recorded in summary.json's
// settings, and the rhythm task brings the scapula nearer the simulation's truth.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "rameno/pipeline/solve.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kTrials = std::string(RAMENO_DATA_DIR) + "/trials/synthetic/";

int cli(const fs::path& dir, const std::string& args) {
  const std::string o = (dir / "stdout").string(), e = (dir / "stderr").string();
  const int status = std::system((std::string(RAMENO_CLI) + " " + args + " >" + o + " 2>" + e).c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

nlohmann::json summary(const fs::path& out) {
  std::ifstream in(out / "summary.json");
  return nlohmann::json::parse(in);
}

struct Tmp {
  fs::path dir;
  Tmp() {
    dir = fs::temp_directory_path() / ("rameno-solver-" + std::to_string(::getpid()) + "-" +
                                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Tmp() { fs::remove_all(dir); }
};

std::string abd(const std::string& extra, const fs::path& out) {
  return kTrials + "ABD.tsv --model " + kTrials + "ABD.subject.x3d --quiet " + extra + " -o " + out.string();
}

TEST(SolveSolver, DlsAndJtAreRecordedInTheSettings) {
  Tmp t;
  ASSERT_EQ(cli(t.dir, "solve " + abd("--solver dls --frames 1:1400:100 --stiffness model1 --limits on", t.dir / "dls")), 0);
  const auto d = summary(t.dir / "dls");
  EXPECT_EQ(d["settings"]["solver"], "dls");
  EXPECT_EQ(d["settings"]["dls"]["method"], "damped-least-squares");
  EXPECT_NEAR(d["settings"]["dls"]["max_step_deg"].get<double>(), 5.7295779513, 1e-9);
  EXPECT_EQ(d["settings"]["rhythm_weight"], 0.2);  // --solver dls without --rhythm: the README's DLS weight
  EXPECT_EQ(d["frames"], 14);
  ASSERT_EQ(cli(t.dir, "solve " + abd("--solver jt --convergence tolerance --frames 1:1400:100", t.dir / "jt")), 0);
  const auto j = summary(t.dir / "jt");
  EXPECT_EQ(j["settings"]["solver"], "jt");
  EXPECT_EQ(j["settings"]["dls"]["method"], "transpose");
  EXPECT_EQ(j["converged"], 14);
  ASSERT_EQ(cli(t.dir, "solve " + abd("--solver ccd --frames 1:1400:100", t.dir / "ccd")), 0);
  const auto c = summary(t.dir / "ccd");
  EXPECT_EQ(c["settings"]["solver"], "ccd");
  EXPECT_EQ(c["settings"]["rhythm_weight"], 0.0);  // CCD has no place for the rhythm
  EXPECT_FALSE(c["settings"].contains("dls"));
  ASSERT_EQ(cli(t.dir, "solve " + abd("--frames 1:1400:100", t.dir / "default")), 0);
  const auto l = summary(t.dir / "default");
  EXPECT_EQ(l["settings"]["solver"], "lm");
  EXPECT_EQ(l["settings"]["protocol"], "recommended");
  ASSERT_EQ(cli(t.dir, "solve " + abd("--protocol thesis --frames 1:1400:100", t.dir / "thesis")), 0);
  const auto th = summary(t.dir / "thesis");
  EXPECT_EQ(th["settings"]["protocol"], "thesis");
  EXPECT_EQ(th["settings"]["solver"], "ccd");
  EXPECT_EQ(th["settings"]["start"], "rest");
  EXPECT_EQ(th["settings"]["fill"]["method"], "none");
  EXPECT_FALSE(th["settings"].contains("outliers"));
  // An option given explicitly wins over the protocol's.
  ASSERT_EQ(cli(t.dir, "solve " + abd("--protocol thesis --solver dls --start previous --frames 1:1400:100", t.dir / "mix")), 0);
  const auto mx = summary(t.dir / "mix");
  EXPECT_EQ(mx["settings"]["solver"], "dls");
  EXPECT_EQ(mx["settings"]["start"], "previous");
  EXPECT_EQ(mx["settings"]["rhythm_weight"], 0.0);  // the thesis had no rhythm
}

// `rameno solve TRIAL` and a default-constructed pipeline::SolveJob (what the Python binding and
// batch runs start from) are the same recommended protocol: every setting in summary.json agrees
// but the paths.
TEST(SolveSolver, TheCliDefaultsAreTheLibrarysDefaultJob) {
  Tmp t;
  ASSERT_EQ(cli(t.dir, "solve " + kTrials + "ABD.tsv --model " + kTrials + "ABD.subject.x3d --markers " +
                           std::string(RAMENO_DATA_DIR) + "/markersets/thesis.json --frames 1:1400:50 --quiet -o " +
                           (t.dir / "cli").string()),
            0);
  rameno::pipeline::SolveJob job;
  job.trial_path = kTrials + "ABD.tsv";
  job.model_path = kTrials + "ABD.subject.x3d";
  job.set_path = std::string(RAMENO_DATA_DIR) + "/markersets/thesis.json";
  job.solve.frames = rameno::ik::FrameSelection::parse("1:1400:50");
  job.frames_text = "1:1400:50";
  job.exports.formats = {rameno::report::ExportFormat::csv};
  job.outdir = (t.dir / "lib").string();
  std::vector<rameno::Warning> w;
  ASSERT_TRUE(rameno::pipeline::run_solve(job, w).ok());
  auto a = summary(t.dir / "cli")["settings"], b = summary(t.dir / "lib")["settings"];
  for (auto* j : {&a, &b}) {
    ASSERT_TRUE(j->contains("model") && j->contains("markers"));
    j->erase("model");
    j->erase("markers");
  }
  EXPECT_EQ(a, b) << a.dump(1) << "\n" << b.dump(1);
  EXPECT_EQ(a["solver"], "lm");
  EXPECT_EQ(a["placement"], "rigid");
}

TEST(SolveSolver, BadSolverOptionsAreUsageErrors) {
  Tmp t;
  EXPECT_EQ(cli(t.dir, "solve " + abd("--solver newton", t.dir / "a")), 2);
  EXPECT_EQ(cli(t.dir, "solve " + abd("--solver ccd --rhythm 0.5", t.dir / "b")), 2);
  EXPECT_EQ(cli(t.dir, "solve " + abd("--solver dls --rhythm -1", t.dir / "c")), 2);
  EXPECT_EQ(cli(t.dir, "solve " + abd("--solver dls --rhythm 0.5 --rhythm-model nobody", t.dir / "d")), 2);
  EXPECT_EQ(cli(t.dir, "solve " + abd("--solver dls --max-step 0", t.dir / "e")), 2);
}

// --convergence: optimality by default, recorded in the settings; the thesis's tolerance test with
// a tolerance below the trial's noise (1 mm markers, skin artefact) fails nearly every frame, where
// optimality stops each at its optimum; residuals.csv names each chain's and each frame's criterion.
TEST(SolveSolver, ConvergenceIsOptimalityUnlessTheThesisToleranceTestIsAsked) {
  Tmp t;
  const std::string common = "--solver dls --rhythm 0 --fill none --no-clean --tolerance 0.0001 --frames 1:1400:50 ";
  ASSERT_EQ(cli(t.dir, "solve " + abd(common, t.dir / "opt")), 0);
  ASSERT_EQ(cli(t.dir, "solve " + abd(common + "--convergence tolerance", t.dir / "tol")), 0);
  const auto o = summary(t.dir / "opt"), l = summary(t.dir / "tol");
  EXPECT_EQ(o["settings"]["convergence"], "optimality");
  EXPECT_EQ(l["settings"]["convergence"], "tolerance");
  EXPECT_EQ(o["settings"]["optimality"]["cost_tolerance"], 1e-10);
  EXPECT_EQ(o["frames"], 28);
  EXPECT_GE(o["converged"].get<int>(), 27);
  EXPECT_LE(l["converged"].get<int>(), 1);
  EXPECT_EQ(l["convergence"]["criterion"]["gradient"].get<int>() + l["convergence"]["criterion"]["step"].get<int>() +
                l["convergence"]["criterion"]["cost"].get<int>(),
            0);
  EXPECT_EQ(o["convergence"]["criterion"]["tolerance"], 0);
  // DLS under the tolerance test stops where its error stops changing (stalled): the same optimum,
  // only judged a failure.
  EXPECT_NEAR(o["marker_error_m"]["rms"].get<double>(), l["marker_error_m"]["rms"].get<double>(),
              0.01 * l["marker_error_m"]["rms"].get<double>());
  EXPECT_GT(l["convergence"]["criterion"]["stalled"].get<int>(), 20);
  std::ifstream in(t.dir / "opt" / "residuals.csv");
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  EXPECT_NE(header.find(",r_shoulder.iterations,r_shoulder.converged,r_shoulder.criterion,"), std::string::npos) << header;
  EXPECT_EQ(header.substr(header.size() - std::string(",iterations,converged,criterion").size()), ",iterations,converged,criterion");
  const std::string last = row.substr(row.rfind(',') + 1);
  EXPECT_TRUE(last == "gradient" || last == "step" || last == "cost") << row;
  EXPECT_EQ(cli(t.dir, "solve " + abd("--convergence thesis", t.dir / "bad")), 2);
  EXPECT_FALSE(fs::exists(t.dir / "bad"));
}

// The trial was simulated with the combined rhythm (its truth file says where the scapula was):
// the task that follows the same regression must bring the solved scapula nearer to it.
TEST(SolveSolver, RhythmTaskBringsTheScapulaNearerTheTruth) {
  Tmp t;
  const std::string common = "--solver dls --convergence tolerance --start previous --frames 500:900";
  ASSERT_EQ(cli(t.dir, "solve " + abd(common, t.dir / "plain")), 0);
  ASSERT_EQ(cli(t.dir, "solve " + abd(common + " --rhythm 0.5", t.dir / "rhythm")), 0);
  const auto p = summary(t.dir / "plain"), r = summary(t.dir / "rhythm");
  ASSERT_TRUE(r.contains("truth"));
  EXPECT_EQ(r["settings"]["rhythm_weight"], 0.5);
  EXPECT_EQ(r["settings"]["rhythm_model"], "combined");
  EXPECT_EQ(r["converged"], r["frames"]);
  EXPECT_LE(r["marker_error_m"]["max"].get<double>(), 0.02 + 1e-9);
  EXPECT_LT(r["truth"]["scapula_orientation_rms_deg"].get<double>(), p["truth"]["scapula_orientation_rms_deg"].get<double>());
}

// The whole-body solver (ik/whole_body.hpp) with the README's shoulder chain: every frame reaches
// its optimum, the settings are recorded, and against the chain-by-chain DLS solve of the same
// frames the marker error (what it minimises) and the GH angle's error against the truth fall.
TEST(SolveSolver, WholeBodyLeastSquaresReachesALowerMarkerErrorAndNearerGh) {
  Tmp t;
  const std::string common = "--markers thesis --chains " + std::string(RAMENO_DATA_DIR) +
                             "/chains/sc-ac-gh.json --start previous --frames 1:1400:4 ";
  ASSERT_EQ(cli(t.dir, "solve " + abd(common + "--solver dls --rhythm 0.2", t.dir / "dls")), 0);
  ASSERT_EQ(cli(t.dir, "solve " + abd(common + "--solver lm --rhythm 1 --loss cauchy", t.dir / "lm")), 0);
  const auto d = summary(t.dir / "dls"), l = summary(t.dir / "lm");
  EXPECT_EQ(l["settings"]["solver"], "lm");
  EXPECT_EQ(l["settings"]["lm"]["loss"], "cauchy");
  EXPECT_NEAR(l["settings"]["rhythm_weight_m_per_rad"].get<double>(), 0.05, 1e-12);
  EXPECT_EQ(l["converged"], l["frames"]);
  EXPECT_LT(l["marker_error_m"]["rms"].get<double>(), d["marker_error_m"]["rms"].get<double>());
  EXPECT_LT(l["truth"]["gh_angle_rms_deg"].get<double>(), d["truth"]["gh_angle_rms_deg"].get<double>());
  EXPECT_EQ(cli(t.dir, "solve " + abd("--solver lm --loss l1", t.dir / "bad")), 2);
  EXPECT_EQ(cli(t.dir, "solve " + abd("--solver lm --loss-scale 0", t.dir / "bad2")), 2);
  EXPECT_FALSE(fs::exists(t.dir / "bad"));
}

}  // namespace
