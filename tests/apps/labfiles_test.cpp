// Runs the built `rameno` binary on lab files (docs/LABFILES.md): `rameno convert` between
// Qualisys TSV, OpenSim TRC and C3D (round trips on the bundled trial and on real C3D files), and
// gap filling and low-pass filtering as `rameno convert` and `rameno solve` apply them: which
// samples are filled (exactly the gaps up to --max-gap with a measured frame on both sides), how
// they are flagged in residuals.csv and summary.json, how far the filled positions are from the
// truth, and the filter's attenuation against the analytic Butterworth response.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
#include <sstream>

#include "rameno/anatomy/defaults.hpp"
#include "rameno/io/hanim.hpp"
#include "rameno/io/marker_file.hpp"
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
const std::string kAbd = std::string(RAMENO_DATA_DIR) + "/trials/synthetic/ABD.tsv";

mocap::MarkerTrial read(const fs::path& p, std::optional<mocap::LabAxes> axes = std::nullopt) {
  io::MarkerFileOptions o;
  o.read.axes = axes;
  auto r = io::read_marker_file(p.string(), o);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().to_string());
  return r.ok() ? std::move(r).value() : mocap::MarkerTrial{};
}

// Lab coordinates as the file holds them, in metres.
Eigen::Vector3d lab(const mocap::MarkerTrial& t, std::size_t f, std::size_t m) { return t.lab_axes.to_lab(t.at(f, m)); }

// A comma-separated table with a header line: column name -> values (empty field = NaN).
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  [[nodiscard]] std::size_t col(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    EXPECT_NE(it, header.end()) << "no column " << name;
    return static_cast<std::size_t>(it - header.begin());
  }
  [[nodiscard]] bool has(const std::string& name) const {
    return std::find(header.begin(), header.end(), name) != header.end();
  }
};

Csv read_csv(const fs::path& p) {
  Csv c;
  std::istringstream in(slurp(p));
  std::string line;
  auto split = [](const std::string& l) {
    std::vector<std::string> f;
    std::string cur;
    for (char ch : l) {
      if (ch == ',') {
        f.push_back(cur);
        cur.clear();
      } else {
        cur += ch;
      }
    }
    f.push_back(cur);
    return f;
  };
  while (std::getline(in, line) && !line.empty() && line[0] == '#') {
  }
  c.header = split(line);
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<double> row;
    for (const auto& s : split(line)) {
      char* end = nullptr;
      const double v = std::strtod(s.c_str(), &end);
      row.push_back(s.empty() || end == s.c_str() ? std::nan("") : v);
    }
    c.rows.push_back(row);
  }
  return c;
}

