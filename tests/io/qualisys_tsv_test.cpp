#include "rameno/io/qualisys_tsv.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <set>

namespace rameno::io {
namespace {

namespace fs = std::filesystem;
using mocap::LabAxes;
using mocap::MarkerTrial;
using ::testing::HasSubstr;

const std::string kData = RAMENO_TEST_DATA_DIR "/tsv/";
const std::string kShared = RAMENO_SHARED_DATA_DIR "/imusim-qtm-tsv-cmu-bvh/";

std::string slurp(const std::string& path) {
  auto r = read_file_bytes(path);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().to_string());
  return r.ok() ? *r : std::string();
}

void expect_point(const MarkerTrial& t, std::size_t f, std::size_t m, double x, double y, double z) {
  ASSERT_FALSE(t.is_gap(f, m)) << "frame " << f << " marker " << m;
  EXPECT_DOUBLE_EQ(t.at(f, m).x(), x) << "frame " << f << " marker " << m;
  EXPECT_DOUBLE_EQ(t.at(f, m).y(), y) << "frame " << f << " marker " << m;
  EXPECT_DOUBLE_EQ(t.at(f, m).z(), z) << "frame " << f << " marker " << m;
}

// ---- reading the layouts ------------------------------------------------------------------------

TEST(QualisysTsv, Reads2005LayoutWithSpacesInNamesAndZeroGaps) {
  std::vector<Warning> warnings;
  auto r = read_qualisys_tsv(kData + "qtm2005_spaces_zero_gaps.tsv", {}, &warnings);
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  const MarkerTrial& t = *r;
  EXPECT_TRUE(warnings.empty());
  EXPECT_EQ(t.format, "qualisys-tsv");
  EXPECT_EQ(t.source_units, "mm");
  EXPECT_EQ(t.lab_axes, LabAxes::z_up());
  EXPECT_EQ(t.marker_names, (std::vector<std::string>{"r_acromion", "Knee Hinge", "Upper Leg IMU - 1"}));
  EXPECT_EQ(t.rate_hz, 200.0);
  ASSERT_EQ(t.frame_count(), 4u);
  EXPECT_EQ(t.frame_numbers, (std::vector<std::int64_t>{1, 2, 3, 4}));
  EXPECT_EQ(t.times, (std::vector<double>{0.0, 1.0 / 200, 2.0 / 200, 3.0 / 200}));
  // Lab (x, y, z) mm -> model (x, z, -y) m (SPEC §2 default for +Z-up labs).
  expect_point(t, 0, 0, 0.100, 0.300, -0.200);
  expect_point(t, 0, 1, -0.0015, 1.000, -0.00025);
  EXPECT_TRUE(t.is_gap(0, 2));  // 0 0 0
  EXPECT_TRUE(t.is_gap(1, 1));
  expect_point(t, 1, 2, 0.010, 0.030, -0.020);
  expect_point(t, 3, 0, 0.103, 0.303, -0.203);
  expect_point(t, 3, 1, 0.0, 0.0, -0.005);  // (0, 5, 0): only an exact zero point is a gap
  EXPECT_EQ(t.metadata.at("NO_OF_CAMERAS"), "6");
  EXPECT_EQ(t.metadata.at("TIME_STAMP"), "2005-12-15, 14:34:11");
  EXPECT_EQ(t.metadata.count("MARKER_NAMES"), 0u);
}

TEST(QualisysTsv, ZeroIsGapCanBeTurnedOff) {
  MarkerReadOptions o;
  o.zero_is_gap = false;
  auto r = read_qualisys_tsv(kData + "qtm2005_spaces_zero_gaps.tsv", o);
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  expect_point(*r, 0, 2, 0.0, 0.0, 0.0);
  expect_point(*r, 1, 1, 0.0, 0.0, 0.0);
}

TEST(QualisysTsv, LabAxesAreConfigurable) {
  MarkerReadOptions o;
  o.axes = LabAxes::y_up();
  auto r = read_qualisys_tsv(kData + "qtm2005_spaces_zero_gaps.tsv", o);
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  EXPECT_EQ(r->lab_axes, LabAxes::y_up());
  expect_point(*r, 0, 0, 0.100, 0.200, 0.300);
  // A cyclic permutation is a proper rotation: model = (z_lab, x_lab, y_lab).
  o.axes = LabAxes::parse("z,x,y");
  ASSERT_TRUE(o.axes.has_value());
  r = read_qualisys_tsv(kData + "qtm2005_spaces_zero_gaps.tsv", o);
  ASSERT_TRUE(r.ok());
  expect_point(*r, 0, 0, 0.300, 0.100, 0.200);
}

TEST(QualisysTsv, ReadsFrameAndTimeColumnsWithColumnHeader) {
  std::vector<Warning> warnings;
  auto r = read_qualisys_tsv(kData + "qtm_frame_time_columns.tsv", {}, &warnings);
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  const MarkerTrial& t = *r;
  EXPECT_TRUE(warnings.empty()) << warnings.front().to_string();
  EXPECT_EQ(t.marker_names, (std::vector<std::string>{"r_elbow_lat", "r_elbow_med"}));
  EXPECT_EQ(t.rate_hz, 100.0);
  EXPECT_EQ(t.frame_numbers, (std::vector<std::int64_t>{11, 12, 13}));
  EXPECT_EQ(t.times, (std::vector<double>{0.1, 0.11, 0.12}));
  expect_point(t, 0, 0, 0.250125, 1.2, 0.0805);
  expect_point(t, 0, 1, 0.230, 1.190, 0.040);
  EXPECT_TRUE(t.is_gap(1, 0));  // empty fields
  EXPECT_TRUE(t.is_gap(1, 1));  // NaN
  expect_point(t, 2, 0, 0.252125, 1.202, 0.0825);
  EXPECT_TRUE(t.is_gap(2, 1));  // 0 0 0
  EXPECT_EQ(t.metadata.at("TRAJECTORY_TYPES"), "Measured\tGap-filled");
  EXPECT_EQ(t.metadata.at("TIME_STAMP"), "2021-03-04, 10:39:38.777\t406646.66137317");
}

TEST(QualisysTsv, ReadsFrameAndTimeColumnsWithoutColumnHeaderAndReportsPartialPoints) {
  std::vector<Warning> warnings;
  auto r = read_qualisys_tsv(kData + "frame_time_without_column_header.tsv", {}, &warnings);
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  const MarkerTrial& t = *r;
  EXPECT_EQ(t.marker_names, std::vector<std::string>{"r_hand"});  // trailing tab dropped
  EXPECT_EQ(t.frame_numbers, (std::vector<std::int64_t>{1, 2}));
  EXPECT_EQ(t.times, (std::vector<double>{0.0, 0.02}));
  expect_point(t, 0, 0, 0.001, 0.003, -0.002);
  EXPECT_TRUE(t.is_gap(1, 0));  // "4.000<tab><tab>6.000": Y missing
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0].line, 15u);
  EXPECT_THAT(warnings[0].message, HasSubstr("r_hand"));
  EXPECT_THAT(warnings[0].message, HasSubstr("only some of X, Y, Z"));
  EXPECT_EQ(t.metadata.at("FILE_VERSION"), "2.0.0");
  EXPECT_EQ(t.metadata.at("EVENT"), "start\t1\t0.000\nstop\t2\t0.020");
}

