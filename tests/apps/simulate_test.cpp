// `rameno simulate` run as a user would, the bundled synthetic trials it regenerates, and the
// ground-truth experiment of SPEC §14: solving a simulated ABD with the humerus's three end
// effectors recovers the humerothoracic orientation that the markers determine, and reports (does
// not assert) how the motion splits between SC, AC and GH, which they do not determine.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "rameno/anatomy/joint_model.hpp"
#include "rameno/anatomy/shoulder.hpp"
#include "rameno/eval/truth_errors.hpp"
#include "rameno/ik/trial_solver.hpp"
#include "rameno/io/hanim.hpp"
#include "rameno/io/qualisys_tsv.hpp"
#include "rameno/io/truth.hpp"
#include "rameno/math/angle.hpp"
#include "rameno/sim/simulate.hpp"
#include "rameno/sim/subject.hpp"
#include "cli_support.hpp"

namespace fs = std::filesystem;
using rameno::clitest::TempDir;
using rameno::clitest::run;
using rameno::clitest::slurp;

namespace {

const fs::path kBundled = fs::path(RAMENO_DATA_DIR) / "trials" / "synthetic";

TEST(SimulateCli, RegeneratesTheBundledTrialByteForByte) {
  // `make trials` runs exactly this for each of ABD, FLX, EX, IN.
  TempDir tmp("simulate-bytes");
  std::string out;
  ASSERT_EQ(run("simulate ABD -o " + (tmp.path / "ABD.tsv").string() + " --quiet", &out), 0) << out;
  for (const char* ext : {".tsv", ".truth.csv", ".subject.x3d"}) {
    const std::string bundled = slurp(kBundled / (std::string("ABD") + ext));
    ASSERT_FALSE(bundled.empty()) << "missing " << (kBundled / (std::string("ABD") + ext)) << ": run make trials";
    EXPECT_TRUE(slurp(tmp.path / (std::string("ABD") + ext)) == bundled)
        << "ABD" << ext << " differs from the bundled file: the simulator changed; run `make trials` and commit the data";
  }
}

TEST(SimulateCli, TheSubjectDependsOnHeightAndSeedOnly) {
  // The four bundled trials share one subject.
  const std::string abd = slurp(kBundled / "ABD.subject.x3d");
  for (const char* m : {"FLX", "EX", "IN"}) EXPECT_TRUE(slurp(kBundled / (std::string(m) + ".subject.x3d")) == abd) << m;
  TempDir tmp("simulate-subject");
  ASSERT_EQ(run("simulate FLX --seed 2 --frames 20 -o " + (tmp.path / "a.tsv").string() + " --quiet"), 0);
  ASSERT_EQ(run("simulate IN --seed 2 --frames 30 --noise-mm 3 -o " + (tmp.path / "b.tsv").string() + " --quiet"), 0);
  ASSERT_EQ(run("simulate IN --seed 2 --height 1.6 --frames 30 -o " + (tmp.path / "c.tsv").string() + " --quiet"), 0);
  EXPECT_TRUE(slurp(tmp.path / "a.subject.x3d") == slurp(tmp.path / "b.subject.x3d"));
  EXPECT_FALSE(slurp(tmp.path / "a.subject.x3d") == abd);  // seed 1 vs 2
  EXPECT_FALSE(slurp(tmp.path / "c.subject.x3d") == slurp(tmp.path / "b.subject.x3d"));
  // And it is a model rameno reads, of the requested stature.
  auto s = rameno::io::read_hanim((tmp.path / "c.subject.x3d").string());
  ASSERT_TRUE(s.ok()) << s.error().to_string();
  EXPECT_NEAR(rameno::sim::skeleton_stature(*s), 1.6, 1e-12);
}

TEST(SimulateCli, OutputsAreReadableAndUsageErrorsAreCaught) {
  TempDir tmp("simulate-cli");
  const std::string tsv = (tmp.path / "sub" / "EX.tsv").string();
  std::string out;
  ASSERT_EQ(run("simulate EX --frames 100 --gaps 3 -o " + tsv, &out), 0) << out;
  EXPECT_NE(out.find("wrote"), std::string::npos);
  auto trial = rameno::io::read_qualisys_tsv(tsv);
  ASSERT_TRUE(trial.ok()) << trial.error().to_string();
  EXPECT_EQ(trial->frame_count(), 100u);
  EXPECT_EQ(trial->marker_names, rameno::sim::thesis_arm_markers());
  EXPECT_EQ(trial->metadata.at("NO_OF_CAMERAS"), "6");
  auto truth = rameno::io::read_truth_csv(rameno::io::truth_path_for(tsv));
  ASSERT_TRUE(truth.ok()) << truth.error().to_string();
  EXPECT_EQ(truth->metadata.at("motion"), "EX");
  EXPECT_EQ(truth->frame_count(), 100u);
  EXPECT_EQ(run("info " + tsv, &out), 0) << out;

  EXPECT_EQ(run("simulate WAVE -o " + tsv, &out), 2) << out;
  EXPECT_NE(out.find("unknown motion"), std::string::npos);
  EXPECT_EQ(run("simulate ABD -o " + (tmp.path / "x.trc").string(), &out), 2) << out;
  EXPECT_EQ(run("simulate ABD --rhythm inman -o " + tsv, &out), 2) << out;
  EXPECT_EQ(run("simulate curves:" + (tmp.path / "missing.csv").string() + " -o " + tsv, &out), 1) << out;
}

TEST(SimulateCli, PlaysAngleCurvesFromAFile) {
  TempDir tmp("simulate-curves");
  const fs::path csv = tmp.path / "reach.csv";
  std::ofstream(csv) << "time_s,plane_of_elevation_deg,elevation_deg,elbow_flexion_deg\n0,90,0,10\n0.5,90,80,60\n1,90,0,10\n";
  const std::string tsv = (tmp.path / "reach.tsv").string();
  std::string out;
  ASSERT_EQ(run("simulate curves:" + csv.string() + " --frames 201 --noise-mm 0 --sta 0 -o " + tsv + " --quiet", &out), 0)
      << out;
  auto truth = rameno::io::read_truth_csv(rameno::io::truth_path_for(tsv));
  ASSERT_TRUE(truth.ok()) << truth.error().to_string();
  EXPECT_EQ(truth->metadata.at("motion"), "reach.csv");
  // At 0.5 s (frame 101) the arm is 80° from its rest direction, in flexion.
  const auto& ht = truth->frames[100].humerothoracic;
  EXPECT_NEAR(rameno::math::rad_to_deg(ht.elevation), 80.0, 4.0);  // the thorax leans a few degrees
  EXPECT_NEAR(rameno::math::rad_to_deg(ht.plane_of_elevation), 90.0, 5.0);
}

// --- the ground-truth experiment -------------------------------------------------------------

struct Experiment {
  rameno::model::Skeleton subject;
  rameno::anatomy::DofModel dofs;
  rameno::ik::Plan plan;
  rameno::sim::SimulatedTrial simulated;