class LabFiles : public ::testing::Test {
 protected:
  fs::path dir;
  void SetUp() override {
    dir = fs::temp_directory_path() / ("rameno-labfiles-" + std::to_string(::getpid()) + "-" +
                                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
};

// The half spacing of float32 numbers around x: the most a value moves when stored as a float.
double half_ulp_f32(double x) {
  const float f = static_cast<float>(std::abs(x));
  return 0.5 * static_cast<double>(std::nextafter(f, std::numeric_limits<float>::infinity()) - f);
}

void expect_same_layout(const mocap::MarkerTrial& a, const mocap::MarkerTrial& b, const std::string& what) {
  EXPECT_EQ(a.marker_names, b.marker_names) << what;
  EXPECT_EQ(a.rate_hz, b.rate_hz) << what;
  EXPECT_EQ(a.frame_numbers, b.frame_numbers) << what;
  ASSERT_EQ(a.positions.size(), b.positions.size()) << what;
  for (std::size_t f = 0; f < a.frame_count(); ++f)
    for (std::size_t m = 0; m < a.marker_count(); ++m)
      ASSERT_EQ(a.is_gap(f, m), b.is_gap(f, m)) << what << ": frame " << a.frame_numbers[f] << " " << a.marker_names[m];
  ASSERT_EQ(a.times.size(), b.times.size());
  for (std::size_t f = 0; f < a.times.size(); ++f) ASSERT_NEAR(a.times[f], b.times[f], 1e-9) << what;
}

// Max over measured samples of |lab(a) - lab(b)| per coordinate, in metres.
double max_lab_difference(const mocap::MarkerTrial& a, const mocap::MarkerTrial& b) {
  double worst = 0.0;
  for (std::size_t f = 0; f < a.frame_count(); ++f)
    for (std::size_t m = 0; m < a.marker_count(); ++m)
      if (!a.is_gap(f, m)) worst = std::max(worst, (lab(a, f, m) - lab(b, f, m)).cwiseAbs().maxCoeff());
  return worst;
}

// TSV -> TRC -> C3D -> TSV. Each format's precision: TSV 3 decimals of a millimetre (rounding
// moves a value by at most 0.5 µm), TRC 4 decimals of mm (0.05 µm), C3D 32-bit floats in mm
// (half a float spacing: 61 nm below 2048 mm). A TSV value has 3 decimals, so TRC holds it
// exactly, the C3D float stays within 61 nm of it and the last TSV rounds back to the same
// 3 decimals: the coordinates come back exactly.
void tsv_trc_c3d_tsv(const fs::path& dir, const fs::path& tsv) {
  const fs::path trc = dir / "a.trc", c3d = dir / "a.c3d", back = dir / "back.tsv";
  for (const auto& [in, out] : {std::pair{tsv, trc}, std::pair{trc, c3d}, std::pair{c3d, back}}) {
    const CliResult r = cli(dir, "convert " + in.string() + " " + out.string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("wrote " + out.string()), std::string::npos) << r.out;
  }
  const mocap::MarkerTrial t0 = read(tsv), t1 = read(trc), t2 = read(c3d), t3 = read(back);
  EXPECT_EQ(t1.format, "opensim-trc");
  EXPECT_EQ(t2.format, "c3d");
  EXPECT_EQ(t1.source_units, "mm");
  EXPECT_EQ(t2.source_units, "mm");
  expect_same_layout(t0, t1, "TRC");
  expect_same_layout(t0, t2, "C3D");
  expect_same_layout(t0, t3, "TSV back");
  // The lab's axes are kept: the TRC holds the TSV's +Z-up coordinates as they were, not rotated.
  EXPECT_LE(max_lab_difference(t0, t1), 1e-12);
  double c3d_bound = 0.0;
  for (const auto& p : t0.positions)
    if (p.allFinite()) c3d_bound = std::max(c3d_bound, half_ulp_f32(p.cwiseAbs().maxCoeff() * 1000.0) / 1000.0);
  EXPECT_LE(max_lab_difference(t0, t2), c3d_bound * 1.0000001);
  EXPECT_LE(max_lab_difference(t0, t3), 1e-12);
}

TEST_F(LabFiles, BundledTrialRoundTripsThroughTrcAndC3dBackToTsv) {
  tsv_trc_c3d_tsv(dir, kAbd);
}

TEST_F(LabFiles, GapsAndFrameNumbersSurviveTheRoundTrip) {
  // QTM's newer layout: frames numbered 11-13, a gap as empty fields, as NaN and as 0 0 0.
  const fs::path src = fs::path(RAMENO_TEST_DATA_DIR) / "tsv" / "qtm_frame_time_columns.tsv";
  const fs::path copy = dir / "qtm.tsv";
  fs::copy_file(src, copy);
  tsv_trc_c3d_tsv(dir, copy);
  const mocap::MarkerTrial back = read(dir / "back.tsv");
  ASSERT_EQ(back.frame_count(), 3u);
  EXPECT_EQ(back.frame_numbers.front(), 11);
  EXPECT_TRUE(back.is_gap(1, 0));
  EXPECT_TRUE(back.is_gap(1, 1));
  EXPECT_TRUE(back.is_gap(2, 1));
  // A simulated trial with gaps in several markers.
  const CliResult s = cli(dir, "simulate ABD --frames 300 --gaps 6 --seed 3 --quiet -o " + (dir / "gappy.tsv").string());
  ASSERT_EQ(s.code, 0) << s.err;
  const mocap::MarkerTrial g = read(dir / "gappy.tsv");
  std::size_t gaps = 0;
  for (std::size_t m = 0; m < g.marker_count(); ++m) gaps += mocap::gap_stats(g, m).gap_frames;
  ASSERT_GT(gaps, 30u);
  tsv_trc_c3d_tsv(dir, dir / "gappy.tsv");
}

// C3D -> TRC -> C3D on real files. The TRC rounds to 0.05 µm (4 decimals of mm, 7 of m); storing
// that back as a float moves it by at most half a float spacing: together the bound below.
void real_c3d_round_trip(const fs::path& dir, const fs::path& c3d, const std::string& units, double trc_step_m) {
  const fs::path trc = dir / "real.trc", back = dir / "real.c3d";
  const CliResult a = cli(dir, "convert " + c3d.string() + " " + trc.string());
  ASSERT_EQ(a.code, 0) << a.err;
  const CliResult b = cli(dir, "convert " + trc.string() + " " + back.string());
  ASSERT_EQ(b.code, 0) << b.err;
  const mocap::MarkerTrial t0 = read(c3d), t1 = read(trc), t2 = read(back);
  EXPECT_EQ(t1.source_units, units);
  EXPECT_EQ(t2.source_units, units);
  expect_same_layout(t0, t1, "TRC");
  expect_same_layout(t0, t2, "C3D back");
  const double per_m = units == "mm" ? 1000.0 : 1.0;
  double worst_excess = -1.0;
  for (std::size_t f = 0; f < t0.frame_count(); ++f)
    for (std::size_t m = 0; m < t0.marker_count(); ++m) {
      if (t0.is_gap(f, m)) continue;
      const Eigen::Vector3d p0 = lab(t0, f, m), p1 = lab(t1, f, m), p2 = lab(t2, f, m);
      for (int k = 0; k < 3; ++k) {
        ASSERT_LE(std::abs(p1[k] - p0[k]), 0.5 * trc_step_m * 1.000001) << t0.marker_names[m] << " frame " << f;
        const double bound = 0.5 * trc_step_m + half_ulp_f32(p1[k] * per_m) / per_m;
        worst_excess = std::max(worst_excess, std::abs(p2[k] - p0[k]) - bound * 1.000001);
      }
    }
  EXPECT_LE(worst_excess, 0.0);
}

TEST_F(LabFiles, RealC3dRoundTripsThroughTrc) {
  const fs::path irsst = fs::path(RAMENO_SHARED_DATA_DIR) / "pyomeca-irsst-boxlift" / "markers_analogs.c3d";
  if (!fs::exists(irsst)) GTEST_SKIP() << "real data not present: " << irsst;
  real_c3d_round_trip(dir, irsst, "mm", 1e-7);  // 1e-4 mm
  // Subject prefixes ("boite:gauche_ext") dropped on request.
  const CliResult s = cli(dir, "convert " + irsst.string() + " " + (dir / "stripped.trc").string() + " --strip-prefix");
  ASSERT_EQ(s.code, 0) << s.err;
  const mocap::MarkerTrial t = read(dir / "stripped.trc");
  ASSERT_EQ(t.marker_count(), 51u);
  for (const auto& n : t.marker_names) EXPECT_EQ(n.find(':'), std::string::npos) << n;
  const fs::path ktk = fs::path(RAMENO_SHARED_DATA_DIR) / "ktk-wheelchair-racing" / "kinematics_racing_propulsion.c3d";
  if (fs::exists(ktk)) real_c3d_round_trip(dir, ktk, "m", 1e-7);  // 7 decimals of a metre
}

TEST_F(LabFiles, ConvertRefusesBadTargetsAndOptions) {
  const std::string in = (dir / "in.tsv").string();
  fs::copy_file(kAbd, in);
  const CliResult ext = cli(dir, "convert " + in + " " + (dir / "out.xyz").string());
  EXPECT_EQ(ext.code, 2);
  EXPECT_NE(ext.err.find("unknown extension \".xyz\""), std::string::npos) << ext.err;
  const CliResult same = cli(dir, "convert " + in + " " + in);
  EXPECT_EQ(same.code, 1);
  EXPECT_NE(same.err.find("never writes over its input"), std::string::npos) << same.err;
  const std::string twin = (dir / "." / "in.tsv").string();
  EXPECT_EQ(cli(dir, "convert " + in + " " + twin).code, 1) << "the same file by another path";
  fs::create_symlink(in, dir / "link.tsv");
  EXPECT_EQ(cli(dir, "convert " + (dir / "link.tsv").string() + " " + in).code, 1) << "the same file through a link";
  EXPECT_EQ(slurp(in), slurp(kAbd)) << "the input is untouched";
  const CliResult unknown_in = cli(dir, "convert " + (dir / "nothing.dat").string() + " " + (dir / "o.trc").string());
  EXPECT_EQ(unknown_in.code, 1);
  EXPECT_NE(unknown_in.err.find("nothing.dat"), std::string::npos);
  std::ofstream(dir / "notes.dat") << "hello\n";
  const CliResult what = cli(dir, "convert " + (dir / "notes.dat").string() + " " + (dir / "o.trc").string());
  EXPECT_EQ(what.code, 2);
  EXPECT_NE(what.err.find("cannot tell what"), std::string::npos) << what.err;
  const CliResult units = cli(dir, "convert " + in + " " + (dir / "o.c3d").string() + " --units cm");
  EXPECT_EQ(units.code, 2);
  EXPECT_NE(units.err.find("mm or m"), std::string::npos) << units.err;
  const CliResult nyq = cli(dir, "convert " + in + " " + (dir / "o.trc").string() + " --lowpass 100");
  EXPECT_EQ(nyq.code, 2);
  EXPECT_NE(nyq.err.find("Nyquist"), std::string::npos) << nyq.err;
  EXPECT_EQ(cli(dir, "convert " + in + " " + (dir / "o.trc").string() + " --fill cubic").code, 2);
  EXPECT_EQ(cli(dir, "convert " + in + " " + (dir / "o.trc").string() + " --to xml").code, 2);
  EXPECT_EQ(cli(dir, "convert builtin:model1 " + (dir / "j.xml").string() + " --fill linear").code, 2);
  EXPECT_EQ(cli(dir, "convert builtin:model1 " + (dir / "j.trc").string()).code, 2);
  const CliResult group = cli(dir, "convert " + in + " " + (dir / "o.trc").string() + " --fill rigid --rigid-group vt1,r_hand,nope,r_acromion");
  EXPECT_EQ(group.code, 2);
  EXPECT_NE(group.err.find("\"nope\""), std::string::npos) << group.err;
  EXPECT_FALSE(fs::exists(dir / "o.trc")) << "nothing written after an error";
  // Units: the target's statement; --out-axes x,y,z writes model space (+Y up, OpenSim's).
  const CliResult m = cli(dir, "convert " + in + " " + (dir / "m.trc").string() + " --units m --out-axes x,y,z");
  ASSERT_EQ(m.code, 0) << m.err;
  const mocap::MarkerTrial a = read(in), b = read(dir / "m.trc");
  EXPECT_EQ(b.source_units, "m");
  double worst = 0.0;
  for (std::size_t i = 0; i < a.positions.size(); ++i) worst = std::max(worst, (a.positions[i] - b.positions[i]).cwiseAbs().maxCoeff());
  EXPECT_LE(worst, 0.5e-7 * 1.000001) << "TRC in metres, 7 decimals, read back +Y up";
}

// ---- gap filling ------------------------------------------------------------------------------

struct GapRun {
  std::size_t marker, begin, end;  // frames [begin, end)
};

std::vector<GapRun> gap_runs(const mocap::MarkerTrial& t) {
  std::vector<GapRun> out;
  for (std::size_t m = 0; m < t.marker_count(); ++m)
    for (std::size_t f = 0; f < t.frame_count();) {
      if (!t.is_gap(f, m)) {
        ++f;
        continue;
      }
      std::size_t e = f;
      while (e < t.frame_count() && t.is_gap(e, m)) ++e;
      out.push_back({m, f, e});
      f = e;
    }
  return out;
}

// The samples a fill must fill: gaps of at most max_gap frames with a measured frame on both sides;
// the spline also needs two measured frames on each side within twice its 4-frame window.
std::vector<std::uint8_t> expected_fill(const mocap::MarkerTrial& t, std::size_t max_gap, bool spline = false) {
  std::vector<std::uint8_t> e(t.positions.size(), 0);
  auto seen = [&](std::size_t m, std::size_t b, std::size_t end) {
    std::size_t n = 0;
    for (std::size_t f = b; f < end && f < t.frame_count(); ++f) n += !t.is_gap(f, m);
    return n;
  };
  for (const auto& g : gap_runs(t)) {
    if (g.begin == 0 || g.end == t.frame_count() || g.end - g.begin > max_gap) continue;
    if (spline && (seen(g.marker, g.begin >= 8 ? g.begin - 8 : 0, g.begin) < 2 || seen(g.marker, g.end, g.end + 8) < 2))
      continue;
    for (std::size_t f = g.begin; f < g.end; ++f) e[f * t.marker_count() + g.marker] = 1;
  }
  return e;
}

// residuals.csv's NAME_filled flags as frames x trial markers (0 for markers it does not list).
std::vector<std::uint8_t> flags_of(const Csv& res, const mocap::MarkerTrial& t) {
  std::vector<std::uint8_t> out(t.positions.size(), 0);
  EXPECT_EQ(res.rows.size(), t.frame_count());
  for (std::size_t m = 0; m < t.marker_count(); ++m) {
    if (!res.has(t.marker_names[m] + "_filled")) continue;
    const std::size_t c = res.col(t.marker_names[m] + "_filled");
    for (std::size_t f = 0; f < res.rows.size() && f < t.frame_count(); ++f)
      out[f * t.marker_count() + m] = res.rows[f][c] == 1.0 ? 1 : 0;
  }
  return out;
}

std::size_t count(const std::vector<std::uint8_t>& v) { return static_cast<std::size_t>(std::count(v.begin(), v.end(), 1)); }

// A simulated abduction (no noise, so that the truth is smooth) with gaps, and the same trial
// without them: the same seed gives the same markers, the gaps come from a stream of their own.
class SimulatedGaps : public LabFiles {
 protected:
  fs::path gappy, clean;
  void SetUp() override {
    LabFiles::SetUp();
    gappy = dir / "gappy.tsv";
    clean = dir / "clean.tsv";
    const std::string common = "simulate ABD --frames 400 --noise-mm 0 --seed 2 --quiet ";
    ASSERT_EQ(cli(dir, common + "--gaps 6 -o " + gappy.string()).code, 0);
    ASSERT_EQ(cli(dir, common + "--gaps 0 -o " + clean.string()).code, 0);
  }
};

TEST_F(SimulatedGaps, ConvertFillsExactlyTheShortInnerGapsAndStaysNearTheTruth) {
  const mocap::MarkerTrial g = read(gappy), truth = read(clean);
  const std::size_t max_gap = 20;
  // The trial exercises both sides of --max-gap.
  std::size_t short_gaps = 0, long_gaps = 0;
  for (const auto& r : gap_runs(g)) (r.end - r.begin <= max_gap ? short_gaps : long_gaps)++;
  ASSERT_GE(short_gaps, 1u);
  ASSERT_GE(long_gaps, 1u);
  for (const std::string method : {"linear", "spline"}) {
    const fs::path out = dir / (method + ".tsv");
    const CliResult r = cli(dir, "convert " + gappy.string() + " " + out.string() + " --fill " + method + " --max-gap 20");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("filled " + std::to_string(short_gaps) + " gap"), std::string::npos) << r.out;
    const mocap::MarkerTrial f = read(out);
    const auto want = expected_fill(g, max_gap, method == "spline");
    double worst = 0.0;
    for (std::size_t i = 0; i < f.positions.size(); ++i) {
      const bool was_gap = !g.positions[i].allFinite();
      ASSERT_EQ(f.positions[i].allFinite(), !was_gap || want[i] == 1) << method << " sample " << i;
      if (!was_gap) {
        ASSERT_EQ(f.positions[i], g.positions[i]) << "measured samples are left as they are";
      } else if (want[i]) {
        worst = std::max(worst, (f.positions[i] - truth.positions[i]).norm());
      }
    }
    // Linear interpolation over h seconds errs by at most h^2/8 max|x''| (the remainder of linear
    // interpolation); x'' from second differences of the truth around each gap.
    double bound = 0.0;
    for (const auto& run : gap_runs(g)) {
      if (run.begin == 0 || run.end == g.frame_count() || run.end - run.begin > max_gap) continue;
      const double dt = 1.0 / g.rate_hz, h = static_cast<double>(run.end - run.begin + 1) * dt;
      double acc = 0.0;
      for (std::size_t k = run.begin - 1; k <= run.end; ++k)
        if (k >= 1 && k + 1 < g.frame_count())
          acc = std::max(acc, ((truth.at(k + 1, run.marker) - 2 * truth.at(k, run.marker) + truth.at(k - 1, run.marker)) / (dt * dt)).norm());
      bound = std::max(bound, 1.5 * acc * h * h / 8.0 + 1e-6);  // 1.5: the sampled x'' may miss the peak; 1 µm: TSV rounding
    }
    std::cout << method << ": worst filled-sample error " << worst * 1000 << " mm (linear bound " << bound * 1000 << " mm)\n";
    EXPECT_LE(worst, bound) << method;
    EXPECT_GT(worst, 0.0);
    // The TSV says which trajectories were filled.
    const std::string text = slurp(out);
    EXPECT_NE(text.find("\tMixed"), std::string::npos) << "TRAJECTORY_TYPES: measured and gap-filled samples";
  }
}

TEST_F(SimulatedGaps, SolveFlagsTheFilledSamplesAndCountsThem) {
  const mocap::MarkerTrial g = read(gappy), truth = read(clean);
  const std::string subject = (dir / "gappy.subject.x3d").string();
  const std::string base = "solve --model " + subject + " --quiet -o ";
  const CliResult none = cli(dir, "solve " + gappy.string() + " --model " + subject + " --fill none --quiet -o " + (dir / "none").string());
  ASSERT_EQ(none.code, 0) << none.err;
  const Csv res_none = read_csv(dir / "none" / "residuals.csv");
  EXPECT_FALSE(res_none.has("filled")) << "no filled columns without --fill";
  const auto summary_none = nlohmann::json::parse(slurp(dir / "none" / "summary.json"));
  EXPECT_EQ(summary_none["settings"]["fill"]["method"], "none");
  EXPECT_TRUE(summary_none["settings"]["lowpass"]["cutoff_hz"].is_null());
  EXPECT_EQ(summary_none["filled_samples"], 0);
  // Without filling, a gap leaves the marker out of its frames: its error is empty there.
  for (const auto& run : gap_runs(g)) {
    const std::size_t c = res_none.col(g.marker_names[run.marker] + "_mm");
    for (std::size_t f = run.begin; f < run.end; ++f) EXPECT_TRUE(std::isnan(res_none.rows[f][c]));
  }
  // The same trial without gaps, solved the same way: what complete data gives.
  const CliResult complete = cli(dir, base + (dir / "complete").string() + " " + clean.string() + " --format csv,sites");
  ASSERT_EQ(complete.code, 0) << complete.err;
  const Csv sites_complete = read_csv(dir / "complete" / "sites.csv");
  for (const std::string method : {"linear", "spline"}) {
    const fs::path out = dir / method;
    const CliResult r = cli(dir, base + out.string() + " " + gappy.string() + " --fill " + method + " --max-gap 20 --format csv,sites");
    ASSERT_EQ(r.code, 0) << r.err;
    const Csv res = read_csv(out / "residuals.csv");
    ASSERT_TRUE(res.has("filled"));
    const auto want = expected_fill(g, 20, method == "spline");
    EXPECT_EQ(flags_of(res, g), want) << method;
    const auto summary = nlohmann::json::parse(slurp(out / "summary.json"));
    EXPECT_EQ(summary["settings"]["fill"]["method"], method);
    EXPECT_EQ(summary["settings"]["fill"]["max_gap_frames"], 20);
    EXPECT_EQ(summary["settings"]["fill"]["frames_filled"], count(want));
    EXPECT_EQ(summary["filled_samples"], count(want));
    std::size_t per_marker_sum = 0;
    for (std::size_t m = 0; m < g.marker_count(); ++m) {
      std::size_t n = 0;
      for (std::size_t f = 0; f < g.frame_count(); ++f) n += want[f * g.marker_count() + m];
      EXPECT_EQ(summary["markers"][g.marker_names[m]]["filled_frames"], n) << g.marker_names[m];
      per_marker_sum += n;
    }
    EXPECT_EQ(per_marker_sum, count(want));
    // Per frame, the `filled` column counts the flags.
    for (std::size_t f = 0; f < res.rows.size(); ++f) {
      std::size_t n = 0;
      for (std::size_t m = 0; m < g.marker_count(); ++m) n += want[f * g.marker_count() + m];
      ASSERT_EQ(res.rows[f][res.col("filled")], static_cast<double>(n));
    }
    // The filled samples are used: their marker errors are reported, and the model (the
    // simulated subject itself) reaches them about as well as the measured ones.
    double filled_max = 0.0, measured_max = 0.0;
    for (std::size_t m = 0; m < g.marker_count(); ++m) {
      const std::size_t c = res.col(g.marker_names[m] + "_mm");
      for (std::size_t f = 0; f < g.frame_count(); ++f) {
        const double e = res.rows[f][c];
        if (want[f * g.marker_count() + m]) {
          ASSERT_FALSE(std::isnan(e)) << method;
          filled_max = std::max(filled_max, e);
        } else if (!g.is_gap(f, m)) {
          measured_max = std::max(measured_max, e);
        } else {
          ASSERT_TRUE(std::isnan(e)) << "a gap left open is not used";
        }
      }
    }
    std::cout << method << ": solve marker error max " << filled_max << " mm on filled samples, " << measured_max
              << " mm on measured ones\n";
    EXPECT_LE(filled_max, measured_max + 10.0) << method;
    // Against the truth: where the model put each filled marker's Site (sites.csv, lab axes) is
    // about as far from the true marker as when the same trial is solved without gaps.
    const Csv sites = read_csv(out / "sites.csv");
    double fill_vs_truth = 0.0, complete_vs_truth = 0.0;
    for (std::size_t m = 0; m < g.marker_count(); ++m) {
      const std::string& name = g.marker_names[m];
      const std::size_t cx = sites.col(name + ".x"), cxc = sites_complete.col(name + ".x");
      for (std::size_t f = 0; f < g.frame_count(); ++f) {
        if (!want[f * g.marker_count() + m]) continue;
        const Eigen::Vector3d p(sites.rows[f][cx], sites.rows[f][cx + 1], sites.rows[f][cx + 2]);
        const Eigen::Vector3d pc(sites_complete.rows[f][cxc], sites_complete.rows[f][cxc + 1], sites_complete.rows[f][cxc + 2]);
        fill_vs_truth = std::max(fill_vs_truth, (p - lab(truth, f, m)).norm());
        complete_vs_truth = std::max(complete_vs_truth, (pc - lab(truth, f, m)).norm());
      }
    }
    std::cout << method << ": on the filled samples the model's Sites are within " << fill_vs_truth * 1000
              << " mm of the true markers (" << complete_vs_truth * 1000 << " mm solving the trial without gaps)\n";
    EXPECT_LE(fill_vs_truth, complete_vs_truth + 0.005) << method;
  }
}

// ---- rigid fill, on a rigid cluster of four markers on the humerus -----------------------------

// The default humanoid moved by forward kinematics (abduction, walk, turn), noise-free: the four
// humerus markers move exactly rigidly. Gaps: r_elbow_lat at the first frames (never filled: no
// frame before it), 6 frames inside (filled), 30 frames inside (longer than --max-gap 10);
// r_deltoid 4 frames inside the long r_elbow_lat gap (only two donors seen: rigid cannot, linear
// can); r_elbow_med at the last frames (never filled: no frame after it).
struct RigidTrial {
  mocap::MarkerTrial truth, gappy;
};

RigidTrial rigid_trial(const fs::path& dir) {
  const model::Skeleton s = io::read_hanim(kModel).value();
  const anatomy::DofModel dm = anatomy::default_dof_model(s);
  const std::vector<std::string> names = {"r_pelvis", "l_pelvis", "sacrum_cra", "vt1", "r_acromion",
                                          "r_deltoid", "r_elbow_lat", "r_elbow_med", "r_glenohumeral_site"};
  const auto t = clitest::fk_trial(s, dm, names, 80, 100,
                                   [&](double u, std::vector<double>& q, Eigen::Vector3d& root, Eigen::Quaterniond& turn) {
                                     clitest::dof_angle(s, dm, q, "r_shoulder", "z") = -1.4 * std::sin(std::numbers::pi * u);
                                     clitest::dof_angle(s, dm, q, "r_shoulder", "y") = 0.5 * u;
                                     root = Eigen::Vector3d(0.2 * u, 0.0, 0.4 - u);
                                     turn = Eigen::AngleAxisd(0.5 * u, Eigen::Vector3d::UnitY());
                                   });
  RigidTrial r{t, t};
  auto cut = [&](std::size_t m, std::size_t b, std::size_t e) {
    for (std::size_t f = b; f < e; ++f) r.gappy.at(f, m) = mocap::MarkerTrial::gap();
  };
  cut(6, 0, 5);
  cut(6, 20, 26);
  cut(6, 40, 70);
  cut(5, 50, 54);
  cut(7, 76, 80);
  EXPECT_TRUE(io::write_qualisys_tsv((dir / "rigid.tsv").string(), r.gappy).ok());
  EXPECT_TRUE(io::write_qualisys_tsv((dir / "rigid-truth.tsv").string(), r.truth).ok());
  // The thesis's set plus the glenohumeral centre, so that four markers ride on the humerus.
  std::ofstream(dir / "set.json") << R"({ "format": "rameno-markerset", "version": 1, "name": "cluster", "markers": [
    { "name": "r_pelvis", "role": "root" }, { "name": "l_pelvis", "role": "root" }, { "name": "sacrum_cra", "role": "root" },
    { "name": "vt1" }, { "name": "r_acromion" }, { "name": "r_deltoid" }, { "name": "r_elbow_lat" },
    { "name": "r_elbow_med" }, { "name": "r_glenohumeral_site" } ] })";
  return r;
}

