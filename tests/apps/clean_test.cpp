// `rameno clean` end to end (docs/CLEANING.md), and the outlier checks as `rameno info`,
// `rameno solve --clean` and `rameno calibrate --clean` use them: the bundled abduction with a
// ghost, an absurd coordinate and a swapped pair put in by the test.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_support.hpp"
#include "rameno/io/marker_file.hpp"
#include "rameno/io/qualisys_tsv.hpp"

namespace fs = std::filesystem;
using rameno::clitest::cli;
using rameno::clitest::CliResult;
using rameno::clitest::slurp;
using rameno::clitest::TempDir;
using namespace rameno;

namespace {

const std::string kAbd = std::string(RAMENO_DATA_DIR) + "/trials/synthetic/ABD.tsv";
const std::string kAbdModel = std::string(RAMENO_DATA_DIR) + "/trials/synthetic/ABD.subject.x3d";

mocap::MarkerTrial read(const fs::path& p) {
  auto r = io::read_marker_file(p.string());
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().to_string());
  return r.ok() ? std::move(r).value() : mocap::MarkerTrial{};
}

struct Corrupted {
  mocap::MarkerTrial clean, bad;
  std::size_t el = 0, hand = 0, deltoid = 0;
};

// ABD with: r_elbow_lat 0.5 m off in frames 301–304 (indices 300–303), r_hand's x = 1e300 m in
// frame 701, r_deltoid and r_elbow_lat exchanged in frames 901–960.
Corrupted corrupted() {
  Corrupted c;
  c.clean = read(kAbd);
  c.bad = c.clean;
  c.el = *c.bad.find_marker("r_elbow_lat");
  c.hand = *c.bad.find_marker("r_hand");
  c.deltoid = *c.bad.find_marker("r_deltoid");
  for (std::size_t f = 300; f < 304; ++f) c.bad.at(f, c.el) += Eigen::Vector3d(0.0, 0.5, 0.0);
  c.bad.at(700, c.hand).x() = 1e300;
  for (std::size_t f = 900; f < 960; ++f) std::swap(c.bad.at(f, c.deltoid), c.bad.at(f, c.el));
  return c;
}

// The corrupted trial as a TSV file; the 1e300 is written by hand (a writer writes no such number).
fs::path write_corrupted(const Corrupted& c, const fs::path& dir) {
  mocap::MarkerTrial t = c.bad;
  t.at(700, c.hand).x() = 0.123;  // a marker value the text edit below swaps for 1e300
  const fs::path p = dir / "ghosts.tsv";
  io::TsvWriteOptions o;
  o.layout = io::TsvLayout::qtm_frame_time;  // Frame and Time columns
  o.gaps = io::TsvGapStyle::empty;
  EXPECT_TRUE(io::write_qualisys_tsv(p.string(), t, o).ok());
  // The row of frame 701: the hand's lab x is the first of its three columns.
  std::istringstream in(slurp(p));
  std::string line, out;
  while (std::getline(in, line)) {
    if (line.rfind("701\t", 0) == 0) {
      std::vector<std::string> cells;
      std::stringstream ss(line);
      for (std::string cell; std::getline(ss, cell, '\t');) cells.push_back(cell);
      const std::size_t col = 2 + 3 * c.hand;  // Frame, Time, then x y z per marker
      EXPECT_EQ(cells.size(), 2 + 3 * c.bad.marker_count());
      cells.at(col) = "1e300";
      line.clear();
      for (std::size_t i = 0; i < cells.size(); ++i) line += (i ? "\t" : "") + cells[i];
    }
    out += line + "\n";
  }
  std::ofstream(p, std::ios::binary) << out;
  return p;
}