const char* kSmallHeader =
    "NO_OF_FRAMES\t2\nNO_OF_CAMERAS\t1\nNO_OF_MARKERS\t1\nFREQUENCY\t10\nNO_OF_ANALOG\t0\n"
    "ANALOG_FREQUENCY\t0\nDESCRIPTION\t--\nTIME_STAMP\t--\nDATA_INCLUDED\t3D\nMARKER_NAMES\tm\n";

TEST(QualisysTsv, SkipsUnknownColumnsWithAWarning) {
  const std::string text = std::string(kSmallHeader) +
                           "Frame\tTime\tSMPTE\tm X\tm Y\tm Z\n"
                           "1\t0.0\t00:00:00:00\t1\t2\t3\n"
                           "2\t0.1\t00:00:00:01\t4\t5\t6\n";
  std::vector<Warning> warnings;
  auto r = parse_qualisys_tsv(text, "mem.tsv", {}, &warnings);
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  expect_point(*r, 1, 0, 0.004, 0.006, -0.005);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0].line, 11u);
  EXPECT_THAT(warnings[0].message, HasSubstr("\"SMPTE\""));
}

TEST(QualisysTsv, AcceptsCrOnlyLineEndsAndAByteOrderMark) {
  std::string text = "\xEF\xBB\xBF" + std::string(kSmallHeader) + "1\t2\t3\n4\t5\t6\n";
  for (char& c : text)
    if (c == '\n') c = '\r';
  auto r = parse_qualisys_tsv(text, "cr.tsv");
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  ASSERT_EQ(r->frame_count(), 2u);
  expect_point(*r, 1, 0, 0.004, 0.006, -0.005);
}

