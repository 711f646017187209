// Honest quality (issue 21): angles.csv's quality column, angles that stay within one turn, every
// warning kept in summary.json and the JSON log, the tolerance, realism and --smooth checks, and
// calibration on a static trial that moves. Runs the built `rameno` as a user would.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cli_support.hpp"
#include "rameno/anatomy/defaults.hpp"
#include "rameno/io/hanim.hpp"
#include "rameno/io/qualisys_tsv.hpp"

namespace fs = std::filesystem;

namespace rameno::quality_test {
namespace {

using clitest::cli;
using clitest::CliResult;
using clitest::slurp;
using clitest::TempDir;

const std::string kModel = std::string(RAMENO_DATA_DIR) + "/models/rameno-humanoid.x3d";
const std::string kTrials = std::string(RAMENO_DATA_DIR) + "/trials/synthetic";

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  [[nodiscard]] std::size_t column(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    return header.size();
  }
};

Csv read_csv(const fs::path& p) {
  Csv c;
  std::istringstream in(slurp(p));
  std::string line;
  const auto split = [](const std::string& l) {
    std::vector<std::string> out;
    std::string cur;
    for (char ch : l) {
      if (ch == ',') {
        out.push_back(cur);
        cur.clear();
      } else {
        cur += ch;
      }
    }
    out.push_back(cur);
    return out;
  };
  if (std::getline(in, line)) c.header = split(line);
  while (std::getline(in, line))
    if (!line.empty()) c.rows.push_back(split(line));
  return c;
}

// The quality of each frame (by frame number) of an angles.csv.
std::map<long, std::string> quality_by_frame(const Csv& c) {
  std::map<long, std::string> q;
  const std::size_t k = c.column("quality");
  for (const auto& r : c.rows) q[std::stol(r[0])] = k < r.size() ? r[k] : "";
  return q;
}

// Every angle of angles.csv within [−360°, 360°], and every quality one of the documented flags.
void expect_angles_within_a_turn(const fs::path& angles) {
  const Csv c = read_csv(angles);
  ASSERT_GE(c.header.size(), 4u) << angles;
  ASSERT_EQ(c.header.back(), "quality") << angles;
  const std::set<std::string> flags{"not_converged", "filled", "jump", "wrapped"};
  double lo = 0, hi = 0;
  std::string lo_dof, hi_dof;
  for (const auto& r : c.rows) {
    ASSERT_EQ(r.size(), c.header.size()) << angles;
    for (std::size_t i = 2; i + 1 < r.size(); ++i) {
      if (r[i].empty()) continue;
      const double v = std::stod(r[i]);
      if (v < lo) lo = v, lo_dof = c.header[i];
      if (v > hi) hi = v, hi_dof = c.header[i];
    }
    const std::string& q = r.back();
    if (q == "ok") continue;
    std::stringstream parts(q);
    std::string part;
    while (std::getline(parts, part, '+')) EXPECT_TRUE(flags.count(part)) << angles << ": quality \"" << q << "\"";
  }
  EXPECT_GE(lo, -360.0) << angles << ": " << lo_dof;
  EXPECT_LE(hi, 360.0) << angles << ": " << hi_dof;
}

// A thesis-set trial by forward kinematics (200 Hz, +Z up): the right arm as `arm` says, the subject
// standing still. Written as a Qualisys TSV.
fs::path fk_tsv(const fs::path& dir, const std::string& name, std::size_t frames,
                const std::function<void(double u, std::size_t f, const model::Skeleton&, const anatomy::DofModel&,
                                         std::vector<double>&)>& arm) {
  const model::Skeleton s = io::read_hanim(kModel).value();
  const anatomy::DofModel dm = anatomy::default_dof_model(s);
  const auto t = clitest::fk_trial(s, dm, clitest::kThesisRightArm, frames, 200,
                                   [&](double u, std::vector<double>& q, Eigen::Vector3d& root, Eigen::Quaterniond&) {
                                     root = Eigen::Vector3d(0.0, 0.0, 0.0);
                                     const auto f = static_cast<std::size_t>(std::lround(u * static_cast<double>(frames - 1)));
                                     arm(u, f, s, dm, q);
                                   });
  const fs::path p = dir / (name + ".tsv");
  EXPECT_TRUE(io::write_qualisys_tsv(p.string(), t).ok());
  return p;
}

// The elbow flexes slowly, and at row 20 (frame 21) snaps 69° further in one frame (5 ms: 13800 deg/s).
fs::path elbow_snap(const fs::path& dir) {
  return fk_tsv(dir, "snap", 40, [](double u, std::size_t f, const model::Skeleton& s, const anatomy::DofModel& dm,
                                     std::vector<double>& q) {
    clitest::dof_angle(s, dm, q, "r_shoulder", "z") = -0.6;
    clitest::dof_angle(s, dm, q, "r_elbow", "x") = 0.3 + 0.2 * u + (f >= 20 ? 1.2 : 0.0);
  });
}

TEST(Quality, AJumpIsFlaggedInAnglesCsvAndWarnedAbove) {
  TempDir dir("quality-jump");
  const fs::path t = elbow_snap(dir.path);
  const fs::path out = dir.path / "out";
  const CliResult r = cli(dir.path, "solve " + t.string() + " --markers thesis -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto q = quality_by_frame(read_csv(out / "angles.csv"));
  ASSERT_EQ(q.size(), 40u);
  EXPECT_TRUE(has(q.at(21), "jump")) << q.at(21);
  std::size_t jumps = 0;
  for (const auto& [frame, flag] : q) jumps += has(flag, "jump");
  EXPECT_LE(jumps, 2u) << "the slow flexion is no jump";
  EXPECT_EQ(q.at(5), "ok");
  EXPECT_TRUE(has(r.err, "frame(s) jump: a DOF turns faster than 2000 deg/s")) << r.err;
  const auto summary = nlohmann::json::parse(slurp(out / "summary.json"));
  EXPECT_EQ(summary["quality"]["frames"]["jump"].get<std::size_t>(), jumps);
  EXPECT_EQ(summary["quality"]["largest_jump"]["frame"], 21);
  // A plausible velocity above 13800 deg/s: no jump.
  const CliResult fast = cli(dir.path, "solve " + t.string() + " --markers thesis --max-angular-velocity 20000 -o " +
                                            (dir.path / "fast").string());
  ASSERT_EQ(fast.code, 0) << fast.err;
  for (const auto& [frame, flag] : quality_by_frame(read_csv(dir.path / "fast" / "angles.csv")))
    EXPECT_FALSE(has(flag, "jump")) << frame;
}

TEST(Quality, GapFilledFramesAreFlaggedFilled) {
  TempDir dir("quality-filled");
  const fs::path t = fk_tsv(dir.path, "slow", 40, [](double u, std::size_t, const model::Skeleton& s,
                                                     const anatomy::DofModel& dm, std::vector<double>& q) {
    clitest::dof_angle(s, dm, q, "r_shoulder", "z") = -0.6 * u;
  });
  // r_hand missing in rows 30–32 (frames 31–33): filled by spline.
  auto trial = io::read_qualisys_tsv(t.string()).value();
  std::size_t hand = 0;
  while (trial.marker_names[hand] != "r_hand") ++hand;
  for (std::size_t f = 30; f <= 32; ++f) trial.at(f, hand) = mocap::MarkerTrial::gap();
  ASSERT_TRUE(io::write_qualisys_tsv(t.string(), trial).ok());
  const fs::path out = dir.path / "out";
  ASSERT_EQ(cli(dir.path, "solve " + t.string() + " --markers thesis -o " + out.string()).code, 0);
  const auto q = quality_by_frame(read_csv(out / "angles.csv"));
  for (long f : {31, 32, 33}) EXPECT_TRUE(has(q.at(f), "filled")) << f << ": " << q.at(f);
  for (long f : {10, 30, 34}) EXPECT_FALSE(has(q.at(f), "filled")) << f << ": " << q.at(f);
}

TEST(Quality, NoAngleOfTheBundledTrialsLeavesOneTurn) {
  TempDir dir("quality-range");
  for (const char* trial : {"ABD", "FLX", "EX", "IN"}) {
    const fs::path out = dir.path / trial;
    const CliResult r = cli(dir.path, "solve " + kTrials + "/" + trial + ".tsv -o " + out.string());
    ASSERT_EQ(r.code, 0) << trial << ": " << r.err;
    expect_angles_within_a_turn(out / "angles.csv");
  }
}

TEST(Quality, NoAngleOfTheKtkPropulsionLeavesOneTurn) {
  // docs/CALIBRATION.md, "Real data": markers placed on the static trial, then the default solve.
  const std::string k = std::string(RAMENO_TEST_DATA_DIR) + "/c3d/ktk-wheelchair-racing/kinematics_racing_";
  TempDir dir("quality-ktk");
  const std::string placed = (dir.path / "placed.x3d").string();
  const CliResult c =
      cli(dir.path, "calibrate " + k + "static.c3d --markers ktk-wheelchair --no-scale -o " + placed);
  ASSERT_EQ(c.code, 0) << c.err;
  const fs::path out = dir.path / "solve";
  const CliResult r = cli(dir.path, "solve " + k + "propulsion.c3d --model " + placed + " --markers ktk-wheelchair -o " +
                                        out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  expect_angles_within_a_turn(out / "angles.csv");
}

// A TSV whose every marker has one frame with only X measured: one reader warning per marker.
fs::path many_warnings(const fs::path& dir) {
  const fs::path t = fk_tsv(dir, "partial", 20, [](double u, std::size_t, const model::Skeleton& s,
                                                   const anatomy::DofModel& dm, std::vector<double>& q) {
    clitest::dof_angle(s, dm, q, "r_shoulder", "z") = -0.6 * u;
  });
  std::istringstream in(slurp(t));
  std::string text, line;
  std::size_t data = 0;
  bool names = false;
  while (std::getline(in, line)) {
    names = names || line.rfind("MARKER_NAMES", 0) == 0;
    const bool is_data = names && !line.empty() &&
                         (std::isdigit(static_cast<unsigned char>(line[0])) || line[0] == '-' || line[0] == '.');
    if (is_data && ++data == 10) {
      // Fields: the markers' X, Y, Z, after any Frame / Time columns; blank every Y and Z.
      std::vector<std::string> f;
      std::stringstream ss(line);
      std::string cell;
      while (std::getline(ss, cell, '\t')) f.push_back(cell);
      const std::size_t lead = f.size() - 3 * clitest::kThesisRightArm.size();
      for (std::size_t m = 0; m < clitest::kThesisRightArm.size(); ++m) f[lead + 3 * m + 1] = f[lead + 3 * m + 2] = "";
      line.clear();
      for (std::size_t i = 0; i < f.size(); ++i) line += (i ? "\t" : "") + f[i];
    }
    text += line + "\n";
  }
  std::ofstream(t) << text;
  return t;
}

std::size_t count_lines_with(const std::string& text, const std::string& part) {
  std::size_t n = 0;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) n += has(line, part);
  return n;
}

TEST(Quality, EveryWarningIsKeptInSummaryJsonAndTheJsonLog) {
  TempDir dir("quality-warnings");
  const fs::path t = many_warnings(dir.path);
  const fs::path out = dir.path / "out";
  const CliResult r = cli(dir.path, "solve " + t.string() + " --markers thesis -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto summary = nlohmann::json::parse(slurp(out / "summary.json"));
  const auto& warnings = summary["warnings"];
  ASSERT_GT(warnings.size(), 11u) << r.err;  // 11 markers with a partial frame, and more
  std::size_t partial = 0;
  for (const auto& w : warnings) partial += has(w["message"].get<std::string>(), "with only some of X, Y, Z present");
  EXPECT_EQ(partial, clitest::kThesisRightArm.size());
  // The console shows 10 and says where the rest are.
  EXPECT_EQ(count_lines_with(r.err, "warning: "), 10u) << r.err;
  EXPECT_TRUE(has(r.err, "(" + std::to_string(warnings.size() - 10) + " more warnings: every warning is in " +
                             (out / "summary.json").string()))
      << r.err;
  // --log-level info prints every one; error none; --log-json keeps every one and the exit code.
  const fs::path log = dir.path / "log.jsonl";
  const CliResult all = cli(dir.path, "solve " + t.string() + " --markers thesis --log-level info --log-json " +
                                          log.string() + " -o " + (dir.path / "o2").string());
  ASSERT_EQ(all.code, 0) << all.err;
  EXPECT_EQ(count_lines_with(all.err, "warning: "), warnings.size()) << all.err;
  std::istringstream lines(slurp(log));
  std::string line;
  std::vector<nlohmann::json> records;
  while (std::getline(lines, line)) records.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(records.size(), warnings.size() + 1);
  for (std::size_t i = 0; i < warnings.size(); ++i) {
    EXPECT_EQ(records[i]["level"], "warning");
    EXPECT_EQ(records[i]["command"], "solve");
    EXPECT_EQ(records[i]["message"], warnings[i]["message"]);
  }
  EXPECT_EQ(records.back()["exit_code"], 0);
  const CliResult none = cli(dir.path, "--log-level error solve " + t.string() + " --markers thesis -o " +
                                           (dir.path / "o3").string());
  ASSERT_EQ(none.code, 0) << none.err;
  EXPECT_EQ(count_lines_with(none.err, "warning"), 0u) << none.err;
  // An error is logged with its exit code.
  const CliResult bad = cli(dir.path, "solve " + t.string() + " --smooth=500 --log-json " + log.string() + " -o " +
                                          (dir.path / "o4").string());
  EXPECT_EQ(bad.code, 2);
  const std::string text = slurp(log);
  EXPECT_TRUE(has(text, "\"level\":\"error\"")) << text;
  EXPECT_TRUE(has(text, "\"exit_code\":2")) << text;
}

TEST(Quality, AToleranceInMillimetresIsWarnedAbout) {
  TempDir dir("quality-tolerance");
  const std::string abd = kTrials + "/ABD.tsv";
  const fs::path out = dir.path / "out";
  const CliResult r = cli(dir.path, "solve " + abd + " --protocol thesis --frames 1:100 --tolerance 20 -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string hint = "--tolerance 20 is in metres (20000 mm)";
  EXPECT_TRUE(has(r.err, hint)) << r.err;
  EXPECT_TRUE(has(r.err, "did you mean --tolerance 0.02 (20 mm)?")) << r.err;
  EXPECT_TRUE(has(slurp(out / "summary.json"), hint));
  const CliResult ok = cli(dir.path, "solve " + abd + " --protocol thesis --frames 1:100 --tolerance 0.05 -o " +
                                         (dir.path / "ok").string());
  ASSERT_EQ(ok.code, 0) << ok.err;
  EXPECT_FALSE(has(ok.err, "is in metres")) << ok.err;
}

TEST(Quality, RealismIsNotApplicableWhenTheHumerusIsNotElevated) {
  TempDir dir("quality-realism");
  // Only the elbow moves: the humerus hangs.
  const fs::path t = fk_tsv(dir.path, "elbow", 40, [](double u, std::size_t, const model::Skeleton& s,
                                                      const anatomy::DofModel& dm, std::vector<double>& q) {
    clitest::dof_angle(s, dm, q, "r_elbow", "x") = 1.2 * u;
  });
  const CliResult r = cli(dir.path, "solve " + t.string() + " --markers thesis -o " + (dir.path / "e").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(has(r.out, "rhythm): n/a — the humerus is never elevated 30 deg or more")) << r.out;
  EXPECT_FALSE(has(r.out, "scapula upward rotation")) << r.out;
  const auto j = nlohmann::json::parse(slurp(dir.path / "e" / "summary.json"));
  EXPECT_FALSE(j["realism"]["applicable"].get<bool>());
  EXPECT_LT(j["realism"]["max_elevation_deg"].get<double>(), 30.0);
  // The bundled abduction elevates it: figures, no n/a.
  const CliResult abd = cli(dir.path, "solve " + kTrials + "/ABD.tsv -o " + (dir.path / "a").string());
  ASSERT_EQ(abd.code, 0) << abd.err;
  EXPECT_FALSE(has(abd.out, "n/a")) << abd.out;
  EXPECT_TRUE(has(abd.out, "scapula upward rotation")) << abd.out;
  const auto ja = nlohmann::json::parse(slurp(dir.path / "a" / "summary.json"));
  EXPECT_TRUE(ja["realism"]["applicable"].get<bool>());
  EXPECT_GT(ja["realism"]["elevated_frames"].get<int>(), 0);
}

TEST(Quality, SmoothingRefusesToSmearAJump) {
  TempDir dir("quality-smooth");
  const fs::path t = elbow_snap(dir.path);
  const fs::path out = dir.path / "out";
  const CliResult r = cli(dir.path, "solve " + t.string() + " --markers thesis --smooth --format csv,mot -o " + out.string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(has(r.err, "--smooth=6: the filter would move the rotation of r_elbow by")) << r.err;
  EXPECT_TRUE(has(r.err, "more than the bound of 10 deg (--smooth-max-change)")) << r.err;
  EXPECT_FALSE(fs::exists(out / "angles.csv"));
  EXPECT_FALSE(fs::exists(out / "motion.mot"));
  // With the bound raised the user gets what was asked for.
  const CliResult ok = cli(dir.path, "solve " + t.string() +
                                         " --markers thesis --smooth --smooth-max-change 180 --format csv,mot -o " +
                                         out.string());
  ASSERT_EQ(ok.code, 0) << ok.err;
  EXPECT_TRUE(fs::exists(out / "motion.mot"));
}

TEST(Quality, CalibrationOnAMovingStaticTrialWarnsNamingTheMarkers) {
  TempDir dir("quality-calibrate");
  const std::string moving = (dir.path / "ABD.tsv").string(), still = (dir.path / "STATIC.tsv").string();
  ASSERT_EQ(cli(dir.path, "simulate ABD --frames 200 --height 1.66 --seed 4 --quiet -o " + moving).code, 0);
  ASSERT_EQ(cli(dir.path, "simulate STATIC --frames 200 --height 1.66 --seed 4 --quiet -o " + still).code, 0);
  const CliResult m = cli(dir.path, "calibrate " + moving + " -o " + (dir.path / "m.x3d").string());
  ASSERT_EQ(m.code, 0) << m.err;
  EXPECT_TRUE(has(m.err, "warning: the static trial " + moving + " moves: ")) << m.err;
  EXPECT_TRUE(has(m.err, "r_hand ")) << m.err;  // the hand moves the most in an abduction
  const auto jm = nlohmann::json::parse(slurp(dir.path / "m.calibration.json"));
  EXPECT_GT(jm["static_motion_m"]["max"].get<double>(), 0.3);
  bool kept = false;
  for (const auto& w : jm["warnings"]) kept = kept || has(w.get<std::string>(), " moves: ");
  EXPECT_TRUE(kept);
  // Never worse: what is written fits the static trial at least as well as the base model, and
  // when the calibrated model would not have, the report says the base was kept.
  const double before = jm["marker_error_m"]["before"]["rms"], after = jm["marker_error_m"]["after"]["rms"];
  EXPECT_LE(after, before + 0.0005);
  EXPECT_EQ(jm["kept_base_model"].get<bool>(), has(m.err, "would have made the static fit worse")) << m.err;
  // A trial that stands still: neither warning.
  const CliResult s = cli(dir.path, "calibrate " + still + " -o " + (dir.path / "s.x3d").string());
  ASSERT_EQ(s.code, 0) << s.err;
  EXPECT_FALSE(has(s.err, " moves: ")) << s.err;
  EXPECT_FALSE(has(s.err, "made the static fit worse")) << s.err;
}

}  // namespace
}  // namespace rameno::quality_test
