// Outlier detection on whole trials read from files: the bundled simulated abduction with ghosts
// and swapped labels put in by the test (seeded), real trials as recorded (what the defaults flag
// on clean real data), and the solve of a trial with ghosts, cleaned first (`rameno solve --clean`).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <random>
#include <set>

#include <unistd.h>

#include "rameno/io/hanim.hpp"
#include "rameno/io/marker_file.hpp"
#include "rameno/io/marker_set.hpp"
#include "rameno/io/qualisys_tsv.hpp"
#include "rameno/mocap/binding.hpp"
#include "rameno/mocap/outliers.hpp"
#include "rameno/pipeline/solve.hpp"

namespace rameno {
namespace {

namespace fs = std::filesystem;

const std::string kAbd = std::string(RAMENO_DATA_DIR) + "/trials/synthetic/ABD.tsv";
const std::string kAbdModel = std::string(RAMENO_DATA_DIR) + "/trials/synthetic/ABD.subject.x3d";
const std::string kThesis = std::string(RAMENO_DATA_DIR) + "/markersets/thesis.json";

mocap::MarkerTrial read_trial(const std::string& path, bool strip_prefix = false) {
  io::MarkerFileOptions o;
  o.strip_prefix = strip_prefix;
  auto t = io::read_marker_file(path, o);
  EXPECT_TRUE(t.ok()) << (t.ok() ? "" : t.error().to_string());
  return t.ok() ? std::move(t).value() : mocap::MarkerTrial{};
}

// The segments of the thesis set on the ABD subject: three markers or more on one joint.
std::vector<mocap::RigidGroup> abd_groups(const mocap::MarkerTrial& trial) {
  auto skel = io::read_hanim(kAbdModel);
  auto set = io::load_marker_set(kThesis);
  EXPECT_TRUE(skel.ok() && set.ok());
  return mocap::rigid_groups_of(mocap::resolve_marker_set(*set, *skel, trial), *skel, 3);
}

using Sample = std::pair<std::size_t, std::size_t>;  // frame, marker

// Replaces `fraction` of the trial's samples by ghosts: plateaus of 1–5 frames displaced by 0.1–2 m
// in a random direction, never overlapping one another; the plateau moves with the marker (a
// marker reconstructed off by a constant), or with `fixed` stays where it began (a reflection).
std::set<Sample> add_ghosts(mocap::MarkerTrial& t, double fraction, unsigned seed, bool fixed = false) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<std::size_t> frame(0, t.frame_count() - 1), marker(0, t.marker_count() - 1);
  std::uniform_int_distribution<std::size_t> length(1, 5);
  std::uniform_real_distribution<double> size(0.1, 2.0);
  std::normal_distribution<double> dir(0.0, 1.0);
  std::set<Sample> bad;
  const auto target = static_cast<std::size_t>(fraction * static_cast<double>(t.frame_count() * t.marker_count()));
  while (bad.size() < target) {
    const std::size_t m = marker(rng), f0 = frame(rng), len = std::min(length(rng), t.frame_count() - f0);
    bool free = true;
    for (std::size_t f = f0; f < f0 + len; ++f) free = free && !bad.count({f, m}) && !t.is_gap(f, m);
    if (!free) continue;
    const Eigen::Vector3d off = Eigen::Vector3d(dir(rng), dir(rng), dir(rng)).normalized() * size(rng);
    const Eigen::Vector3d at = t.at(f0, m) + off;
    for (std::size_t f = f0; f < f0 + len && bad.size() < target; ++f) {
      t.at(f, m) = fixed ? at : Eigen::Vector3d(t.at(f, m) + off);
      bad.insert({f, m});
    }
  }
  return bad;
}

struct Rates {
  double detected = 0, false_positive = 0;
  std::size_t corrupted = 0, clean = 0, flagged_clean = 0;
};

Rates rates(const mocap::MarkerTrial& before, const mocap::MarkerTrial& after, const std::set<Sample>& bad) {
  Rates r;
  std::size_t hit = 0;
  for (std::size_t f = 0; f < before.frame_count(); ++f)
    for (std::size_t m = 0; m < before.marker_count(); ++m) {
      if (before.is_gap(f, m)) continue;
      const bool gone = after.is_gap(f, m);
      if (bad.count({f, m})) {
        ++r.corrupted;
        hit += gone;
      } else {
        ++r.clean;
        r.flagged_clean += gone;
      }
    }
  r.detected = static_cast<double>(hit) / static_cast<double>(r.corrupted);
  r.false_positive = r.clean ? static_cast<double>(r.flagged_clean) / static_cast<double>(r.clean) : 0.0;
  return r;
}

TEST(OutliersOnTrials, GhostsInFivePercentOfTheBundledTrialsAreFoundAndLittleElse) {
  std::size_t corrupted = 0, found = 0, clean = 0, flagged = 0;
  for (const char* name : {"ABD", "FLX"}) {
    const mocap::MarkerTrial trial = read_trial(std::string(RAMENO_DATA_DIR) + "/trials/synthetic/" + name + ".tsv");
    const auto groups = abd_groups(trial);
    // The humerus (D, EL, EM); the pelvis markers hang on two joints (HumanoidRoot and sacroiliac).
    ASSERT_EQ(groups.size(), 1u);
    for (bool fixed : {false, true})
      for (unsigned seed = 1; seed <= 5; ++seed) {
        mocap::MarkerTrial t = trial;
        const auto bad = add_ghosts(t, 0.05, seed, fixed);
        const mocap::MarkerTrial before = t;
        auto r = mocap::detect_outliers(t, {}, groups);
        ASSERT_TRUE(r.ok());
        const Rates x = rates(before, t, bad);
        EXPECT_GE(x.detected, 0.99) << name << (fixed ? " fixed" : " moving") << " seed " << seed;
        EXPECT_LT(x.false_positive, 0.005) << name << (fixed ? " fixed" : " moving") << " seed " << seed;
        corrupted += x.corrupted;
        found += static_cast<std::size_t>(std::lround(x.detected * static_cast<double>(x.corrupted)));
        clean += x.clean;
        flagged += x.flagged_clean;
      }
  }
  std::cout << "ghosts: " << found << " of " << corrupted << " ghost samples found; " << flagged << " of " << clean
            << " clean samples flagged\n";
}

TEST(OutliersOnTrials, ASwappedPairOfHumerusMarkersIsFoundWithItsFrames) {
  // D and EL: 16 and 9 cm from EM, so the swap shows (EL and EM, 16.3 and 17.5 cm from D, are
  // closer alike than the 2 cm tolerance and could not be told apart).
  const mocap::MarkerTrial clean = read_trial(kAbd);
  mocap::MarkerTrial t = clean;
  const std::size_t a = *t.find_marker("r_deltoid"), b = *t.find_marker("r_elbow_lat");
  for (std::size_t f = 500; f < 620; ++f) std::swap(t.at(f, a), t.at(f, b));
  auto r = mocap::detect_outliers(t, {}, abd_groups(t));
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->runs.size(), 1u) << mocap::format_outlier_runs(*r, t);
  const mocap::OutlierRun& run = r->runs[0];
  EXPECT_EQ(run.reason, mocap::OutlierReason::swap);
  EXPECT_EQ(std::min(run.marker, *run.partner), std::min(a, b));
  EXPECT_EQ(std::max(run.marker, *run.partner), std::max(a, b));
  EXPECT_EQ(t.frame_numbers[run.first], clean.frame_numbers[500]);
  EXPECT_EQ(t.frame_numbers[run.last], clean.frame_numbers[619]);
  EXPECT_TRUE(t == clean);  // swapped back
}