TEST(QualisysTsv, FewerRowsThanDeclaredIsAWarning) {
  const std::string text = std::string(kSmallHeader) + "1\t2\t3\n";
  std::vector<Warning> warnings;
  auto r = parse_qualisys_tsv(text, "short.tsv", {}, &warnings);
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  EXPECT_EQ(r->frame_count(), 1u);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0].file, "short.tsv");
  EXPECT_EQ(warnings[0].line, 11u);
  EXPECT_THAT(warnings[0].message, HasSubstr("declares 2 frames but the file has 1 complete data line"));
}

TEST(QualisysTsv, HugeDeclaredFrameCountAllocatesOnlyWhatTheFileHolds) {
  std::string text = kSmallHeader;
  text.replace(text.find("NO_OF_FRAMES\t2"), 14, "NO_OF_FRAMES\t1000000000000000");
  text += "1\t2\t3\n4\t5\t6\n";
  std::vector<Warning> warnings;
  auto r = parse_qualisys_tsv(text, "huge.tsv", {}, &warnings);
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  EXPECT_EQ(r->frame_count(), 2u);
  // Reservations are bounded by the file's size (a few hundred bytes), not by the header.
  EXPECT_LE(r->positions.capacity(), text.size());
  EXPECT_LE(r->frame_numbers.capacity(), text.size());
  EXPECT_EQ(warnings.size(), 1u);
}

TEST(QualisysTsv, ExternalTimebaseTakesTheRateFromTheTimeColumn) {
  std::string text = kSmallHeader;
  text.replace(text.find("FREQUENCY\t10"), 12, "FREQUENCY\tEXT");
  text.replace(text.find("NO_OF_FRAMES\t2"), 14, "NO_OF_FRAMES\t3");
  text += "Frame\tTime\tm X\tm Y\tm Z\n1\t0.00\t1\t2\t3\n2\t0.02\t1\t2\t3\n3\t0.04\t1\t2\t3\n";
  auto r = parse_qualisys_tsv(text, "ext.tsv");
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  EXPECT_NEAR(r->rate_hz, 50.0, 1e-9);
  MarkerReadOptions o;
  o.rate_hz = 48.0;
  r = parse_qualisys_tsv(text, "ext.tsv", o);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->rate_hz, 48.0);
}

TEST(QualisysTsv, MissingFileIsAnErrorNamingIt) {
  auto r = read_qualisys_tsv(kData + "no_such_file.tsv");
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error().to_string(), HasSubstr("no_such_file.tsv"));
}

// ---- the real QTM exports (GPL-3: read from the shared folder, never copied) --------------------

TEST(QualisysTsvRealFiles, Stand3D) {
  const std::string path = kShared + "stand_3D.tsv";
  if (!fs::exists(path)) GTEST_SKIP() << "real QTM export absent: " << path << " (shared data folder not present)";
  std::vector<Warning> warnings;
  auto r = read_qualisys_tsv(path, {}, &warnings);
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  const MarkerTrial& t = *r;
  EXPECT_TRUE(warnings.empty());
  EXPECT_EQ(t.frame_count(), 513u);
  EXPECT_EQ(t.marker_count(), 14u);
  EXPECT_EQ(t.rate_hz, 256.0);
  EXPECT_EQ(t.marker_names[2], "Knee Hinge");
  EXPECT_EQ(t.marker_names[13], "Lower Leg IMU - 3");
  EXPECT_DOUBLE_EQ(t.times.back(), 512.0 / 256.0);
  // First data line: Hip at lab (-804.935, 123.585, -978.146) mm.
  expect_point(t, 0, 0, -0.804935, -0.978146, -0.123585);
  // Last data line, last marker ("Lower Leg IMU - 3") at lab (-764.480, 257.803, -189.281) mm.
  expect_point(t, 512, 13, -0.764480, -0.189281, -0.257803);
  for (std::size_t f = 0; f < t.frame_count(); ++f)
    for (std::size_t m = 0; m < t.marker_count(); ++m) ASSERT_FALSE(t.is_gap(f, m));
  EXPECT_EQ(t.metadata.at("TIME_STAMP"), "2010-10-13, 17:05:42\t112096.15739514");
}