TEST(CleanCli, WritesTheTrialWithoutItsSuspectsAndAReportOfEach) {
  TempDir dir("clean-cli");
  const Corrupted c = corrupted();
  const fs::path in = write_corrupted(c, dir.path), out = dir.path / "cleaned.trc";
  const CliResult r = cli(dir.path, "clean " + in.string() + " " + out.string() + " --markers thesis --model " + kAbdModel);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const mocap::MarkerTrial t = read(out);
  ASSERT_EQ(t.frame_count(), c.clean.frame_count());
  std::size_t gaps = 0;
  for (std::size_t f = 0; f < t.frame_count(); ++f)
    for (std::size_t m = 0; m < t.marker_count(); ++m) {
      const bool ghost = (m == c.el && f >= 300 && f < 304) || (m == c.hand && f == 700);
      if (t.is_gap(f, m)) {
        ++gaps;
        EXPECT_TRUE(ghost) << "frame " << f + 1 << " " << t.marker_names[m];
      } else {
        // Everything else as it was (the swapped pair swapped back), to the files' 1 µm rounding.
        // TRC is read as +Y up, the TSV as +Z up: compare what the files hold, the lab's coordinates.
        EXPECT_LT((t.lab_axes.to_lab(t.at(f, m)) - c.clean.lab_axes.to_lab(c.clean.at(f, m))).norm(), 2e-6)
            << "frame " << f + 1 << " " << t.marker_names[m];
      }
    }
  EXPECT_EQ(gaps, 5u);
  // The report next to OUT: one row per run.
  const std::string csv = slurp(dir.path / "cleaned.outliers.csv");
  EXPECT_EQ(csv.rfind("marker,partner,first_frame,last_frame,frames,reason,action,detail\n", 0), 0u) << csv;
  EXPECT_NE(csv.find("\"r_elbow_lat\",,301,304,4,speed,gap,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\"r_hand\",,701,701,1,absurd,gap,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\"r_deltoid\",\"r_elbow_lat\",901,960,60,swap,swapped-back,"), std::string::npos) << csv;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);
  // And on stdout, for people.
  for (const char* s : {"r_elbow_lat", "frames 301-304", "r_hand", "frame 701", "absurd", "swapped back",
                        "outliers: 5 of 15400 samples made gaps", "wrote "})
    EXPECT_NE(r.out.find(s), std::string::npos) << s << "\n" << r.out;
}

TEST(CleanCli, FillThenFillsTheNewGapsAndConvertsLikeConvert) {
  TempDir dir("clean-fill");
  const Corrupted c = corrupted();
  const fs::path in = write_corrupted(c, dir.path), out = dir.path / "filled.tsv";
  const CliResult r = cli(dir.path, "clean " + in.string() + " " + out.string() + " --fill spline --report " +
                                        (dir.path / "r.csv").string());
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_TRUE(fs::exists(dir.path / "r.csv"));
  const mocap::MarkerTrial t = read(out);
  for (std::size_t f = 300; f < 304; ++f) {
    ASSERT_FALSE(t.is_gap(f, c.el)) << f;
    // A spline over 4 frames of 200 Hz through samples with 1 mm noise: within a centimetre (the
    // ghost was 0.5 m off).
    EXPECT_LT((t.at(f, c.el) - c.clean.at(f, c.el)).norm(), 0.01) << f;
  }
  EXPECT_FALSE(t.is_gap(700, c.hand));
  // Without a marker set there are no segments: the swap is not looked for, and said so.
  EXPECT_NE(r.out.find("rigidity and swapped labels not checked"), std::string::npos) << r.out;
}