// What the defaults flag on real trials as recorded, with every rigid cluster they carry.
struct RealTrial {
  std::string path;
  bool strip_prefix;
  std::vector<std::vector<std::string>> groups;
};

std::vector<RealTrial> real_trials() {
  const std::string k = std::string(RAMENO_TEST_DATA_DIR) + "/c3d/ktk-wheelchair-racing/kinematics_racing_";
  const std::vector<std::vector<std::string>> ktk{
      {"ScapulaR1", "ScapulaR2", "ScapulaR3"}, {"ScapulaL1", "ScapulaL2", "ScapulaL3"},
      {"ArmR1", "ArmR2", "ArmR3"},             {"ArmL1", "ArmL2", "ArmL3"},
      {"ForearmR1", "ForearmR2", "ForearmR3"}, {"ForearmL1", "ForearmL2", "ForearmL3"},
      {"GloveR1", "GloveR2", "GloveR3"},       {"GloveL1", "GloveL2", "GloveL3"},
      {"Head1", "Head2", "Head3"},             {"WheelchairRearR", "WheelchairRearL", "WheelchairFront"}};
  const std::vector<std::vector<std::string>> irsst{
      {"gauche_ext", "gauche_int", "droite_int", "droite_ext", "avant_gauche", "avant_droit", "arriere_droit",
       "arriere_gauche"},
      {"ASISr", "ASISl", "PSISr", "PSISl"},
      {"STERr", "STERl", "STER", "XIPH", "T1", "T10"},
      {"CLAV_SC", "CLAVm", "CLAV_ant", "CLAV_post", "CLAVl", "CLAV_AC"},
      {"ACRO_tip", "SCAP_AA", "SCAPl", "SCAPm", "SCAP_CP", "SCAP_RS", "SCAP_SA", "SCAP_IA"},
      {"DELT", "ARMl", "ARMm", "ARMp_up", "ARMp_do", "EPICl", "EPICm"},
      {"LARMm", "LARMl", "LARM_elb", "LARM_ant", "STYLr", "STYLr_up", "STYLu", "WRIST"},
      {"INDEX", "LASTC", "MEDH", "LATH"}};
  return {{k + "propulsion.c3d", false, ktk},
          {k + "static.c3d", false, ktk},
          {std::string(RAMENO_TEST_DATA_DIR) + "/c3d/ktk-wheelchair-racing/kinematics_tennis_serve.c3d", true, {}},
          {std::string(RAMENO_TEST_DATA_DIR) + "/c3d/pyomeca-irsst-boxlift/markers_analogs.c3d", true, irsst}};
}