TEST(QualisysTsvRealFiles, Swing3DHasNaNGaps) {
  const std::string path = kShared + "swing_3D.tsv";
  if (!fs::exists(path)) GTEST_SKIP() << "real QTM export absent: " << path << " (shared data folder not present)";
  auto r = read_qualisys_tsv(path);
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  EXPECT_EQ(r->frame_count(), 904u);
  EXPECT_EQ(r->marker_count(), 14u);
  // Line 908 of the file (data line 898) writes NaN for marker 9, "Foot IMU - 1".
  EXPECT_EQ(r->marker_names[8], "Foot IMU - 1");
  EXPECT_TRUE(r->is_gap(897, 8));
  EXPECT_FALSE(r->is_gap(897, 7));
  std::size_t gaps = 0;
  for (std::size_t f = 0; f < r->frame_count(); ++f)
    for (std::size_t m = 0; m < r->marker_count(); ++m) gaps += r->is_gap(f, m) ? 1 : 0;
  EXPECT_GT(gaps, 0u);
}

// The writer reproduces a QTM 2005-layout export byte for byte: same header values, same 3-decimal
// millimetres, same axes (the inverse of the reader's mapping), CRLF.
TEST(QualisysTsvRealFiles, WriterReproducesStand3DExactly) {
  const std::string path = kShared + "stand_3D.tsv";
  if (!fs::exists(path)) GTEST_SKIP() << "real QTM export absent: " << path << " (shared data folder not present)";
  auto r = read_qualisys_tsv(path);
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  TsvWriteOptions o;
  o.crlf = true;
  EXPECT_EQ(format_qualisys_tsv(*r, o), slurp(path));
}

// ---- writing ------------------------------------------------------------------------------------

TEST(QualisysTsvWriter, ReproducesTheHandWrittenFixtureExactly) {
  const std::string path = kData + "qtm2005_spaces_zero_gaps.tsv";
  auto r = read_qualisys_tsv(path);
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  TsvWriteOptions o;
  o.crlf = true;
  EXPECT_EQ(format_qualisys_tsv(*r, o), slurp(path));
}

/// A trial with reproducible pseudo-random positions (metres, model space) and some gaps.
MarkerTrial synthetic(std::size_t frames, std::size_t markers, double rate, unsigned seed) {
  MarkerTrial t;
  t.format = "synthetic";
  t.rate_hz = rate;
  for (std::size_t m = 0; m < markers; ++m) t.marker_names.push_back("marker " + std::to_string(m));
  t.resize(frames, markers);
  t.lab_axes = LabAxes::z_up();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pos(-2.0, 2.0);
  std::uniform_int_distribution<int> gap(0, 9);
  for (std::size_t f = 0; f < frames; ++f)
    for (std::size_t m = 0; m < markers; ++m)
      if (gap(rng) != 0) t.at(f, m) = Eigen::Vector3d(pos(rng), pos(rng), pos(rng));
  return t;
}

void expect_same_within(const MarkerTrial& a, const MarkerTrial& b, double tol_m) {
  ASSERT_EQ(a.marker_names, b.marker_names);
  ASSERT_EQ(a.frame_count(), b.frame_count());
  for (std::size_t f = 0; f < a.frame_count(); ++f)
    for (std::size_t m = 0; m < a.marker_count(); ++m) {
      ASSERT_EQ(a.is_gap(f, m), b.is_gap(f, m)) << "frame " << f << " marker " << m;
      if (!a.is_gap(f, m)) {
        ASSERT_LE((a.at(f, m) - b.at(f, m)).cwiseAbs().maxCoeff(), tol_m) << "frame " << f << " marker " << m;
      }
    }
}