  explicit Experiment(double noise_m) {
    using namespace rameno;
    auto base = io::read_hanim((fs::path(RAMENO_DATA_DIR) / "models" / "rameno-humanoid.x3d").string());
    if (!base.ok()) throw std::runtime_error(base.error().to_string());
    subject = sim::make_subject(*base, sim::SubjectOptions{});
    // The joint model `rameno solve` uses by default: the thesis's shoulder frames, no stiffness.
    anatomy::JointModelSet set = anatomy::thesis_shoulder(anatomy::ShoulderModel::none);
    dofs = anatomy::build_joint_model(subject, set).dofs;
    sim::SimulationOptions o;
    o.noise_sd_m = noise_m;
    o.artefact.scale = 0.0;
    simulated = sim::simulate(subject, dofs, sim::MotionSource::of(sim::Motion::abduction), o);
    // The thesis's experiment (§9.2, SPEC §14): the chain SC–AC–GH with D, EL, EM; the pelvis places the root.
    std::vector<mocap::BoundMarker> b;
    const auto& names = simulated.markers.marker_names;
    for (std::size_t m = 0; m < names.size(); ++m) {
      std::string label = names[m];
      if (label == "r_deltoid") label = "D";
      if (label == "r_elbow_lat") label = "EL";
      if (label == "r_elbow_med") label = "EM";
      const bool root = names[m] == "r_pelvis" || names[m] == "l_pelvis" || names[m] == "sacrum_cra";
      b.push_back(mocap::BoundMarker{m, subject.site_id(names[m]), 1.0, label, root});
    }
    const ik::ChainSpec chain{"shoulder", {"r_sternoclavicular", "r_acromioclavicular", "r_shoulder"}, {"D", "EL", "EM"}};
    plan = ik::make_plan(subject, dofs, b, {chain}, ik::PlacementMethod::rigid, names);
  }