TEST(OutliersOnTrials, TheDefaultsFlagAlmostNothingOnCleanRealTrials) {
  std::vector<RealTrial> trials = real_trials();
  // Two Qualisys exports of the shared data (GPL-3: read in place, never copied), when present.
  for (const char* name : {"stand_3D.tsv", "swing_3D.tsv"}) {
    const fs::path p = fs::path(RAMENO_SHARED_DATA_DIR) / "imusim-qtm-tsv-cmu-bvh" / name;
    if (fs::exists(p)) trials.push_back({p.string(), false, {}});
    else std::cout << "not present, skipped: " << p << "\n";
  }
  std::size_t checked = 0, removed = 0;
  for (const auto& rt : trials) {
    mocap::MarkerTrial t = read_trial(rt.path, rt.strip_prefix);
    std::vector<mocap::RigidGroup> groups;
    for (const auto& g : rt.groups) groups.push_back({g});
    auto r = mocap::detect_outliers(t, {}, groups);
    ASSERT_TRUE(r.ok()) << rt.path << ": " << r.error().to_string();
    EXPECT_EQ(r->groups_checked, rt.groups.size()) << rt.path;
    std::cout << fs::path(rt.path).filename().string() << ": " << mocap::format_outlier_summary(*r)
              << mocap::format_outlier_runs(*r, t, 5);
    checked += r->samples_checked;
    removed += r->samples_removed;
    // Per trial: at most 0.1 % of the samples.
    EXPECT_LE(1000 * r->samples_removed, r->samples_checked) << rt.path;
  }
  std::cout << "real trials: " << removed << " of " << checked << " samples flagged\n";
  EXPECT_GT(checked, 100000u);
}

// ---- the solve -------------------------------------------------------------------------------

// The defaults (a default-constructed job: the recommended protocol, which cleans the markers).
pipeline::SolveJob abd_job(const std::string& trial, const std::string& out) {
  pipeline::SolveJob job;
  job.trial_path = trial;
  job.model_path = kAbdModel;
  job.set_path = kThesis;
  job.exports.formats = {};
  job.outdir = out;
  return job;
}

double rms_deg(const ik::TrialSolution& a, const ik::TrialSolution& b) {
  double sq = 0;
  for (std::size_t i = 0; i < a.q.size(); ++i) sq += (a.q[i] - b.q[i]) * (a.q[i] - b.q[i]);
  return std::sqrt(sq / static_cast<double>(a.q.size())) * 180.0 / M_PI;
}

TEST(OutliersOnTrials, TheDefaultsSolveATrialWithGhostsAsTheCleanTrial) {
  const fs::path dir = fs::temp_directory_path() / ("rameno-outliers-solve-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  mocap::MarkerTrial t = read_trial(kAbd);
  add_ghosts(t, 0.05, 4);
  const std::string ghosts = (dir / "ABD-ghosts.tsv").string();
  ASSERT_TRUE(io::write_qualisys_tsv(ghosts, t).ok());

  std::vector<Warning> w;
  auto clean = pipeline::run_solve(abd_job(kAbd, (dir / "clean").string()), w);
  ASSERT_TRUE(clean.ok()) << clean.error().to_string();
  auto cleaned = pipeline::run_solve(abd_job(ghosts, (dir / "cleaned").string()), w);
  ASSERT_TRUE(cleaned.ok()) << cleaned.error().to_string();
  pipeline::SolveJob raw_job = abd_job(ghosts, (dir / "raw").string());
  raw_job.cleaning = {};  // the same solve without the cleaning
  auto raw = pipeline::run_solve(raw_job, w);
  ASSERT_TRUE(raw.ok()) << raw.error().to_string();
  fs::remove_all(dir);

  ASSERT_EQ(cleaned->solution.frames.size(), clean->solution.frames.size());
  std::size_t lost = 0, unconverged = 0;
  for (const auto& f : cleaned->solution.frames) {
    lost += !f.placed;
    unconverged += !f.converged;
  }
  EXPECT_EQ(lost, 0u);  // no frame lost
  EXPECT_EQ(unconverged, 0u);
  const double with = rms_deg(cleaned->solution, clean->solution), without = rms_deg(raw->solution, clean->solution);
  std::cout << "angles against the clean trial's solve: " << with << " deg RMS with the defaults, " << without
            << " deg without cleaning\n";
  EXPECT_LT(with, 1.0);
  EXPECT_GT(without, 3.0 * with);
  ASSERT_TRUE(cleaned->cleaning.outliers.has_value());
  EXPECT_GT(cleaned->cleaning.outliers->samples_removed, 700u);
}

}  // namespace
}  // namespace rameno