TEST(QualisysTsvWriter, RoundTrip2005LayoutToTheWrittenPrecision) {
  const MarkerTrial t = synthetic(50, 4, 200.0, 7);
  for (int decimals : {0, 3, 6}) {
    TsvWriteOptions o;
    o.decimals = decimals;
    const std::string text = format_qualisys_tsv(t, o);
    std::vector<Warning> warnings;
    auto back = parse_qualisys_tsv(text, "roundtrip.tsv", {}, &warnings);
    ASSERT_TRUE(back.ok()) << back.error().to_string();
    EXPECT_TRUE(warnings.empty());
    EXPECT_EQ(back->rate_hz, t.rate_hz);
    EXPECT_EQ(back->frame_numbers, t.frame_numbers);
    EXPECT_EQ(back->times, t.times);
    // Half a unit of the last written digit, in metres, plus the rounding of mm <-> m.
    expect_same_within(t, *back, 0.5e-3 * std::pow(10.0, -decimals) + 1e-12);
  }
}

TEST(QualisysTsvWriter, RoundTripFrameTimeLayoutWithEmptyGaps) {
  MarkerTrial t = synthetic(30, 3, 256.0, 11);
  for (std::size_t f = 0; f < t.frame_count(); ++f) t.frame_numbers[f] = 101 + static_cast<std::int64_t>(f);
  t.at(5, 2) = Eigen::Vector3d(0.1, 0.2, 0.3);
  t.at(6, 2) = Eigen::Vector3d(0.1, 0.2, 0.4);
  t.filled.assign(t.positions.size(), 0);
  for (std::size_t f = 0; f < t.frame_count(); ++f)
    if (!t.is_gap(f, 1)) t.filled[f * 3 + 1] = 1;  // marker 1: every present frame filled
  t.filled[5 * 3 + 2] = 1;                         // marker 2: one of its frames filled
  TsvWriteOptions o;
  o.layout = TsvLayout::qtm_frame_time;
  o.gaps = TsvGapStyle::empty;
  const std::string text = format_qualisys_tsv(t, o);
  EXPECT_THAT(text, HasSubstr("\nFrame\tTime\tmarker 0 X\tmarker 0 Y\tmarker 0 Z\tmarker 1 X"));
  std::vector<Warning> warnings;
  auto back = parse_qualisys_tsv(text, "roundtrip.tsv", {}, &warnings);
  ASSERT_TRUE(back.ok()) << back.error().to_string();
  EXPECT_TRUE(warnings.empty());
  EXPECT_EQ(back->frame_numbers, t.frame_numbers);
  EXPECT_EQ(back->times, t.times);  // shortest round-trip form: exact
  EXPECT_EQ(back->metadata.at("TRAJECTORY_TYPES"), "Measured\tGap-filled\tMixed");
  expect_same_within(t, *back, 0.5e-6 + 1e-12);
}

TEST(QualisysTsvWriter, ZeroGapsReadBackAsGaps) {
  const MarkerTrial t = synthetic(20, 2, 100.0, 3);
  const std::string text = format_qualisys_tsv(t);
  EXPECT_THAT(text, HasSubstr("0.000\t0.000\t0.000"));
  auto back = parse_qualisys_tsv(text, "zeros.tsv");
  ASSERT_TRUE(back.ok()) << back.error().to_string();
  expect_same_within(t, *back, 0.5e-6 + 1e-12);
}

TEST(QualisysTsvWriter, WritesInTheRequestedLabAxes) {
  MarkerTrial t = synthetic(1, 1, 100.0, 1);
  t.at(0, 0) = Eigen::Vector3d(0.1, 0.3, -0.2);  // model; z-up lab (100, 200, 300) mm
  EXPECT_THAT(format_qualisys_tsv(t), HasSubstr("\n100.000\t200.000\t300.000\n"));
  TsvWriteOptions o;
  o.axes = LabAxes::y_up();
  EXPECT_THAT(format_qualisys_tsv(t, o), HasSubstr("\n100.000\t300.000\t-200.000\n"));
}

TEST(QualisysTsvWriter, NeverWritesNegativeZero) {
  MarkerTrial t = synthetic(1, 1, 100.0, 1);
  t.lab_axes = LabAxes::y_up();
  t.at(0, 0) = Eigen::Vector3d(-1e-9, 0.5, -0.0);
  const std::string text = format_qualisys_tsv(t);
  EXPECT_THAT(text, HasSubstr("\n0.000\t500.000\t0.000\n"));
  EXPECT_EQ(text.find("-0.000"), std::string::npos);
}

