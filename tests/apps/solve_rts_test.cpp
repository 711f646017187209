// `rameno solve --rts` (ik/smoothing.hpp, docs/SOLVERS.md "Temporal smoothing (RTS)") run as a
// user would on a simulated subject with 1 mm of marker noise and no soft-tissue artefact, its own
// model: the humerothoracic orientation comes within half a degree of the truth, which no single
// frame's markers can give (three markers ~6 cm apart with 1 mm of noise: about a degree); the
// settings say what was smoothed; convergence stays the solver's.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"

namespace fs = std::filesystem;
using rameno::clitest::cli;
using rameno::clitest::slurp;
using rameno::clitest::TempDir;

namespace {

nlohmann::json summary_of(const fs::path& out) {
  std::ifstream in(out / "summary.json");
  return nlohmann::json::parse(in);
}

// One simulated abduction (seed 7, the subject docs/SOLVERS.md measures), shared by the tests.
struct Simulated {
  TempDir tmp{"solve-rts"};
  fs::path trial = tmp.path / "ABD.tsv";
  Simulated() {
    const auto r = cli(tmp.path, "simulate ABD --seed 7 --sta 0 --quiet -o " + trial.string());
    EXPECT_EQ(r.code, 0) << r.err;
  }
  [[nodiscard]] std::string solve(const std::string& extra, const fs::path& out) const {
    return "solve " + trial.string() + " --model " + (tmp.path / "ABD.subject.x3d").string() +
           " --markers thesis --chains " + std::string(RAMENO_DATA_DIR) +
           "/chains/sc-ac-gh.json --start previous --solver lm --rhythm 1 --quiet " + extra + " -o " + out.string();
  }
};

const Simulated& simulated() {
  static const Simulated s;
  return s;
}

// The defaults, as a user runs them (`rameno solve TRIAL --model SUBJECT -o OUT`), on the held-out
// subject: every frame converged, humerothoracic within 1.5° RMS of the truth; with --rts within
// 0.5°. Three markers ~6 cm apart with 1 mm of noise give about a degree a frame: the frame's
// optimum reaches that limit, time goes below it.
TEST(SolveRts, TheDefaultsConvergeEveryFrameNearTheTruthAndTheSmootherGoesBelowTheNoise) {
  const Simulated& s = simulated();
  const fs::path plain = s.tmp.path / "defaults", rts = s.tmp.path / "defaults-rts";
  const std::string base = "solve " + s.trial.string() + " --model " + (s.tmp.path / "ABD.subject.x3d").string() + " --quiet ";
  auto r = cli(s.tmp.path, base + "-o " + plain.string());
  ASSERT_EQ(r.code, 0) << r.err;
  r = cli(s.tmp.path, base + "--rts -o " + rts.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto p = summary_of(plain), q = summary_of(rts);
  EXPECT_EQ(p["settings"]["solver"], "lm");
  EXPECT_EQ(p["frames"], 1400);
  EXPECT_EQ(p["convergence"]["converged"], 1400);
  EXPECT_EQ(p["failed"], 0);
  const double ht = p["truth"]["humerothoracic_rms_deg"], ht_rts = q["truth"]["humerothoracic_rms_deg"];
  std::cout << "defaults: humerothoracic " << ht << " deg RMS, with --rts " << ht_rts << " deg\n";
  EXPECT_LE(ht, 1.5);
  EXPECT_GT(ht, 0.8);  // the per-frame limit of the noise: not reached by chance
  EXPECT_LE(ht_rts, 0.5);
  EXPECT_EQ(q["convergence"]["converged"], 1400);
}

TEST(SolveRts, TheHumerothoracicOrientationComesWithinHalfADegree) {
  const Simulated& s = simulated();
  const fs::path plain = s.tmp.path / "plain", rts = s.tmp.path / "rts";
  auto r = cli(s.tmp.path, s.solve("", plain));
  ASSERT_EQ(r.code, 0) << r.err;
  r = cli(s.tmp.path, s.solve("--rts", rts));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("smoothing: RTS of"), std::string::npos) << r.out;
  const auto p = summary_of(plain), q = summary_of(rts);
  ASSERT_TRUE(p.contains("truth") && q.contains("truth"));
  const double ht_plain = p["truth"]["humerothoracic_rms_deg"], ht_rts = q["truth"]["humerothoracic_rms_deg"];
  // Each frame alone: the noise shows, about a degree.
  EXPECT_GT(ht_plain, 0.8);
  EXPECT_LE(ht_rts, 0.5);
  EXPECT_LT(ht_rts, 0.5 * ht_plain);
  EXPECT_LT(q["truth"]["gh_angle_rms_deg"].get<double>(), p["truth"]["gh_angle_rms_deg"].get<double>());
  // The root placement is smoothed too: the scapula's landmarks, placed through it, come nearer.
  EXPECT_LT(q["truth"]["ts_error_mm"].get<double>(), p["truth"]["ts_error_mm"].get<double>());
  EXPECT_LT(q["truth"]["root_position_rms_mm"].get<double>(), p["truth"]["root_position_rms_mm"].get<double>());
  // Convergence is the solver's; the marker errors are the smoothed motion's.
  EXPECT_DOUBLE_EQ(q["convergence"]["marker_rms_m"].get<double>(), p["convergence"]["marker_rms_m"].get<double>());
  EXPECT_DOUBLE_EQ(p["convergence"]["marker_rms_m"].get<double>(), p["marker_error_m"]["rms"].get<double>());
  EXPECT_NE(q["marker_error_m"]["rms"].get<double>(), p["marker_error_m"]["rms"].get<double>());
  EXPECT_EQ(q["converged"], p["converged"]);
  EXPECT_NE(slurp(rts / "angles.csv"), slurp(plain / "angles.csv"));
  EXPECT_NE(slurp(rts / "residuals.csv"), slurp(plain / "residuals.csv"));
  // What was done, in the settings; nothing without --rts.
  EXPECT_FALSE(p["settings"].contains("smoothing"));
  const auto& sm = q["settings"]["smoothing"];
  EXPECT_EQ(sm["method"], "rts");
  EXPECT_EQ(sm["model"], "auto");
  EXPECT_EQ(sm["noise"], "maximum-likelihood");
  EXPECT_EQ(sm["root"], true);
  EXPECT_NEAR(sm["sample_interval_s"].get<double>(), 0.005, 1e-12);
  EXPECT_EQ(sm["series"]["r_shoulder"]["kind"], "rotation");
  EXPECT_EQ(sm["series"]["r_shoulder"]["components"].size(), 4u);
  EXPECT_EQ(sm["series"]["r_shoulder"]["measured_frames"], 1400);
  // 1 mm on the humerus's markers: a degree or so per frame, estimated from the trial.
  EXPECT_GT(sm["series"]["r_shoulder"]["noise_sd_deg"].get<double>(), 0.3);
  EXPECT_LT(sm["series"]["r_shoulder"]["noise_sd_deg"].get<double>(), 3.0);
  EXPECT_LT(sm["series"]["r_shoulder"]["smoothed_sd_deg"].get<double>(),
            sm["series"]["r_shoulder"]["noise_sd_deg"].get<double>());
  EXPECT_EQ(sm["dofs"]["r_shoulder.x"]["series"], "r_shoulder");
  EXPECT_EQ(sm["series"]["root.position"]["kind"], "position");
}

TEST(SolveRts, TheModelOptionIsCheckedAndRecorded) {
  const Simulated& s = simulated();
  auto r = cli(s.tmp.path, s.solve("--rts --rts-model cv --frames 1:400", s.tmp.path / "cv"));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = summary_of(s.tmp.path / "cv");
  EXPECT_EQ(j["settings"]["smoothing"]["model"], "cv");
  for (const auto& c : j["settings"]["smoothing"]["series"]["r_shoulder"]["components"]) EXPECT_EQ(c["model"], "cv");
  EXPECT_EQ(cli(s.tmp.path, s.solve("--rts --rts-model kalman", s.tmp.path / "bad")).code, 2);
  EXPECT_EQ(cli(s.tmp.path, s.solve("--rts-model ca", s.tmp.path / "bad2")).code, 2);
  EXPECT_FALSE(fs::exists(s.tmp.path / "bad"));
  const auto help = cli(s.tmp.path, "solve --help");
  EXPECT_NE(help.out.find("--rts"), std::string::npos);
  EXPECT_NE(help.out.find("Unlike --smooth"), std::string::npos);
}

}  // namespace