std::vector<std::uint8_t> mask(const mocap::MarkerTrial& t, std::initializer_list<std::array<std::size_t, 3>> runs) {
  std::vector<std::uint8_t> v(t.positions.size(), 0);
  for (const auto& [m, b, e] : runs)
    for (std::size_t f = b; f < e; ++f) v[f * t.marker_count() + m] = 1;
  return v;
}

TEST_F(LabFiles, RigidFillUsesTheSegmentsDonorsAndNeverExtrapolates) {
  const RigidTrial rt = rigid_trial(dir);
  const mocap::MarkerTrial& t = rt.gappy;
  const std::string trial = (dir / "rigid.tsv").string(), set = (dir / "set.json").string();
  // convert --fill rigid with the cluster named: only the 6-frame gap of r_elbow_lat is filled
  // (r_deltoid's gap sees two donors), and exactly, as the cluster is rigid.
  const CliResult c = cli(dir, "convert " + trial + " " + (dir / "filled.tsv").string() +
                                   " --fill rigid --rigid-group r_deltoid,r_elbow_lat,r_elbow_med,r_glenohumeral_site");
  ASSERT_EQ(c.code, 0) << c.err;
  const mocap::MarkerTrial f = read(dir / "filled.tsv");
  const auto want_rigid = mask(t, {{6, 20, 26}});
  double worst = 0.0;
  for (std::size_t i = 0; i < f.positions.size(); ++i) {
    ASSERT_EQ(f.positions[i].allFinite(), t.positions[i].allFinite() || want_rigid[i]) << i;
    if (want_rigid[i]) worst = std::max(worst, (f.positions[i] - rt.truth.positions[i]).norm());
  }
  EXPECT_LE(worst, 0.02e-3) << "rigid fill of a rigid cluster is exact but for the TSV's 1 µm rounding";
  // solve --fill rigid: the groups come from the marker set (markers on Sites of one joint).
  const CliResult s = cli(dir, "solve " + trial + " --markers " + set + " --fill rigid --tolerance 0.001 --quiet -o " +
                                   (dir / "rigid").string());
  ASSERT_EQ(s.code, 0) << s.err;
  const Csv res = read_csv(dir / "rigid" / "residuals.csv");
  EXPECT_EQ(flags_of(res, t), want_rigid);
  const auto sum = nlohmann::json::parse(slurp(dir / "rigid" / "summary.json"));
  const auto& fill = sum["settings"]["fill"];
  EXPECT_EQ(fill["method"], "rigid");
  nlohmann::json groups = nlohmann::json::array();
  groups.push_back(std::vector<std::string>{"r_deltoid", "r_elbow_lat", "r_elbow_med", "r_glenohumeral_site"});
  EXPECT_EQ(fill["rigid_groups"], groups);
  EXPECT_EQ(fill["gaps_filled"], 1);
  EXPECT_EQ(fill["gaps_at_ends"], 2);
  EXPECT_EQ(fill["gaps_too_long"], 1);
  EXPECT_EQ(fill["gaps_unsupported"], 1);
  EXPECT_EQ(fill["per_marker"]["r_elbow_lat"]["frames_filled"], 6);
  EXPECT_EQ(sum["markers"]["r_elbow_lat"]["filled_frames"], 6);
  // The solve reaches the filled samples as it reaches measured ones.
  const std::size_t c_el = res.col("r_elbow_lat_mm");
  double filled_max = 0.0, measured_max = 0.0;
  for (std::size_t fr = 0; fr < t.frame_count(); ++fr) {
    const double e = res.rows[fr][c_el];
    if (want_rigid[fr * t.marker_count() + 6]) filled_max = std::max(filled_max, e);
    else if (!t.is_gap(fr, 6)) measured_max = std::max(measured_max, e);
  }
  EXPECT_LE(filled_max, measured_max + 0.1);
  // linear fills r_deltoid's gap too, still nothing at the ends nor past --max-gap.
  const CliResult l = cli(dir, "solve " + trial + " --markers " + set + " --fill linear --quiet -o " + (dir / "linear").string());
  ASSERT_EQ(l.code, 0) << l.err;
  EXPECT_EQ(flags_of(read_csv(dir / "linear" / "residuals.csv"), t), mask(t, {{6, 20, 26}, {5, 50, 54}}));
  // The thesis's set has no segment with four markers: rigid warns and fills nothing.
  const CliResult th = cli(dir, "solve " + trial + " --fill rigid -o " + (dir / "thesis").string());
  ASSERT_EQ(th.code, 0) << th.err;
  EXPECT_NE(th.err.find("no segment carries four or more markers"), std::string::npos) << th.err;
  EXPECT_EQ(count(flags_of(read_csv(dir / "thesis" / "residuals.csv"), t)), 0u);
}

