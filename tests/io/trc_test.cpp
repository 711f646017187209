#include "rameno/io/trc.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <set>

#include "rameno/io/qualisys_tsv.hpp"

namespace rameno::io {
namespace {

namespace fs = std::filesystem;
using mocap::LabAxes;
using mocap::MarkerTrial;
using ::testing::HasSubstr;

const std::string kData = RAMENO_TEST_DATA_DIR "/trc/";
const std::string kBoxlift = RAMENO_SHARED_DATA_DIR "/pyomeca-irsst-boxlift/markers.trc";

void expect_point(const MarkerTrial& t, std::size_t f, std::size_t m, double x, double y, double z) {
  ASSERT_FALSE(t.is_gap(f, m)) << "frame " << f << " marker " << m;
  EXPECT_DOUBLE_EQ(t.at(f, m).x(), x) << "frame " << f << " marker " << m;
  EXPECT_DOUBLE_EQ(t.at(f, m).y(), y) << "frame " << f << " marker " << m;
  EXPECT_DOUBLE_EQ(t.at(f, m).z(), z) << "frame " << f << " marker " << m;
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

TEST(Trc, ReadsTabDelimitedMillimetres) {
  std::vector<Warning> warnings;
  auto r = read_trc(kData + "opensim_mm.trc", {}, &warnings);
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  const MarkerTrial& t = *r;
  EXPECT_TRUE(warnings.empty());
  EXPECT_EQ(t.format, "opensim-trc");
  EXPECT_EQ(t.source_units, "mm");
  EXPECT_EQ(t.lab_axes, LabAxes::y_up());
  EXPECT_EQ(t.marker_names, (std::vector<std::string>{"R.ASIS", "L.ASIS", "Sacrum"}));
  EXPECT_EQ(t.rate_hz, 60.0);
  EXPECT_EQ(t.frame_numbers, (std::vector<std::int64_t>{1, 2, 3, 4}));
  EXPECT_EQ(t.times, (std::vector<double>{0.0, 0.016667, 0.033333, 0.05}));
  // OpenSim is +Y up like model space: identity axes, mm -> m.
  expect_point(t, 0, 0, 0.1, 0.9, 0.05);
  expect_point(t, 0, 1, -0.1, 0.9, 0.05);
  expect_point(t, 0, 2, 0.0, 0.95, -0.08);
  EXPECT_TRUE(t.is_gap(1, 0));  // empty fields
  expect_point(t, 1, 1, -0.101, 0.901, 0.051);
  EXPECT_TRUE(t.is_gap(1, 2));  // NaN
  EXPECT_TRUE(t.is_gap(2, 1));  // 0 0 0
  expect_point(t, 3, 0, 0.1035, 0.90325, -0.053125);
  EXPECT_EQ(t.metadata.at("DataRate"), "60");
  EXPECT_EQ(t.metadata.at("Units"), "mm");
  EXPECT_EQ(t.metadata.at("PathFileType"), "4\t(X/Y/Z)\topensim_mm.trc");
}

TEST(Trc, ReadsCommaDelimitedMetresWithCrlfAndNoBlankLine) {
  std::vector<Warning> warnings;
  auto r = read_trc(kData + "csv_metres_crlf_no_blank_line.trc", {}, &warnings);
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  const MarkerTrial& t = *r;
  EXPECT_TRUE(warnings.empty());
  EXPECT_EQ(t.marker_names, (std::vector<std::string>{"A", "B"}));
  EXPECT_EQ(t.source_units, "m");
  EXPECT_EQ(t.rate_hz, 120.0);
  EXPECT_EQ(t.frame_numbers, (std::vector<std::int64_t>{5, 6}));
  EXPECT_EQ(t.times, (std::vector<double>{0.0, 0.0083333}));
  expect_point(t, 0, 0, 0.1, 0.2, 0.3);
  expect_point(t, 0, 1, 1.5, -0.5, 2.25);
  expect_point(t, 1, 0, 0.11, 0.21, 0.31);
  EXPECT_TRUE(t.is_gap(1, 1));
  EXPECT_EQ(t.metadata.at("PathFileType"), "4,(X/Y/Z),csv.trc");
  EXPECT_EQ(t.metadata.at("OrigDataStartFrame"), "5");
}

const char* kCmFile =
    "PathFileType\t4\t(X/Y/Z)\tcm.trc\n"
    "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n"
    "50\t50\t1\t1\tcm\t50\t1\t1\n"
    "Frame#\tTime\tp\t\t\n"
    "\t\tX1\tY1\tZ1\n"
    "\n"
    "1\t0\t10\t20\t-30\n";

TEST(Trc, CentimetresAndAxisMapping) {
  auto r = parse_trc(kCmFile, "cm.trc");
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  expect_point(*r, 0, 0, 0.1, 0.2, -0.3);
  MarkerReadOptions o;
  o.axes = LabAxes::z_up();  // (x, y, z)_lab -> (x, z, -y)_model
  r = parse_trc(kCmFile, "cm.trc", o);
  ASSERT_TRUE(r.ok());
  expect_point(*r, 0, 0, 0.1, -0.3, -0.2);
}

TEST(Trc, ZeroIsGapCanBeTurnedOff) {
  MarkerReadOptions o;
  o.zero_is_gap = false;
  auto r = read_trc(kData + "opensim_mm.trc", o);
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  expect_point(*r, 2, 1, 0.0, 0.0, 0.0);
  EXPECT_TRUE(r->is_gap(1, 0));  // empty fields stay gaps
}

TEST(Trc, FewerRowsThanDeclaredIsAWarning) {
  std::string text = kCmFile;
  text.replace(text.find("50\t50\t1\t1"), 9, "50\t50\t3\t1");
  std::vector<Warning> warnings;
  auto r = parse_trc(text, "short.trc", {}, &warnings);
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  EXPECT_EQ(r->frame_count(), 1u);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0].line, 7u);
  EXPECT_THAT(warnings[0].message, HasSubstr("declares 3 frames but the file has 1 complete data line"));
}

TEST(TrcRealFile, BoxliftTrial) {
  if (!fs::exists(kBoxlift)) GTEST_SKIP() << "shared TRC absent: " << kBoxlift << " (shared data folder not present)";
  std::vector<Warning> warnings;
  auto r = read_trc(kBoxlift, {}, &warnings);
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  const MarkerTrial& t = *r;
  EXPECT_EQ(t.marker_count(), 51u);
  EXPECT_EQ(t.rate_hz, 100.0);
  EXPECT_EQ(t.source_units, "mm");
  EXPECT_EQ(t.marker_names.front(), "ASISl");
  EXPECT_EQ(t.marker_names.back(), "boite_arriere_gauche");
  // The header declares 652 frames; the file holds 93 data lines (frames 1-93), which is a warning.
  ASSERT_EQ(t.frame_count(), 93u);
  EXPECT_EQ(t.frame_numbers.front(), 1);
  EXPECT_EQ(t.frame_numbers.back(), 93);
  EXPECT_DOUBLE_EQ(t.times[1], 0.01);
  EXPECT_DOUBLE_EQ(t.times.back(), 0.92);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_THAT(warnings[0].message, HasSubstr("declares 652 frames but the file has 93"));
  expect_point(t, 0, 0, 0.7337041, 0.0809832, 0.1918668);
  for (std::size_t f = 0; f < t.frame_count(); ++f)
    for (std::size_t m = 0; m < t.marker_count(); ++m) ASSERT_FALSE(t.is_gap(f, m));
}

TEST(TrcRealFile, BoxliftRoundTrip) {
  if (!fs::exists(kBoxlift)) GTEST_SKIP() << "shared TRC absent: " << kBoxlift << " (shared data folder not present)";
  auto r = read_trc(kBoxlift);
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  const std::string text = format_trc(*r);
  std::vector<Warning> warnings;
  auto back = parse_trc(text, "boxlift_copy.trc", {}, &warnings);
  ASSERT_TRUE(back.ok()) << back.error().to_string();
  EXPECT_TRUE(warnings.empty());  // the copy declares the 93 frames it holds
  EXPECT_EQ(back->frame_numbers, r->frame_numbers);
  EXPECT_EQ(back->times, r->times);
  // The source has 4 decimals of mm, the writer's default too: equal to the rounding of mm <-> m.
  expect_same_within(*r, *back, 1e-12);
}

MarkerTrial synthetic(std::size_t frames, std::size_t markers, double rate, unsigned seed) {
  MarkerTrial t;
  t.format = "synthetic";
  t.rate_hz = rate;
  for (std::size_t m = 0; m < markers; ++m) t.marker_names.push_back("M" + std::to_string(m));
  t.resize(frames, markers);
  for (std::size_t f = 0; f < frames; ++f) t.frame_numbers[f] = 7 + static_cast<std::int64_t>(f);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pos(-2.0, 2.0);
  std::uniform_int_distribution<int> gap(0, 7);
  for (std::size_t f = 0; f < frames; ++f)
    for (std::size_t m = 0; m < markers; ++m)
      if (gap(rng) != 0) t.at(f, m) = Eigen::Vector3d(pos(rng), pos(rng), pos(rng));
  return t;
}

TEST(TrcWriter, RoundTripInEveryUnit) {
  const MarkerTrial t = synthetic(40, 5, 150.0, 21);
  for (const auto& [units, per_metre] : {std::pair{TrcUnits::mm, 1000.0}, {TrcUnits::cm, 100.0}, {TrcUnits::m, 1.0}}) {
    for (const int decimals : {2, 5}) {
      TrcWriteOptions o;
      o.units = units;
      o.decimals = decimals;
      const std::string text = format_trc(t, o);
      std::vector<Warning> warnings;
      auto back = parse_trc(text, "roundtrip.trc", {}, &warnings);
      ASSERT_TRUE(back.ok()) << back.error().to_string();
      EXPECT_TRUE(warnings.empty());
      EXPECT_EQ(back->rate_hz, t.rate_hz);
      EXPECT_EQ(back->frame_numbers, t.frame_numbers);
      EXPECT_EQ(back->times, t.times);
      expect_same_within(t, *back, 0.5 * std::pow(10.0, -decimals) / per_metre + 1e-12);
    }
  }
}

TEST(TrcWriter, DefaultResolutionIsATenthOfAMicrometre) {
  const MarkerTrial t = synthetic(10, 2, 100.0, 4);
  for (const TrcUnits u : {TrcUnits::mm, TrcUnits::cm, TrcUnits::m}) {
    TrcWriteOptions o;
    o.units = u;
    auto back = parse_trc(format_trc(t, o), "res.trc");
    ASSERT_TRUE(back.ok()) << back.error().to_string();
    expect_same_within(t, *back, 0.5e-7 + 1e-12);
  }
}

TEST(TrcWriter, LayoutOfTheHeader) {
  const MarkerTrial t = synthetic(2, 2, 100.0, 4);
  TrcWriteOptions o;
  o.file_name = "walk.trc";
  const std::string text = format_trc(t, o);
  EXPECT_EQ(text.substr(0, text.find("\n\n") + 2),
            "PathFileType\t4\t(X/Y/Z)\twalk.trc\n"
            "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n"
            "100\t100\t2\t2\tmm\t100\t7\t2\n"
            "Frame#\tTime\tM0\t\t\tM1\t\t\n"
            "\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n"
            "\n");
}

// Conversion between formats keeps positions: a TSV trial (lab +Z up) written as a TRC in
// model space (+Y up, OpenSim's convention) reads back with the TRC default axes unchanged.
TEST(TrcWriter, TsvToTrcConversionKeepsModelPositions) {
  auto tsv = read_qualisys_tsv(RAMENO_TEST_DATA_DIR "/tsv/qtm2005_spaces_zero_gaps.tsv");
  ASSERT_TRUE(tsv.ok()) << tsv.error().to_string();
  TrcWriteOptions o;
  o.axes = LabAxes::y_up();
  auto trc = parse_trc(format_trc(*tsv, o), "converted.trc");
  ASSERT_TRUE(trc.ok()) << trc.error().to_string();
  expect_same_within(*tsv, *trc, 1e-12);
  EXPECT_EQ(trc->times, tsv->times);
  // Written in the trial's own (Qualisys) axes instead, it must be read with those axes.
  const std::string lab = format_trc(*tsv);
  MarkerReadOptions ro;
  ro.axes = LabAxes::z_up();
  auto same = parse_trc(lab, "lab.trc", ro);
  ASSERT_TRUE(same.ok());
  expect_same_within(*tsv, *same, 1e-12);
}

TEST(TrcWriter, RefusesTrialsTrcCannotHold) {
  const MarkerTrial t = synthetic(2, 2, 100.0, 1);
  EXPECT_FALSE(trc_unwritable_reason(t).has_value());
  MarkerTrial bad = t;
  bad.marker_names[0] = "a\nb";
  EXPECT_THAT(trc_unwritable_reason(bad).value_or(""), HasSubstr("line break"));
  EXPECT_THROW((void)format_trc(bad), std::invalid_argument);
  bad = t;
  bad.rate_hz = -1.0;
  EXPECT_THAT(trc_unwritable_reason(bad).value_or(""), HasSubstr("rate"));
  bad = t;
  bad.times.pop_back();
  EXPECT_THAT(trc_unwritable_reason(bad).value_or(""), HasSubstr("times"));
  // Found by trc_fuzz: 1e308 m read from a file in metres is infinite in millimetres, and was
  // written as "inf", which no TRC reader accepts. In metres it can be written.
  bad = t;
  bad.at(1, 0).x() = 1e306;
  EXPECT_THAT(trc_unwritable_reason(bad).value_or(""), HasSubstr("marker 1 of frame 2 is too far"));
  TrcWriteOptions metres;
  metres.units = TrcUnits::m;
  metres.decimals = 0;
  EXPECT_FALSE(trc_unwritable_reason(bad, metres).has_value());
  bad = t;
  bad.times.pop_back();
  const fs::path dir = fs::temp_directory_path() / ("rameno_trc_test_" + std::to_string(std::random_device{}()));
  fs::create_directories(dir);
  const std::string out = (dir / "t.trc").string();
  EXPECT_FALSE(write_trc(out, bad).ok());
  EXPECT_FALSE(fs::exists(out));
  ASSERT_TRUE(write_trc(out, t).ok());
  auto back = read_trc(out);
  ASSERT_TRUE(back.ok()) << back.error().to_string();
  EXPECT_EQ(back->metadata.at("PathFileType"), "4\t(X/Y/Z)\tt.trc");
  EXPECT_FALSE(write_trc(out, t, {}, {out}).ok());
  fs::remove_all(dir);
}

struct BadFile {
  const char* file;
  std::size_t line;
  const char* phrase;
};

const BadFile kBadTrc[] = {
    {"empty.trc", 1, "the file is empty"},
    {"binary_nul.trc", 3, "NUL byte"},
    {"utf16.trc", 1, "UTF-16"},
    {"not_trc.trc", 1, "starting with \"PathFileType\""},
    {"truncated_header.trc", 3, "header ends early"},
    {"missing_units.trc", 2, "no Units key"},
    {"bad_units.trc", 3, "expected a length unit mm, cm or m, found \"inches\""},
    {"num_markers_mismatch.trc", 3, "NumMarkers is 3 but line 4 names 2 markers"},
    {"absurd_num_markers.trc", 3, "NumMarkers is 1000000000000 but"},
    {"bad_num_frames.trc", 3, "NumFrames: expected a whole number"},
    {"bad_data_rate.trc", 3, "DataRate: expected a positive number"},
    {"missing_value.trc", 3, "no value for key \"OrigDataRate\""},
    {"names_not_every_third_column.trc", 4, "a name every third column"},
    {"missing_frame_header.trc", 4, "expected the marker-name line"},
    {"duplicate_marker.trc", 4, "appears twice"},
    {"non_numeric_field.trc", 7, "marker \"a\" Z: expected a number, found \"three\""},
    {"decimal_comma.trc", 7, "decimal comma"},
    {"too_few_fields.trc", 7, "expected 8 fields"},
    {"truncated_row.trc", 8, "truncated"},
    {"too_many_fields.trc", 7, "more fields than the 8 expected"},
    {"more_rows_than_declared.trc", 8, "more data lines than NumFrames"},
    {"bad_frame_number.trc", 7, "Frame#: expected a whole frame number"},
    {"bad_time.trc", 7, "Time: expected a number"},
};

class BadTrc : public ::testing::TestWithParam<BadFile> {};

TEST_P(BadTrc, ErrorNamesFileLineColumnAndProblem) {
  const BadFile& c = GetParam();
  const std::string path = kData + "bad/" + c.file;
  auto r = read_trc(path);
  ASSERT_FALSE(r.ok()) << path << " was accepted";
  const ParseError& e = r.error();
  EXPECT_EQ(e.file, path);
  EXPECT_EQ(e.line, c.line) << e.to_string();
  EXPECT_GT(e.column, 0u) << e.to_string();
  EXPECT_THAT(e.message, HasSubstr(c.phrase));
  EXPECT_THAT(e.to_string(), HasSubstr(path + ":" + std::to_string(c.line) + ":"));
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadTrc, ::testing::ValuesIn(kBadTrc), [](const auto& p) {
  std::string n = p.param.file;
  for (char& ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return n;
});

TEST(BadTrcCorpus, EveryFileInTheFolderIsChecked) {
  std::set<std::string> listed, present;
  for (const auto& c : kBadTrc) listed.insert(c.file);
  for (const auto& entry : fs::directory_iterator(kData + "bad")) present.insert(entry.path().filename().string());
  EXPECT_EQ(listed, present);
}

TEST(TrcRobustness, TruncationsAndByteDamageGiveResultsOrLocatedErrors) {
  for (const char* name : {"opensim_mm.trc", "csv_metres_crlf_no_blank_line.trc"}) {
    auto bytes = read_file_bytes(kData + name);
    ASSERT_TRUE(bytes.ok());
    const std::string good = *bytes;
    auto check = [&](const std::string& text) {
      auto r = parse_trc(text, "damaged.trc");
      if (!r.ok()) {
        EXPECT_EQ(r.error().file, "damaged.trc");
        EXPECT_GT(r.error().line, 0u) << r.error().to_string();
      } else {
        EXPECT_EQ(r->positions.size(), r->frame_count() * r->marker_count());
      }
    };
    for (std::size_t n = 0; n <= good.size(); ++n) check(good.substr(0, n));
    for (std::size_t i = 0; i < good.size(); ++i)
      for (const char c : {'\t', ',', '\n', 'x', '\0', '9'}) {
        std::string damaged = good;
        damaged[i] = c;
        check(damaged);
      }
  }
}

}  // namespace
}  // namespace rameno::io