  rameno::ik::TrialSolution solve(double tolerance_m) const {
    rameno::ik::TrialSolveOptions opt;
    opt.ccd.mode = rameno::ik::MultiEffector::least_squares;
    opt.common.tolerance_m = tolerance_m;
    opt.common.max_iterations = 1000;
    opt.frames = rameno::ik::FrameSelection::parse("80:1200:10");
    return rameno::ik::solve_trial(subject, dofs, plan, simulated.markers, opt);
  }
};

void report(const char* what, const rameno::eval::TruthErrors& e) {
  using rameno::math::rad_to_deg;
  std::cout << what << ": " << e.frames << " frames; humerothoracic " << rad_to_deg(e.humerothoracic->rms) << " deg RMS (max "
            << rad_to_deg(e.humerothoracic->max) << "); GH " << rad_to_deg(e.joints[2]->rms) << ", SC "
            << rad_to_deg(e.joints[0]->rms) << ", AC " << rad_to_deg(e.joints[1]->rms) << " deg RMS; TS "
            << 1000 * e.ts->rms << " mm, AI " << 1000 * e.ai->rms << " mm RMS; GH centre " << 1000 * e.gh_centre->rms
            << " mm\n";
}

TEST(GroundTruth, CleanAbductionRecoversTheHumerothoracicOrientation) {
  const Experiment x(0.0);
  const rameno::ik::TrialSolution sol = x.solve(1e-4);
  ASSERT_EQ(sol.frames.size(), 113u);
  // Every effector within 2 mm in every frame.
  double worst = 0.0;
  for (std::size_t f = 0; f < sol.frames.size(); ++f)
    for (std::size_t c = 0; c < sol.chain_count; ++c) {
      const auto& rep = sol.chain_reports[f * sol.chain_count + c];
      for (std::size_t e = 0; e < rep.effector_count; ++e) worst = std::max(worst, rep.residual_m[e]);
    }
  EXPECT_LT(worst, 0.002);
  const rameno::eval::TruthErrors e =
      rameno::eval::compare_with_truth(x.subject, x.dofs, x.simulated.markers, sol, x.simulated.truth);
  ASSERT_TRUE(e.humerothoracic.has_value());
  EXPECT_LT(rameno::math::rad_to_deg(e.humerothoracic->rms), 0.5);
  report("clean ABD", e);
  std::cout << "  worst effector residual " << 1000 * worst << " mm\n";
}

TEST(GroundTruth, OneMillimetreOfNoiseKeepsTheHumerothoracicOrientationWithinTwoDegrees) {
  const Experiment x(0.001);
  const rameno::ik::TrialSolution sol = x.solve(1e-4);
  const rameno::eval::TruthErrors e =
      rameno::eval::compare_with_truth(x.subject, x.dofs, x.simulated.markers, sol, x.simulated.truth);
  ASSERT_TRUE(e.humerothoracic.has_value());
  EXPECT_LT(rameno::math::rad_to_deg(e.humerothoracic->rms), 2.0);
  report("ABD, 1 mm noise", e);
}

TEST(GroundTruth, SolveWritesTheTruthBlockForTheBundledTrial) {
  TempDir tmp("simulate-solve");
  const fs::path chains = tmp.path / "shoulder.json";
  std::ofstream(chains) << R"({ "chains": [ { "name": "shoulder", "joints": ["r_sternoclavicular", "r_acromioclavicular", "r_shoulder"], "effectors": ["EL", "EM", "D"] } ] })";
  std::string out;
  ASSERT_EQ(run("solve " + (kBundled / "ABD.tsv").string() + " --model " + (kBundled / "ABD.subject.x3d").string() +
                    " --chains " + chains.string() + " --frames 80:1200:10 -o " + (tmp.path / "out").string(),
                &out),
            0)
      << out;
  EXPECT_NE(out.find("truth (113 frames)"), std::string::npos) << out;
  std::ifstream in(tmp.path / "out" / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  ASSERT_TRUE(j.contains("truth"));
  const auto& t = j["truth"];
  for (const char* k : {"humerothoracic_rms_deg", "gh_angle_rms_deg", "sc_angle_rms_deg", "ac_angle_rms_deg", "ts_error_mm",
                        "ai_error_mm"}) {
    ASSERT_TRUE(t.contains(k)) << k;
    ASSERT_TRUE(t[k].is_number()) << k;
    EXPECT_GE(t[k].get<double>(), 0.0) << k;
  }
  EXPECT_EQ(t["frames"].get<int>(), 113);
  std::cout << "bundled ABD (1 mm noise, soft-tissue artefact), matched model, 2 cm tolerance: " << t.dump() << "\n";
}

}  // namespace