// ---- low-pass filtering ---------------------------------------------------------------------

// |H(f)| of rameno's zero-lag filter: a 2nd-order Butterworth run forward and backward with its
// cut-off corrected for the two passes (Winter 2009 §3.4.4): 1 / (1 + (Ω/Ωc)^4), Ω = tan(πf/fs),
// Ωc = tan(π fc/fs) / (√2 − 1)^(1/4).
double butterworth_gain(double f, double fc, double fs) {
  const double wc = std::tan(std::numbers::pi * fc / fs) / std::pow(std::sqrt(2.0) - 1.0, 0.25);
  return 1.0 / (1.0 + std::pow(std::tan(std::numbers::pi * f / fs) / wc, 4));
}

// Amplitude of the f Hz component of x over frames [b, e) (least squares on sin and cos).
double amplitude(const std::vector<double>& x, std::size_t b, std::size_t e, double f, double fs) {
  double ss = 0, sc = 0, cc = 0, xs = 0, xc = 0;
  for (std::size_t k = b; k < e; ++k) {
    const double t = static_cast<double>(k) / fs, s = std::sin(2 * std::numbers::pi * f * t),
                 c = std::cos(2 * std::numbers::pi * f * t);
    ss += s * s, sc += s * c, cc += c * c, xs += x[k] * s, xc += x[k] * c;
  }
  const double det = ss * cc - sc * sc, a = (xs * cc - xc * sc) / det, bb = (xc * ss - xs * sc) / det;
  return std::hypot(a, bb);
}