TEST(QualisysTsvWriter, HeaderKeysInTheThesisOrder) {
  MarkerTrial t = synthetic(3, 2, 200.0, 5);
  const std::string text = format_qualisys_tsv(t);
  const std::vector<std::string> keys = {"NO_OF_FRAMES\t3", "NO_OF_CAMERAS\t0", "NO_OF_MARKERS\t2", "FREQUENCY\t200",
                                         "NO_OF_ANALOG\t0", "ANALOG_FREQUENCY\t0", "DESCRIPTION\t--",
                                         "TIME_STAMP\t--", "DATA_INCLUDED\t3D", "MARKER_NAMES\tmarker 0\tmarker 1"};
  std::size_t at = 0;
  for (const auto& k : keys) {
    const std::size_t found = text.find(k + "\n", at);
    ASSERT_EQ(found, at) << k;
    at = found + k.size() + 1;
  }
}

TEST(QualisysTsvWriter, RefusesTrialsTsvCannotHold) {
  MarkerTrial t = synthetic(2, 2, 100.0, 1);
  EXPECT_FALSE(tsv_unwritable_reason(t).has_value());
  MarkerTrial bad = t;
  bad.marker_names[1] = "a\tb";
  ASSERT_TRUE(tsv_unwritable_reason(bad).has_value());
  EXPECT_THAT(*tsv_unwritable_reason(bad), HasSubstr("tab"));
  EXPECT_THROW((void)format_qualisys_tsv(bad), std::invalid_argument);
  bad = t;
  bad.marker_names[1] = bad.marker_names[0];
  EXPECT_THAT(tsv_unwritable_reason(bad).value_or(""), HasSubstr("twice"));
  bad = t;
  bad.rate_hz = 0.0;
  EXPECT_THAT(tsv_unwritable_reason(bad).value_or(""), HasSubstr("rate"));
  bad = t;
  bad.positions.pop_back();
  EXPECT_THAT(tsv_unwritable_reason(bad).value_or(""), HasSubstr("positions"));
  TsvWriteOptions o;
  o.decimals = 10;
  EXPECT_THAT(tsv_unwritable_reason(t, o).value_or(""), HasSubstr("decimals"));
}

TEST(QualisysTsvWriter, WritesAFileAtomicallyAndRefusesToOverwriteTheInput) {
  const fs::path dir = fs::temp_directory_path() / ("rameno_tsv_test_" + std::to_string(std::random_device{}()));
  fs::create_directories(dir);
  const std::string out = (dir / "out.tsv").string();
  const MarkerTrial t = synthetic(10, 3, 120.0, 9);
  ASSERT_TRUE(write_qualisys_tsv(out, t).ok());
  auto back = read_qualisys_tsv(out);
  ASSERT_TRUE(back.ok()) << back.error().to_string();
  expect_same_within(t, *back, 0.5e-6 + 1e-12);
  EXPECT_FALSE(write_qualisys_tsv(out, t, {}, {out}).ok());
  MarkerTrial bad = t;
  bad.marker_names[0].clear();
  const std::string out2 = (dir / "out2.tsv").string();
  EXPECT_FALSE(write_qualisys_tsv(out2, bad).ok());
  EXPECT_FALSE(fs::exists(out2));
  fs::remove_all(dir);
}

// ---- the corpus of malformed files --------------------------------------------------------------

struct BadFile {
  const char* file;
  std::size_t line;
  const char* phrase;
};

