// `rameno markerset init`, `rameno info MODEL --sites`, and the near-name hint and --strict of
// `rameno solve`, run as a user would on trials made by forward kinematics of the default humanoid.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "rameno/anatomy/defaults.hpp"
#include "rameno/io/hanim.hpp"
#include "rameno/io/qualisys_tsv.hpp"
#include "cli_support.hpp"

namespace fs = std::filesystem;

// A named namespace: the apps tests are one unity build, and cli_test.cpp has its own kModel.
namespace markerset_cli {
namespace io = rameno::io;
namespace model = rameno::model;
namespace anatomy = rameno::anatomy;
using rameno::clitest::cli;
using rameno::clitest::CliResult;
using rameno::clitest::dof_angle;
using rameno::clitest::fk_trial;
using rameno::clitest::kThesisRightArm;
using rameno::clitest::slurp;
using rameno::clitest::TempDir;

// gtest only: gmock's headers cannot follow the other apps tests' `using namespace rameno` in the
// unity build (rameno::testing makes ::testing ambiguous).
bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

const std::string kModel = std::string(RAMENO_DATA_DIR) + "/models/rameno-humanoid.x3d";
const std::string kThesisSet = std::string(RAMENO_DATA_DIR) + "/markersets/thesis.json";

// The trial's markers: the Sites they are on, and the names a lab gave them (Vicon's subject
// prefix, ISB codes in the Vicon and Qualisys spellings, a folded variant, a box marker).
struct LabMarker {
  const char* site;
  const char* name;
};
const LabMarker kLab[] = {
    {"incisura_jugularis", "Pat:IJ"},        {"processus_xiphoideus", "Pat:PX"},
    {"c7_spinous", "Pat:CV7"},               {"t8_spinous", "Pat:T8"},
    {"r_sternoclavicular_site", "Pat:RSC"},  {"r_acromioclavicular_site", "Pat:RShoulderTop"},
    {"r_angulus_acromialis", "Pat:R_AA"},    {"r_trigonum_spinae", "Pat:R_TS"},
    {"r_angulus_inferior", "Pat:R_AI"},      {"r_humerus_lateral_epicondyle", "Pat:r.le"},
    {"r_humerus_medial_epicondyle", "Pat:RElbowIn"}, {"r_radial_styloid", "Pat:RWRA"},
    {"r_ulnar_styloid", "Pat:R_US"},         {"r_hand", "Pat:BOX1"},
};

// Abduction of the right arm with a little elbow flexion, the subject turning, at 10 Hz (slow enough
// for the outlier checks): exact markers.
fs::path lab_trial(const fs::path& dir, std::size_t frames) {
  const model::Skeleton s = io::read_hanim(kModel).value();
  const anatomy::DofModel dm = anatomy::default_dof_model(s);
  std::vector<std::string> sites;
  for (const auto& m : kLab) sites.emplace_back(m.site);
  auto t = fk_trial(s, dm, sites, frames, 10, [&](double u, std::vector<double>& q, Eigen::Vector3d& root, Eigen::Quaterniond& turn) {
    dof_angle(s, dm, q, "r_shoulder", "z") = -1.0 * std::sin(std::numbers::pi * u);
    dof_angle(s, dm, q, "r_elbow", "x") = 0.3 * u;
    root = Eigen::Vector3d(0.2 * u, 0.0, 0.3 - u);
    turn = Eigen::AngleAxisd(0.4 * u, Eigen::Vector3d::UnitY());
  });
  t.marker_names.clear();
  for (const auto& m : kLab) t.marker_names.emplace_back(m.name);
  const fs::path p = dir / "lab.tsv";
  EXPECT_TRUE(io::write_qualisys_tsv(p.string(), t).ok());
  return p;
}

// The thesis's right-arm markers (thesis set names = Site names), exact.
fs::path thesis_trial(const fs::path& dir, std::size_t frames) {
  const model::Skeleton s = io::read_hanim(kModel).value();
  const anatomy::DofModel dm = anatomy::default_dof_model(s);
  auto t = fk_trial(s, dm, kThesisRightArm, frames, 100, [&](double u, std::vector<double>& q, Eigen::Vector3d&, Eigen::Quaterniond&) {
    dof_angle(s, dm, q, "r_shoulder", "z") = -1.2 * u;
  });
  const fs::path p = dir / "thesis.tsv";
  EXPECT_TRUE(io::write_qualisys_tsv(p.string(), t).ok());
  return p;
}

// The bundled thesis set with one text replaced.
fs::path edited_thesis_set(const fs::path& dir, const std::string& from, const std::string& to) {
  std::string text = slurp(kThesisSet);
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  const fs::path p = dir / "typo.json";
  std::ofstream(p) << text;
  return p;
}

TEST(MarkersetInit, ProposesASetThatSolvesTheLabTrial) {
  TempDir tmp("markerset-init");
  const fs::path trial = lab_trial(tmp.path, 12);
  const fs::path set = tmp.path / "lab.json";
  const CliResult r = cli(tmp.path, "markerset init " + trial.string() + " -o " + set.string());
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  EXPECT_TRUE(has(r.out, "subject prefix \"Pat:\" stripped")) << r.out;
  EXPECT_TRUE(has(r.out, "unmatched 1 marker: BOX1")) << r.out;
  EXPECT_TRUE(has(r.out, "matched 13 markers")) << r.out;
  const auto j = nlohmann::json::parse(slurp(set));
  EXPECT_EQ(j["format"], "rameno-markerset");
  EXPECT_EQ(j["unmatched"], nlohmann::json::array({"BOX1"}));
  ASSERT_EQ(j["markers"].size(), 13u);
  // Each proposed entry is named as the trial names it (prefix stripped) and drives the marker's Site.
  std::size_t roots = 0;
  for (std::size_t i = 0; i < 13; ++i) {
    const auto& e = j["markers"][i];
    EXPECT_EQ(std::string("Pat:") + e["name"].get<std::string>(), kLab[i].name);
    EXPECT_EQ(e.value("site", e["name"].get<std::string>()), kLab[i].site) << kLab[i].name;
    if (e.value("role", "none") == "root") ++roots;
  }
  EXPECT_EQ(roots, 4u);  // IJ, PX, C7, T8: the ISB thorax
  // The set solves the trial: every frame converges, to the exact markers.
  const fs::path out = tmp.path / "out";
  const CliResult s = cli(tmp.path, "solve " + trial.string() + " --markers " + set.string() + " -o " + out.string());
  ASSERT_EQ(s.code, 0) << s.err << s.out;
  EXPECT_FALSE(has(s.err, "BOX1")) << s.err;  // listed as unmatched: not warned about
  const auto summary = nlohmann::json::parse(slurp(out / "summary.json"));
  EXPECT_EQ(summary["converged"], 12);
  EXPECT_LT(summary["marker_error_m"]["rms"].get<double>(), 0.005);
}

TEST(MarkersetInit, NothingMatchedIsAnErrorAndLikeMustExist) {
  TempDir tmp("markerset-none");
  const model::Skeleton s = io::read_hanim(kModel).value();
  const anatomy::DofModel dm = anatomy::default_dof_model(s);
  auto t = fk_trial(s, dm, {"r_hand", "l_hand"}, 3, 100, [](double, std::vector<double>&, Eigen::Vector3d&, Eigen::Quaterniond&) {});
  t.marker_names = {"boxA", "boxB"};
  const fs::path trial = tmp.path / "box.tsv";
  ASSERT_TRUE(io::write_qualisys_tsv(trial.string(), t).ok());
  const CliResult r = cli(tmp.path, "markerset init " + trial.string() + " -o " + (tmp.path / "s.json").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(has(r.err, "no marker of the trial matches")) << r.err;
  EXPECT_FALSE(fs::exists(tmp.path / "s.json"));
  const CliResult u = cli(tmp.path, "markerset init " + trial.string() + " --like nosuchset -o " + (tmp.path / "s.json").string());
  EXPECT_EQ(u.code, 2);
  EXPECT_TRUE(has(u.err, "\"nosuchset\" is neither a file nor a bundled marker set")) << u.err;
}

// The typo: the thesis set with "r_deltiod" for "r_deltoid". Before, the solve ran without
// the deltoid (exit 0, GH far off); now it stops and names the near name.
TEST(SolveTypoHint, MisspeltEntryNameIsRefusedWithTheNearName) {
  TempDir tmp("typo-name");
  const fs::path trial = thesis_trial(tmp.path, 4);
  const fs::path set = edited_thesis_set(tmp.path, "\"name\": \"r_deltoid\"", "\"name\": \"r_deltiod\", \"site\": \"r_deltoid\"");
  const CliResult r = cli(tmp.path, "solve " + trial.string() + " --markers " + set.string() + " -o " + (tmp.path / "o").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(has(r.err, "entry \"r_deltiod\"")) << r.err;
  EXPECT_TRUE(has(r.err, "did you mean r_deltoid?")) << r.err;
  EXPECT_FALSE(fs::exists(tmp.path / "o" / "summary.json"));
}

TEST(SolveTypoHint, MisspeltSiteIsRefusedWithTheNearSite) {
  TempDir tmp("typo-site");
  const fs::path trial = thesis_trial(tmp.path, 4);
  const fs::path set = edited_thesis_set(tmp.path, "\"name\": \"r_deltoid\"", "\"name\": \"r_deltoid\", \"site\": \"r_deltiod\"");
  const CliResult r = cli(tmp.path, "solve " + trial.string() + " --markers " + set.string() + " -o " + (tmp.path / "o").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(has(r.err, "maps to site \"r_deltiod\", which the model lacks")) << r.err;
  EXPECT_TRUE(has(r.err, "did you mean r_deltoid?")) << r.err;
}

// The thesis set is two-sided; the trial has the right arm only. Without --strict the left
// entries are a warning and the solve runs; with it, they are refused.
TEST(SolveTypoHint, StrictRefusesEntriesThatDriveNothing) {
  TempDir tmp("strict");
  const fs::path trial = thesis_trial(tmp.path, 4);
  const CliResult ok = cli(tmp.path, "solve " + trial.string() + " --markers thesis -o " + (tmp.path / "a").string());
  EXPECT_EQ(ok.code, 0) << ok.err;
  const CliResult r = cli(tmp.path, "solve " + trial.string() + " --markers thesis --strict -o " + (tmp.path / "b").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(has(r.err, "--strict: 7 entries")) << r.err;  // l_acromion … l_hand
  EXPECT_TRUE(has(r.err, "\"l_hand\"")) << r.err;
}

// The how-to's example (docs/MARKERSETS.md): the IRSST box lift's C3D, `markerset init`, then a
// default solve. Every one of the file's 580 frames converges. Before the thorax root markers held
// the spine at rest (ik/plan.hpp), the clavicle markers bent it and XIPH ended 109 mm RMS off its
// Site; the thorax markers alone fit theirs to about 25 mm, the bound here is 40 mm.
TEST(MarkersetInit, IrsstBoxLiftSolvesFromTheProposedSet) {
  const std::string c3d = std::string(RAMENO_SHARED_DATA_DIR) + "/pyomeca-irsst-boxlift/markers_analogs.c3d";
  if (!fs::exists(c3d)) GTEST_SKIP() << "IRSST data absent: " << c3d;
  TempDir tmp("markerset-irsst");
  const fs::path set = tmp.path / "daphnee.json";
  const CliResult r = cli(tmp.path, "markerset init " + c3d + " -o " + set.string());
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  EXPECT_TRUE(has(r.out, "subject prefix \"Daphnee:\" stripped")) << r.out;
  EXPECT_TRUE(has(r.out, "root markers    STER, XIPH, T1")) << r.out;
  const auto j = nlohmann::json::parse(slurp(set));
  EXPECT_EQ(j["markers"].size() + j["unmatched"].size(), 51u);  // every marker of the file, once
  const fs::path out = tmp.path / "out";
  const CliResult s = cli(tmp.path, "solve " + c3d + " --markers " + set.string() + " -o " + out.string());
  ASSERT_EQ(s.code, 0) << s.err << s.out;
  const auto summary = nlohmann::json::parse(slurp(out / "summary.json"));
  EXPECT_EQ(summary["frames"], 580);
  EXPECT_EQ(summary["converged"], 580);
  const auto& e = summary["marker_error_m"];
  EXPECT_LT(e["worst_marker_rms"].get<double>(), 0.080);
  const std::string residuals = slurp(out / "residuals.csv");
  // XIPH's own RMS over the frames, from residuals.csv.
  std::istringstream in(residuals);
  std::string line;
  std::getline(in, line);
  std::size_t col = 0, xiph = std::string::npos;
  for (std::size_t a = 0, b; a <= line.size(); a = b + 1, ++col) {
    b = line.find(',', a);
    if (b == std::string::npos) b = line.size();
    if (line.substr(a, b - a) == "Daphnee:XIPH_mm") xiph = col;
  }
  ASSERT_NE(xiph, std::string::npos);
  double sum = 0;
  std::size_t n = 0;
  while (std::getline(in, line)) {
    std::size_t c = 0, a = 0;
    for (; c < xiph; ++c) a = line.find(',', a) + 1;
    const double v = std::atof(line.c_str() + a);
    if (std::isfinite(v) && line[a] != ',') {
      sum += v * v;
      ++n;
    }
  }
  ASSERT_GT(n, 500u);
  EXPECT_LT(std::sqrt(sum / static_cast<double>(n)), 40.0);
}

TEST(InfoSites, ListsEverySiteWithItsSegmentAndLocalPosition) {
  TempDir tmp("info-sites");
  const model::Skeleton s = io::read_hanim(kModel).value();
  const CliResult r = cli(tmp.path, "info default --sites --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["site_list"].size(), s.site_count());
  bool seen = false;
  for (const auto& e : j["site_list"]) {
    if (e["name"] != "r_deltoid") continue;
    seen = true;
    // The deltoid Site hangs on the upper arm: the segment r_shoulder moves.
    EXPECT_EQ(e["joint"], "r_shoulder");
    const auto& site = s.site(s.site_id("r_deltoid"));
    const Eigen::Vector3d local = site.position - s.joint(s.joint_id("r_shoulder")).center;
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(e["position_segment_m"][k].get<double>(), local[k], 1e-9);
    EXPECT_LT(local.y(), 0.0);  // below the shoulder centre
  }
  EXPECT_TRUE(seen);
  const CliResult t = cli(tmp.path, "info default --sites");
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_TRUE(has(t.out, "sites (position in the segment's frame")) << t.out;
  EXPECT_TRUE(has(t.out, "r_humerus_lateral_epicondyle")) << t.out;
}

}  // namespace markerset_cli