TEST_F(LabFiles, LowpassAttenuatesAsTheButterworthResponseSays) {
  // One marker: 40 mm at 2 Hz + 10 mm at 6 Hz + 10 mm at 15 Hz + 1 mm of white noise in lab X,
  // with a 10-frame gap in the middle; 200 Hz, 2400 frames. Cut-off 6 Hz.
  const double fs = 200.0, fc = 6.0;
  const std::size_t n = 2400, gap_b = 1195, gap_e = 1205;
  mocap::MarkerTrial t;
  t.rate_hz = fs;
  t.marker_names = {"M", "still"};
  t.resize(n, 2);
  t.lab_axes = mocap::LabAxes::z_up();
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 1e-3);
  const double f1 = 2, f2 = 6, f3 = 15;
  for (std::size_t k = 0; k < n; ++k) {
    const double s = static_cast<double>(k) / fs;
    const double x = 0.04 * std::sin(2 * std::numbers::pi * f1 * s) + 0.01 * std::sin(2 * std::numbers::pi * f2 * s) +
                     0.01 * std::sin(2 * std::numbers::pi * f3 * s) + noise(rng);
    t.at(k, 0) = t.lab_axes.to_model(Eigen::Vector3d(x, 0.2, 1.0));
    t.at(k, 1) = t.lab_axes.to_model(Eigen::Vector3d(0.5, 0.5, 0.5));
    if (k >= gap_b && k < gap_e) t.at(k, 0) = mocap::MarkerTrial::gap();
  }
  const fs::path in = dir / "sine.tsv", out = dir / "filtered.trc";
  ASSERT_TRUE(io::write_qualisys_tsv(in.string(), t).ok());
  const CliResult r = cli(dir, "convert " + in.string() + " " + out.string() + " --lowpass 6");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("low-pass 6 Hz"), std::string::npos) << r.out;
  const mocap::MarkerTrial raw = read(in), y = read(out);
  // The gap stays a gap (no filling asked), the constant marker stays where it was.
  for (std::size_t k = 0; k < n; ++k) {
    ASSERT_EQ(y.is_gap(k, 0), k >= gap_b && k < gap_e);
    ASSERT_LE((lab(y, k, 1) - lab(raw, k, 1)).norm(), 1e-9);
  }
  std::vector<double> xin(n, 0.0), xout(n, 0.0);
  for (std::size_t k = 0; k < n; ++k)
    if (!raw.is_gap(k, 0)) xin[k] = lab(raw, k, 0).x(), xout[k] = lab(y, k, 0).x();
  // Each segment between gaps is filtered on its own; away from its ends (0.5 s) the
  // components come out scaled by |H|. The least-squares amplitude of 1 mm white noise over
  // ~1000 frames is uncertain by ~0.05 mm, hence the tolerance.
  for (const auto& [b, e] : {std::pair<std::size_t, std::size_t>{100, gap_b - 100}, {gap_e + 100, n - 100}}) {
    for (const auto& [f, a0] : {std::pair{f1, 0.04}, std::pair{f2, 0.01}, std::pair{f3, 0.01}}) {
      const double measured_in = amplitude(xin, b, e, f, fs), measured_out = amplitude(xout, b, e, f, fs);
      EXPECT_NEAR(measured_in, a0, 2e-4) << f << " Hz in";
      EXPECT_NEAR(measured_out, a0 * butterworth_gain(f, fc, fs), 2e-4) << f << " Hz, frames " << b << "-" << e;
    }
  }
  EXPECT_NEAR(butterworth_gain(fc, fc, fs), std::sqrt(0.5), 1e-12) << "-3 dB at the cut-off";
  // The noise above the cut-off is removed: the residual against the filtered clean signal.
  double sq_in = 0, sq_out = 0;
  std::size_t cnt = 0;
  for (std::size_t k = 100; k + 100 < n; ++k) {
    if (k + 100 > gap_b && k < gap_e + 100) continue;
    const double s = static_cast<double>(k) / fs;
    const double ideal = 0.04 * butterworth_gain(f1, fc, fs) * std::sin(2 * std::numbers::pi * f1 * s) +
                         0.01 * butterworth_gain(f2, fc, fs) * std::sin(2 * std::numbers::pi * f2 * s) +
                         0.01 * butterworth_gain(f3, fc, fs) * std::sin(2 * std::numbers::pi * f3 * s);
    sq_out += (xout[k] - ideal) * (xout[k] - ideal);
    const double clean = 0.04 * std::sin(2 * std::numbers::pi * f1 * s) + 0.01 * std::sin(2 * std::numbers::pi * f2 * s) +
                         0.01 * std::sin(2 * std::numbers::pi * f3 * s);
    sq_in += (xin[k] - clean) * (xin[k] - clean);
    ++cnt;
  }
  const double rms_in = std::sqrt(sq_in / static_cast<double>(cnt)), rms_out = std::sqrt(sq_out / static_cast<double>(cnt));
  // White noise of 1 mm passes with the noise bandwidth of |H|^2, ∫ df / (1 + (f/fc)^4)^2 =
  // (3π / (8√2)) fc ≈ 0.833 fc (the bilinear warping is negligible at 6 of 200 Hz): its RMS becomes
  // 1 mm · sqrt(2 · 0.833 fc / fs) ≈ 0.224 mm.
  EXPECT_NEAR(rms_in, 1e-3, 0.1e-3);
  EXPECT_NEAR(rms_out, 1e-3 * std::sqrt(2.0 * 3.0 * std::numbers::pi / (8.0 * std::sqrt(2.0)) * fc / fs), 0.04e-3);
  // With --fill linear the gap is filled first and the filter runs over the whole trial.
  const CliResult rf = cli(dir, "convert " + in.string() + " " + (dir / "ff.trc").string() + " --lowpass 6 --fill linear --max-gap 10");
  ASSERT_EQ(rf.code, 0) << rf.err;
  const mocap::MarkerTrial yf = read(dir / "ff.trc");
  for (std::size_t k = 0; k < n; ++k) ASSERT_FALSE(yf.is_gap(k, 0));
}

}  // namespace