TEST(CleanCli, BadInputsAndUsageAreRefusedWithAClearMessage) {
  TempDir dir("clean-bad");
  std::ofstream(dir.path / "broken.tsv") << "NO_OF_FRAMES\t2\nMARKER_NAMES\ta\n1\t2\tx\n";
  const std::string out = (dir.path / "o.trc").string();
  CliResult r = cli(dir.path, "clean " + (dir.path / "broken.tsv").string() + " " + out);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("broken.tsv:3"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  r = cli(dir.path, "clean " + (dir.path / "missing.tsv").string() + " " + out);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("missing.tsv"), std::string::npos) << r.err;
  // Never over its input.
  fs::copy_file(kAbd, dir.path / "abd.tsv");
  r = cli(dir.path, "clean " + (dir.path / "abd.tsv").string() + " " + (dir.path / "abd.tsv").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("never writes over its input"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(dir.path / "abd.tsv"), slurp(kAbd));
  // Usage: exit code 2.
  for (const std::string& args : {std::string(" ") + out + " --swaps maybe", " " + (dir.path / "o.xyz").string(),
                                  " " + out + " --max-speed -3", " " + out + " --model default"}) {
    r = cli(dir.path, "clean " + (dir.path / "abd.tsv").string() + args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_FALSE(r.err.empty());
  }
}

TEST(CleanCli, InfoListsTheSuspects) {
  TempDir dir("clean-info");
  const fs::path in = write_corrupted(corrupted(), dir.path);
  CliResult r = cli(dir.path, "info " + in.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("outliers  5 of 15400 samples made gaps"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("r_elbow_lat"), std::string::npos);
  r = cli(dir.path, "info --json " + in.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["suspects"]["samples_removed"], 5);
  EXPECT_EQ(j["suspects"]["runs"].size(), 2u);
  r = cli(dir.path, "info " + kAbd);
  EXPECT_NE(r.out.find("outliers  none found in 15400 samples"), std::string::npos) << r.out;
}

TEST(CleanCli, SolveWithCleanFindsThemBeforeFilling) {
  TempDir dir("clean-solve");
  const fs::path in = write_corrupted(corrupted(), dir.path);
  const std::string o = (dir.path / "out").string();
  const CliResult r = cli(dir.path, "solve " + in.string() + " --model " + kAbdModel +
                                        " --markers thesis --clean --fill spline --frames 290:310 -o " + o);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("outliers: 5 of 15400 samples made gaps"), std::string::npos) << r.out;
  const auto s = nlohmann::json::parse(slurp(fs::path(o) / "summary.json"));
  EXPECT_EQ(s["settings"]["outliers"]["samples_removed"], 5);
  EXPECT_EQ(s["settings"]["outliers"]["samples_swapped"], 120);
  EXPECT_EQ(s["settings"]["fill"]["frames_filled"], 5);  // the new gaps, filled
  EXPECT_EQ(s["failed"], 0);
  // --no-clean: no outlier block, and the ghost is solved as measured.
  const CliResult d = cli(dir.path, "solve " + in.string() + " --model " + kAbdModel +
                                        " --markers thesis --no-clean --frames 290:310 -o " + (dir.path / "d").string());
  ASSERT_EQ(d.code, 0) << d.err;
  const auto sd = nlohmann::json::parse(slurp(dir.path / "d" / "summary.json"));
  EXPECT_FALSE(sd["settings"].contains("outliers"));
  EXPECT_GT(sd["marker_error_m"]["max"].get<double>(), 0.1);
  EXPECT_LT(s["marker_error_m"]["max"].get<double>(), 0.05);
}

// The defaults (no option but the model): the ghost, the 1e300 and the swap are each found, and
// each costs only its own samples. Frames 695–705 hold the 1e300 (frame 701), 895–905 the start
// of the swap (frames 901–960), 298–306 the ghost (frames 301–304).
TEST(CleanCli, TheDefaultsLoseOnlyTheBadSamples) {
  TempDir dir("clean-defaults");
  const Corrupted c = corrupted();
  const fs::path in = write_corrupted(c, dir.path);
  for (const char* frames : {"298:306", "695:705", "895:905"}) {
    SCOPED_TRACE(frames);
    const fs::path o = dir.path / (std::string("out-") + frames[0]);
    const CliResult r = cli(dir.path, "solve " + in.string() + " --model " + kAbdModel + " --frames " + frames +
                                          " -o " + o.string());
    ASSERT_EQ(r.code, 0) << r.err;
    const auto s = nlohmann::json::parse(slurp(o / "summary.json"));
    EXPECT_EQ(s["settings"]["protocol"], "recommended");
    EXPECT_EQ(s["failed"], 0);                   // every frame solved and converged
    EXPECT_EQ(s["convergence"]["converged"], s["frames"]);
    EXPECT_LT(s["marker_error_m"]["max"].get<double>(), 0.03);  // no marker solved where a bad sample put it
    EXPECT_EQ(s["settings"]["outliers"]["samples_swapped"], 120);  // the swap is found (and swapped back)
    EXPECT_EQ(s["settings"]["outliers"]["samples_removed"], 5);    // four ghost samples and the 1e300
    // residuals.csv: every marker has an error in every frame (the bad samples were filled).
    std::istringstream csv(slurp(o / "residuals.csv"));
    std::string header, line;
    std::getline(csv, header);
    std::size_t rows = 0;
    while (std::getline(csv, line)) {
      ++rows;
      EXPECT_EQ(line.find(",,"), std::string::npos) << line;  // no empty cell: no marker lost
    }
    EXPECT_GE(rows, 9u);
  }
}

TEST(CleanCli, CalibrateWithCleanIsNotMisledByGhostsInTheStaticTrial) {
  TempDir dir("clean-calibrate");
  const std::string st = (dir.path / "STATIC.tsv").string();
  ASSERT_EQ(rameno::clitest::run("simulate STATIC --frames 200 --height 1.66 --seed 4 --quiet -o " + st), 0);
  // Fifteen ghost samples: three plateaus of five frames on the elbow and the wrist.
  mocap::MarkerTrial t = read(st);
  const std::size_t el = *t.find_marker("r_elbow_lat"), wr = *t.find_marker("r_wrist_rad");
  for (std::size_t f = 40; f < 45; ++f) t.at(f, el) += Eigen::Vector3d(0.4, 0.3, 0.0);
  for (std::size_t f = 100; f < 105; ++f) t.at(f, el) += Eigen::Vector3d(-0.8, 0.0, 0.5);
  for (std::size_t f = 150; f < 155; ++f) t.at(f, wr) += Eigen::Vector3d(0.0, 1.2, 0.0);
  const std::string ghosts = (dir.path / "ghosts.tsv").string();
  ASSERT_TRUE(io::write_qualisys_tsv(ghosts, t).ok());
  auto after_rms = [&](const std::string& trial, const std::string& name, const std::string& extra, std::string* out) {
    const std::string subj = (dir.path / (name + ".x3d")).string();
    EXPECT_EQ(rameno::clitest::run("calibrate " + trial + " --model default --markers thesis" + extra + " -o " + subj, out), 0)
        << *out;
    std::ifstream rep(dir.path / (name + ".calibration.json"));
    return nlohmann::json::parse(rep)["marker_error_m"]["after"]["rms"].get<double>();
  };
  std::string out;
  const double truth = after_rms(st, "clean", "", &out);
  const double raw = after_rms(ghosts, "raw", "", &out);
  const double cleaned = after_rms(ghosts, "cleaned", " --clean", &out);
  EXPECT_NE(out.find("ghosts.tsv: outliers: 15 of"), std::string::npos) << out;
  EXPECT_NEAR(cleaned, truth, 0.001);
  // Without --clean the calibration's own robust statics leave the fifteen ghosts out, named in
  // the report (docs/CALIBRATION.md, "Ghosts and swaps in a static trial").
  EXPECT_NEAR(raw, truth, 0.001);
  std::ifstream rep(dir.path / "raw.calibration.json");
  const auto rejected = nlohmann::json::parse(rep)["rejected_samples"];
  ASSERT_EQ(rejected.size(), 15u);
  for (const auto& r : rejected) {
    const std::string m = r["marker"];
    EXPECT_TRUE(m == "r_elbow_lat" || m == "r_wrist_rad") << m;
    EXPECT_GT(r["distance_m"].get<double>(), 0.3);
  }
}

}  // namespace