const BadFile kBadTsv[] = {
    {"empty.tsv", 1, "the file is empty"},
    {"whitespace_only.tsv", 1, "the file is empty"},
    {"binary_nul.tsv", 2, "NUL byte"},
    {"utf16.tsv", 1, "UTF-16"},
    {"no_header.tsv", 1, "expected a QTM TSV header line"},
    {"truncated_header.tsv", 4, "header ends before MARKER_NAMES"},
    {"data_before_marker_names.tsv", 10, "expected MARKER_NAMES before the data"},
    {"marker_count_mismatch.tsv", 3, "NO_OF_MARKERS is 3 but MARKER_NAMES (line 10) lists 2 markers"},
    {"absurd_marker_count.tsv", 3, "NO_OF_MARKERS is 1000000000000 but"},
    {"marker_count_overflow.tsv", 3, "NO_OF_MARKERS: expected a whole number"},
    {"frame_count_not_a_number.tsv", 1, "NO_OF_FRAMES: expected a whole number"},
    {"bad_frequency.tsv", 4, "FREQUENCY: expected a positive number"},
    {"zero_frequency.tsv", 4, "FREQUENCY: expected a positive number"},
    {"ext_frequency_without_time.tsv", 4, "FREQUENCY is EXT"},
    {"data_2d.tsv", 9, "expected 3D"},
    {"no_marker_names_listed.tsv", 10, "lists no marker"},
    {"empty_marker_name.tsv", 10, "empty marker name in field 3"},
    {"duplicate_marker_name.tsv", 10, "appears twice in MARKER_NAMES"},
    {"second_marker_names.tsv", 11, "MARKER_NAMES given a second time"},
    {"non_numeric_field.tsv", 11, "marker \"a\" Y: expected a number, found \"abc\""},
    {"decimal_comma.tsv", 12, "decimal comma"},
    {"infinite_value.tsv", 12, "expected a finite number"},
    {"out_of_range.tsv", 11, "out of range"},
    {"too_few_fields.tsv", 11, "expected 6 fields (3 x 2 marker coordinates), found 5"},
    {"truncated_row.tsv", 12, "truncated"},
    {"too_many_fields.tsv", 11, "more fields than the 6 expected"},
    {"more_rows_than_declared.tsv", 12, "more data lines than NO_OF_FRAMES"},
    {"column_header_unknown_marker.tsv", 11, "names a marker that is not in MARKER_NAMES"},
    {"column_header_missing_axis.tsv", 11, "has no column \"b Z\""},
    {"column_header_duplicate.tsv", 11, "appears twice in the column header"},
    {"bad_frame_number.tsv", 12, "expected a whole frame number"},
    {"bad_time.tsv", 13, "Time: expected a number"},
};

class BadTsv : public ::testing::TestWithParam<BadFile> {};

TEST_P(BadTsv, ErrorNamesFileLineColumnAndProblem) {
  const BadFile& c = GetParam();
  const std::string path = kData + "bad/" + c.file;
  std::vector<Warning> warnings;
  auto r = read_qualisys_tsv(path, {}, &warnings);
  ASSERT_FALSE(r.ok()) << path << " was accepted";
  const ParseError& e = r.error();
  EXPECT_EQ(e.file, path);
  EXPECT_EQ(e.line, c.line) << e.to_string();
  EXPECT_GT(e.column, 0u) << e.to_string();
  EXPECT_THAT(e.message, HasSubstr(c.phrase));
  EXPECT_THAT(e.to_string(), HasSubstr(path + ":" + std::to_string(c.line) + ":"));
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadTsv, ::testing::ValuesIn(kBadTsv), [](const auto& p) {
  std::string n = p.param.file;
  for (char& ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return n;
});

TEST(BadTsvCorpus, EveryFileInTheFolderIsChecked) {
  std::set<std::string> listed, present;
  for (const auto& c : kBadTsv) listed.insert(c.file);
  for (const auto& entry : fs::directory_iterator(kData + "bad")) present.insert(entry.path().filename().string());
  EXPECT_EQ(listed, present);
}

// ---- robustness: cut and damaged versions of good files never crash, and fail with a place -----

TEST(QualisysTsvRobustness, TruncationsAndByteDamageGiveResultsOrLocatedErrors) {
  for (const char* name : {"qtm2005_spaces_zero_gaps.tsv", "qtm_frame_time_columns.tsv",
                           "frame_time_without_column_header.tsv"}) {
    const std::string good = slurp(kData + name);
    ASSERT_FALSE(good.empty());
    auto check = [&](const std::string& text) {
      std::vector<Warning> w;
      auto r = parse_qualisys_tsv(text, "damaged.tsv", {}, &w);
      if (!r.ok()) {
        EXPECT_EQ(r.error().file, "damaged.tsv");
        EXPECT_GT(r.error().line, 0u) << r.error().to_string();
        EXPECT_FALSE(r.error().message.empty());
      } else {
        EXPECT_EQ(r->positions.size(), r->frame_count() * r->marker_count());
        EXPECT_EQ(r->times.size(), r->frame_count());
      }
    };
    for (std::size_t n = 0; n <= good.size(); ++n) check(good.substr(0, n));
    for (std::size_t i = 0; i < good.size(); ++i)
      for (const char c : {'\t', '\n', 'x', '\0', '-', '9'}) {
        std::string damaged = good;
        damaged[i] = c;
        check(damaged);
      }
  }
}

}  // namespace
}  // namespace rameno::io
