#include "rameno/io/c3d.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <numeric>
#include <random>

namespace rameno::io {
namespace {

using mocap::LabAxes;
using mocap::MarkerTrial;

const std::string kData = std::string(RAMENO_TEST_DATA_DIR) + "/c3d/";
const std::string kIrsst = kData + "pyomeca-irsst-boxlift/markers_analogs.c3d";
const std::string kPropulsion = kData + "ktk-wheelchair-racing/kinematics_racing_propulsion.c3d";
const std::string kTennis = kData + "ktk-wheelchair-racing/kinematics_tennis_serve.c3d";
const std::string kProbing = kData + "ktk-wheelchair-racing/kinematics_racing_probing_acromion_R.c3d";

std::string slurp(const std::string& path) {
  auto r = read_file_bytes(path);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().to_string());
  return r.ok() ? *r : std::string();
}

/// Reads with identity axes so positions are the file's lab coordinates (in metres).
C3dContents read_lab(const std::string& path, bool strip = false) {
  C3dReadOptions o;
  o.lab_axes = LabAxes::y_up();
  o.strip_prefix = strip;
  auto r = read_c3d(path, o);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().to_string());
  return r.ok() ? std::move(r).value() : C3dContents{};
}

std::size_t gap_count(const MarkerTrial& t, std::size_t marker) {
  std::size_t n = 0;
  for (std::size_t f = 0; f < t.frame_count(); ++f) n += t.is_gap(f, marker);
  return n;
}

// ---------------------------------------------------------------------------------------------
// Real files. The counts, names, rates and spot coordinates below were established by reading
// the binaries independently of rameno: a 60-line Python script using only `struct` (header
// words, parameter records walked by their links, 4-float point records at
// (POINT:DATA_START - 1) * 512 + frame * frame_bytes). The IRSST sums are also the values
// published by pyomeca (ezc3d-based reader), tests/data/is_expected_array_val.csv rows 15-19,
// which agree with the Python reading to 1e-7 mm.

TEST(C3dRealFiles, IrsstBoxLiftCountsNamesRate) {
  const C3dContents c = read_lab(kIrsst);
  const MarkerTrial& t = c.trial;
  EXPECT_EQ(t.format, "c3d");
  ASSERT_EQ(t.marker_count(), 51u);
  ASSERT_EQ(t.frame_count(), 580u);
  EXPECT_EQ(t.rate_hz, 100.0);
  EXPECT_EQ(t.source_units, "mm");
  EXPECT_EQ(t.marker_names.front(), "boite:gauche_ext");
  EXPECT_EQ(t.marker_names[8], "Daphnee:ASISr");
  EXPECT_EQ(t.marker_names[21], "Daphnee:CLAV_post");
  EXPECT_EQ(t.marker_names.back(), "Daphnee:LATH");
  EXPECT_EQ(t.frame_numbers.front(), 1);
  EXPECT_EQ(t.frame_numbers.back(), 580);
  EXPECT_DOUBLE_EQ(t.times.front(), 0.0);
  EXPECT_DOUBLE_EQ(t.times.back(), 5.79);
  EXPECT_EQ(c.layout.processor, C3dProcessor::intel);
  EXPECT_TRUE(c.layout.float_storage);
  // 38 EMG/voltage channels at 2000 Hz: 20 samples per 100 Hz frame, 760 values skipped per frame.
  EXPECT_EQ(c.layout.analog_channels, 38u);
  EXPECT_EQ(c.layout.analog_values_per_frame, 760u);
  EXPECT_EQ(c.layout.frame_bytes, (51u * 4u + 760u) * 4u);
  EXPECT_EQ(c.layout.data_offset, 28u * 512u);
  EXPECT_TRUE(c.events.empty());  // EVENT:USED = 0, no header events
  EXPECT_EQ(t.metadata.at("MANUFACTURER:SOFTWARE"), "Vicon Nexus");
  EXPECT_EQ(t.metadata.at("C3D:STORAGE"), "float");
  EXPECT_TRUE(c.warnings.empty()) << c.warnings.front().to_string();
}

TEST(C3dRealFiles, IrsstBoxLiftCoordinatesAgreeWithIndependentReadings) {
  const C3dContents c = read_lab(kIrsst);
  const MarkerTrial& t = c.trial;
  ASSERT_EQ(t.frame_count(), 580u);
  // Gaps: negative residual (their coordinates are 0, 0, 0). Frames missing per marker:
  const std::vector<std::size_t> gaps = {6, 5, 10, 3, 0, 0, 0, 0, 0, 0,  0, 0, 32, 31, 0, 0, 0,
                                         0, 0, 0,  0, 2, 1, 0, 0, 0, 0, 0, 92, 0, 0,  0, 0, 0,
                                         0, 0, 0,  0, 0, 0, 49, 0, 0, 0, 0, 29, 0, 0, 23, 22, 0};
  std::size_t total = 0;
  for (std::size_t m = 0; m < 51; ++m) {
    EXPECT_EQ(gap_count(t, m), gaps[m]) << t.marker_names[m];
    total += gap_count(t, m);
  }
  EXPECT_EQ(total, 305u);  // pyomeca: 915 NaN coordinates
  // Spot values (float32 in the file, mm).
  const Eigen::Vector3d first = t.at(0, 0) * 1000.0;
  EXPECT_NEAR(first.x(), 44.16278839111328, 1e-9);
  EXPECT_NEAR(first.y(), -276.8619384765625, 1e-9);
  EXPECT_NEAR(first.z(), 675.6968383789062, 1e-9);
  const Eigen::Vector3d aa = t.at(100, 25) * 1000.0;  // Daphnee:SCAP_AA, frame 101
  EXPECT_NEAR(aa.x(), 751.603271484375, 1e-9);
  EXPECT_NEAR(aa.y(), 380.6235046386719, 1e-9);
  EXPECT_NEAR(aa.z(), 651.4168090820312, 1e-9);
  const Eigen::Vector3d last = t.at(579, 50) * 1000.0;
  EXPECT_NEAR(last.x(), 623.7515258789062, 1e-9);
  EXPECT_NEAR(last.y(), 610.8447265625, 1e-9);
  EXPECT_NEAR(last.z(), 99.68258666992188, 1e-9);

  // Sums of x + y + z over the measured samples, in mm (pyomeca's sums include a row of ones per
  // frame, subtracted here).
  auto sum = [&](std::initializer_list<std::size_t> markers) {
    double s = 0.0;
    for (std::size_t m : markers)
      for (std::size_t f = 0; f < t.frame_count(); ++f)
        if (!t.is_gap(f, m)) s += (t.at(f, m) * 1000.0).sum();
    return s;
  };
  std::vector<std::size_t> all(51);
  std::iota(all.begin(), all.end(), 0);
  double s_all = 0.0;
  for (std::size_t m : all) s_all += sum({m});
  EXPECT_NEAR(s_all, 42535594.9182787 - 51 * 580, 1e-3);
  EXPECT_NEAR(sum({21}), 976747.93771362 - 580, 1e-4);              // CLAV_post
  EXPECT_NEAR(sum({2}), 556188.67473757 - 580, 1e-4);               // boite:droite_int
  EXPECT_NEAR(sum({1, 3, 5, 7}), 2309586.42132697 - 4 * 580, 1e-4);  // channels 1, 3, 5, 7
  EXPECT_NEAR(sum({21, 11, 12, 21}), 3537330.60548401 - 4 * 580, 1e-4);  // CLAV_post PSISl STERr CLAV_post

  // The folder's markers.trc is not an export of this trial: it holds 93 rows of another capture of
  // the same subject (its box markers rest at z = 180 mm where this trial's are lifted to 676 mm;
  // over all 580 frames the closest frame differs by 497 mm), so it shares no frame with the C3D
  // and the comparison above uses pyomeca's reading instead.
}

TEST(C3dRealFiles, IrsstStripPrefixAndModelAxes) {
  C3dReadOptions o;
  o.strip_prefix = true;
  auto r = read_c3d(kIrsst, o);
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  const MarkerTrial& t = r->trial;
  EXPECT_EQ(t.marker_names.front(), "gauche_ext");
  EXPECT_EQ(t.marker_names[18], "CLAV_SC");
  EXPECT_EQ(t.marker_names.back(), "LATH");
  EXPECT_TRUE(t.find_marker("SCAP_IA").has_value());
  EXPECT_EQ(t.lab_axes, LabAxes::z_up());
  // Default mapping for a +Z-up lab: model = (x, z, -y), metres.
  const Eigen::Vector3d p = t.at(0, 0);
  EXPECT_NEAR(p.x(), 0.04416278839111328, 1e-12);
  EXPECT_NEAR(p.y(), 0.6756968383789062, 1e-12);
  EXPECT_NEAR(p.z(), 0.2768619384765625, 1e-12);
}

TEST(C3dRealFiles, WheelchairPropulsion) {
  const C3dContents c = read_lab(kPropulsion);
  const MarkerTrial& t = c.trial;
  ASSERT_EQ(t.marker_count(), 41u);
  ASSERT_EQ(t.frame_count(), 700u);
  EXPECT_EQ(t.rate_hz, 69.99261474609375);  // stored as float32
  EXPECT_EQ(t.source_units, "m");
  EXPECT_EQ(c.layout.analog_values_per_frame, 0u);
  EXPECT_EQ(t.marker_names[0], "Probe1");
  EXPECT_EQ(t.marker_names[12], "ScapulaR1");
  EXPECT_EQ(t.marker_names[18], "Sternum");
  EXPECT_EQ(t.marker_names[40], "GloveR3");
  // This writer (ezc3d 1.3.9) stores gaps as NaN coordinates with residual 0.
  const std::vector<std::size_t> gaps = {700, 700, 700, 700, 700, 700, 0,   0, 0, 73,  161, 163, 290, 106,
                                         113, 0,   0,   0,   679, 0,   7,   0, 2, 26,  0,   0,   202, 0,
                                         0,   0,   0,   0,   0,   0,   0,   0, 0, 351, 11,  0,   0};
  std::size_t total = 0;
  for (std::size_t m = 0; m < 41; ++m) {
    EXPECT_EQ(gap_count(t, m), gaps[m]) << t.marker_names[m];
    total += gap_count(t, m);
  }
  EXPECT_EQ(total, 6384u);
  const Eigen::Vector3d a = t.at(100, 20);  // ArmL2, frame index 100
  EXPECT_DOUBLE_EQ(a.x(), static_cast<double>(-0.5244277715682983f));
  EXPECT_DOUBLE_EQ(a.y(), static_cast<double>(0.8780972361564636f));
  EXPECT_DOUBLE_EQ(a.z(), static_cast<double>(-0.47963178157806396f));
  const Eigen::Vector3d g = t.at(699, 40);
  EXPECT_DOUBLE_EQ(g.x(), static_cast<double>(-0.5875105261802673f));
  EXPECT_DOUBLE_EQ(g.z(), static_cast<double>(0.1857684850692749f));
}

TEST(C3dRealFiles, TennisServe) {
  const C3dContents c = read_lab(kTennis, /*strip=*/true);
  const MarkerTrial& t = c.trial;
  ASSERT_EQ(t.marker_count(), 39u);
  ASSERT_EQ(t.frame_count(), 1092u);
  EXPECT_EQ(t.rate_hz, 50.0);
  EXPECT_EQ(t.source_units, "m");  // stored as "m\0\0\0"
  EXPECT_EQ(t.marker_names.front(), "C7");
  EXPECT_EQ(t.marker_names[19], "RANK");
  EXPECT_EQ(t.marker_names.back(), "T10");
  EXPECT_EQ(t.metadata.at("MANUFACTURER:COMPANY"), "OptiTrack");
  for (std::size_t m = 0; m < 39; ++m) EXPECT_EQ(gap_count(t, m), 0u);
  EXPECT_DOUBLE_EQ(t.at(0, 0).x(), static_cast<double>(-0.37206408381462097f));
  EXPECT_DOUBLE_EQ(t.at(0, 0).y(), static_cast<double>(2.1586902141571045f));
  EXPECT_DOUBLE_EQ(t.at(0, 0).z(), static_cast<double>(1.4260714054107666f));
  EXPECT_DOUBLE_EQ(t.at(100, 19).y(), static_cast<double>(2.181553602218628f));
  EXPECT_DOUBLE_EQ(t.times.back(), 1091.0 / 50.0);
}

TEST(C3dRealFiles, ProbingTrial) {
  const C3dContents c = read_lab(kProbing);
  ASSERT_EQ(c.trial.marker_count(), 41u);
  ASSERT_EQ(c.trial.frame_count(), 140u);
  EXPECT_EQ(c.trial.rate_hz, 69.5);
  EXPECT_EQ(gap_count(c.trial, 1), 2u);  // Probe2
  EXPECT_DOUBLE_EQ(c.trial.at(100, 20).x(), static_cast<double>(-0.7284631133079529f));
}

// ---------------------------------------------------------------------------------------------
// Synthetic files, built here byte by byte from the C3D User Guide independently of the library's
// writer, in each processor format and storage.

/// VAX F_floating bytes of a float32-representable value (sign-magnitude, exponent bias 128,
/// hidden bit 0.1f; 16-bit words little-endian, high word first).
std::array<std::uint8_t, 4> vax_bytes(double v) {
  if (v == 0.0) return {0, 0, 0, 0};
  int e = 0;
  const double fr = std::frexp(std::abs(v), &e);  // v = fr * 2^e, fr in [0.5, 1)
  const auto mant = static_cast<std::uint32_t>(std::ldexp(fr, 24));  // 24 bits, top bit = hidden 1
  const std::uint32_t frac = mant & 0x7FFFFF;
  const std::uint32_t w1 = (v < 0 ? 0x8000u : 0u) | static_cast<std::uint32_t>(e + 128) << 7 | frac >> 16;
  const std::uint32_t w2 = frac & 0xFFFF;
  return {static_cast<std::uint8_t>(w1 & 0xFF), static_cast<std::uint8_t>(w1 >> 8), static_cast<std::uint8_t>(w2 & 0xFF),
          static_cast<std::uint8_t>(w2 >> 8)};
}

TEST(C3dSynthetic, VaxEncodingMatchesKnownConstants) {
  // VAX F_floating 1.0 is the word 0x4080 (exponent 129, fraction 0): bytes 80 40 00 00.
  EXPECT_EQ(vax_bytes(1.0), (std::array<std::uint8_t, 4>{0x80, 0x40, 0x00, 0x00}));
  EXPECT_EQ(vax_bytes(-1.0), (std::array<std::uint8_t, 4>{0x80, 0xC0, 0x00, 0x00}));
  EXPECT_EQ(vax_bytes(0.5), (std::array<std::uint8_t, 4>{0x00, 0x40, 0x00, 0x00}));
  EXPECT_EQ(vax_bytes(3.0), (std::array<std::uint8_t, 4>{0x40, 0x41, 0x00, 0x00}));
}

struct SynthPoint {
  double x = 0, y = 0, z = 0, residual = 0;
};

struct SynthEvent {
  std::string label, context;
  float minutes = 0, seconds = 0;
};

/// A C3D file described as data.
struct Synth {
  C3dProcessor proc = C3dProcessor::intel;
  bool is_float = true;
  float scale = -0.1f;  // integer storage: positive
  float rate = 100.0f;
  std::string units = "mm";
  std::vector<std::string> labels;
  std::vector<std::vector<SynthPoint>> frames;  // frames[f][m]
  int analog_channels = 0;
  int analog_per_point_frame = 1;
  std::optional<std::uint16_t> header_analog;  // default channels * samples
  std::uint16_t first_frame = 1;
  std::optional<std::pair<std::uint32_t, std::uint32_t>> trial_fields;
  std::optional<std::int16_t> point_frames_int;  // default: frame count (as uint16)
  bool point_frames_real = false;
  std::vector<std::pair<float, std::string>> header_events;
  std::vector<SynthEvent> events;
  std::optional<std::uint16_t> point_used;
  std::optional<double> point_used_real;  // POINT:USED stored as a real (corrupt files)
  std::optional<double> analog_used_real;

  void w16(std::string& s, std::uint16_t v) const {
    if (proc == C3dProcessor::mips) {
      s.push_back(static_cast<char>(v >> 8));
      s.push_back(static_cast<char>(v & 0xFF));
    } else {
      s.push_back(static_cast<char>(v & 0xFF));
      s.push_back(static_cast<char>(v >> 8));
    }
  }
  void wreal(std::string& s, double v) const {
    if (proc == C3dProcessor::dec) {
      for (auto b : vax_bytes(v)) s.push_back(static_cast<char>(b));
      return;
    }
    const auto u = std::bit_cast<std::uint32_t>(static_cast<float>(v));
    for (int k = 0; k < 4; ++k) {
      const int shift = proc == C3dProcessor::mips ? 8 * (3 - k) : 8 * k;
      s.push_back(static_cast<char>((u >> shift) & 0xFF));
    }
  }

  struct Record {
    int id;  // negative: group
    std::string name;
    std::string body;  // everything after the link field
  };

  [[nodiscard]] Record param(int gid, std::string name, int type, std::vector<int> dims, std::string data) const {
    std::string b;
    b.push_back(static_cast<char>(type));
    b.push_back(static_cast<char>(dims.size()));
    for (int d : dims) b.push_back(static_cast<char>(d));
    b += data;
    b.push_back(0);  // no description
    return {gid, std::move(name), std::move(b)};
  }
  [[nodiscard]] Record int_param(int gid, std::string name, std::vector<std::uint16_t> v, bool scalar = true) const {
    std::string d;
    for (auto x : v) w16(d, x);
    return param(gid, std::move(name), 2, scalar ? std::vector<int>{} : std::vector<int>{static_cast<int>(v.size())}, d);
  }
  [[nodiscard]] Record real_param(int gid, std::string name, double v) const {
    std::string d;
    wreal(d, v);
    return param(gid, std::move(name), 4, {}, d);
  }
  [[nodiscard]] Record text_param(int gid, std::string name, const std::vector<std::string>& v, bool single = false) const {
    std::size_t len = 0;
    for (const auto& s : v) len = std::max(len, s.size());
    std::string d;
    for (const auto& s : v) d += s + std::string(len - s.size(), ' ');
    return param(gid, std::move(name), -1,
                 single ? std::vector<int>{static_cast<int>(len)} : std::vector<int>{static_cast<int>(len), static_cast<int>(v.size())},
                 d);
  }

  [[nodiscard]] std::vector<Record> records(std::uint16_t data_block) const {
    std::vector<Record> r;
    const auto nf = frames.size();
    r.push_back({-1, "POINT", std::string(1, '\0')});
    if (point_used_real) {
      r.push_back(real_param(1, "USED", *point_used_real));
    } else {
      r.push_back(int_param(1, "USED", {point_used.value_or(static_cast<std::uint16_t>(labels.size()))}));
    }
    r.push_back(real_param(1, "SCALE", scale));
    r.push_back(real_param(1, "RATE", rate));
    r.push_back(int_param(1, "DATA_START", {data_block}));
    if (point_frames_real) {
      r.push_back(real_param(1, "FRAMES", static_cast<double>(nf)));
    } else {
      r.push_back(int_param(1, "FRAMES", {static_cast<std::uint16_t>(point_frames_int.value_or(static_cast<std::int16_t>(nf)))}));
    }
    r.push_back(text_param(1, "UNITS", {units}, true));
    for (std::size_t k = 0; k * 255 < std::max<std::size_t>(labels.size(), 1); ++k) {
      std::vector<std::string> part(labels.begin() + static_cast<std::ptrdiff_t>(std::min(labels.size(), 255 * k)),
                                    labels.begin() + static_cast<std::ptrdiff_t>(std::min(labels.size(), 255 * (k + 1))));
      r.push_back(text_param(1, k == 0 ? "LABELS" : "LABELS" + std::to_string(k + 1), part));
    }
    r.push_back({-2, "ANALOG", std::string(1, '\0')});
    if (analog_used_real) {
      r.push_back(real_param(2, "USED", *analog_used_real));
    } else {
      r.push_back(int_param(2, "USED", {static_cast<std::uint16_t>(analog_channels)}));
    }
    r.push_back(real_param(2, "RATE", static_cast<double>(rate) * analog_per_point_frame));
    if (trial_fields) {
      r.push_back({-3, "TRIAL", std::string(1, '\0')});
      const auto [s, e] = *trial_fields;
      r.push_back(int_param(3, "ACTUAL_START_FIELD", {static_cast<std::uint16_t>(s & 0xFFFF), static_cast<std::uint16_t>(s >> 16)}, false));
      r.push_back(int_param(3, "ACTUAL_END_FIELD", {static_cast<std::uint16_t>(e & 0xFFFF), static_cast<std::uint16_t>(e >> 16)}, false));
    }
    if (!events.empty()) {
      r.push_back({-4, "EVENT", std::string(1, '\0')});
      r.push_back(int_param(4, "USED", {static_cast<std::uint16_t>(events.size())}));
      std::string times;
      std::vector<std::string> labs, ctxs;
      for (const auto& e : events) {
        wreal(times, e.minutes);
        wreal(times, e.seconds);
        labs.push_back(e.label);
        ctxs.push_back(e.context);
      }
      r.push_back(param(4, "TIMES", 4, {2, static_cast<int>(events.size())}, times));
      r.push_back(text_param(4, "LABELS", labs));
      r.push_back(text_param(4, "CONTEXTS", ctxs));
    }
    return r;
  }

  [[nodiscard]] std::string section(std::uint16_t data_block) const {
    std::string s(4, '\0');
    for (const auto& rec : records(data_block)) {
      s.push_back(static_cast<char>(rec.name.size()));
      s.push_back(static_cast<char>(static_cast<std::int8_t>(rec.id)));
      s += rec.name;
      w16(s, static_cast<std::uint16_t>(rec.body.size() + 2));
      s += rec.body;
    }
    s += std::string(2, '\0');  // end record
    const std::size_t blocks = (s.size() + 511) / 512;
    s.resize(blocks * 512, '\0');
    s[2] = static_cast<char>(blocks);
    s[3] = static_cast<char>(static_cast<std::uint8_t>(proc));
    return s;
  }

  [[nodiscard]] std::string build() const {
    const std::size_t blocks = section(0).size() / 512;
    const auto data_block = static_cast<std::uint16_t>(2 + blocks);
    std::string h;
    h.push_back(2);
    h.push_back(0x50);
    w16(h, static_cast<std::uint16_t>(labels.size()));
    w16(h, header_analog.value_or(static_cast<std::uint16_t>(analog_channels * analog_per_point_frame)));
    w16(h, first_frame);
    const std::size_t last = first_frame + frames.size() - 1;
    w16(h, static_cast<std::uint16_t>(std::min<std::size_t>(last, 65535)));
    w16(h, 0);
    wreal(h, scale);
    w16(h, data_block);
    w16(h, static_cast<std::uint16_t>(analog_per_point_frame));
    wreal(h, rate);
    h.resize(2 * 147, '\0');
    w16(h, 0);       // word 148
    w16(h, 0);       // word 149
    w16(h, 12345);   // word 150: event labels are 4 characters
    w16(h, static_cast<std::uint16_t>(header_events.size()));
    w16(h, 0);  // word 152
    for (std::size_t k = 0; k < 18; ++k) wreal(h, k < header_events.size() ? header_events[k].first : 0.0);
    h.resize(2 * 198, '\0');  // display flags (words 189-197) and word 198
    for (std::size_t k = 0; k < 18; ++k) {
      std::string l = k < header_events.size() ? header_events[k].second : "";
      l.resize(4, ' ');
      h += l;
    }
    h.resize(512, '\0');
    std::string data;
    for (const auto& fr : frames) {
      for (const auto& p : fr) {
        if (is_float) {
          wreal(data, p.x);
          wreal(data, p.y);
          wreal(data, p.z);
          wreal(data, p.residual);
        } else {
          w16(data, static_cast<std::uint16_t>(static_cast<std::int16_t>(std::lround(p.x / scale))));
          w16(data, static_cast<std::uint16_t>(static_cast<std::int16_t>(std::lround(p.y / scale))));
          w16(data, static_cast<std::uint16_t>(static_cast<std::int16_t>(std::lround(p.z / scale))));
          w16(data, static_cast<std::uint16_t>(static_cast<std::int16_t>(p.residual)));
        }
      }
      for (int a = 0; a < analog_channels * analog_per_point_frame; ++a) {
        if (is_float) wreal(data, 1234.5 + a);
        else w16(data, static_cast<std::uint16_t>(0x7F00 + a));
      }
    }
    return h + section(data_block) + data;
  }
};

Synth small_synth() {
  Synth s;
  s.labels = {"Sub:A", "Sub:B", "C"};
  // Values are multiples of 0.25 mm: exact in float32, VAX F and 16-bit integers at scale 0.25.
  for (int f = 0; f < 5; ++f) {
    std::vector<SynthPoint> fr;
    fr.push_back({100.25 + f, -20.5, 300.0 - 2 * f, 0});
    fr.push_back({f == 2 ? 7.0 : 50.0, 60.0, 70.0 + f, f == 2 ? -1.0 : 3.0});  // frame 2: not measured
    fr.push_back({f == 3 ? 0.0 : -1.5, f == 3 ? 0.0 : 2.75, f == 3 ? 0.0 : 1000.0, 0});  // frame 3: 0,0,0
    s.frames.push_back(fr);
  }
  return s;
}

void expect_small_synth(const C3dContents& c, const std::string& what) {
  SCOPED_TRACE(what);
  const MarkerTrial& t = c.trial;
  ASSERT_EQ(t.marker_count(), 3u);
  ASSERT_EQ(t.frame_count(), 5u);
  EXPECT_EQ(t.rate_hz, 100.0);
  EXPECT_THAT(t.marker_names, ::testing::ElementsAre("Sub:A", "Sub:B", "C"));
  for (std::size_t f = 0; f < 5; ++f) {
    const double fd = static_cast<double>(f);
    EXPECT_EQ(t.at(f, 0), Eigen::Vector3d(100.25 + fd, -20.5, 300.0 - 2 * fd) / 1000.0);
    if (f == 2) {
      EXPECT_TRUE(t.is_gap(f, 1));
    } else {
      EXPECT_EQ(t.at(f, 1), Eigen::Vector3d(50.0, 60.0, 70.0 + fd) / 1000.0);
    }
    if (f == 3) {
      EXPECT_TRUE(t.is_gap(f, 2));
    } else {
      EXPECT_EQ(t.at(f, 2), Eigen::Vector3d(-1.5, 2.75, 1000.0) / 1000.0);
    }
  }
}

Result<C3dContents> parse_lab(const std::string& bytes, C3dReadOptions o = {}) {
  o.lab_axes = LabAxes::y_up();
  return parse_c3d(bytes, o, "synthetic.c3d");
}

TEST(C3dSynthetic, AllProcessorsAndStoragesReadTheSame) {
  for (auto proc : {C3dProcessor::intel, C3dProcessor::dec, C3dProcessor::mips}) {
    for (bool is_float : {true, false}) {
      Synth s = small_synth();
      s.proc = proc;
      s.is_float = is_float;
      s.scale = is_float ? -0.25f : 0.25f;
      const auto r = parse_lab(s.build());
      const std::string what = "processor " + std::to_string(static_cast<int>(proc)) + (is_float ? " float" : " integer");
      ASSERT_TRUE(r.ok()) << what << ": " << r.error().to_string();
      EXPECT_EQ(r->layout.processor, proc);
      EXPECT_EQ(r->layout.float_storage, is_float);
      expect_small_synth(*r, what);
    }
  }
}

TEST(C3dSynthetic, ZeroPointsCanBeKept) {
  C3dReadOptions o;
  o.zero_is_gap = false;
  const auto r = parse_lab(small_synth().build(), o);
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  EXPECT_EQ(r->trial.at(3, 2), Eigen::Vector3d::Zero());
  EXPECT_TRUE(r->trial.is_gap(2, 1));  // a negative residual stays a gap
}

TEST(C3dSynthetic, AnalogSamplesAreSkipped) {
  for (bool is_float : {true, false}) {
    Synth s = small_synth();
    s.is_float = is_float;
    s.scale = is_float ? -0.25f : 0.25f;
    s.analog_channels = 3;
    s.analog_per_point_frame = 4;  // ANALOG:RATE = 400 Hz for 100 Hz points
    const auto r = parse_lab(s.build());
    ASSERT_TRUE(r.ok()) << r.error().to_string();
    EXPECT_EQ(r->layout.analog_values_per_frame, 12u);
    EXPECT_EQ(r->layout.analog_rate_hz, 400.0);
    expect_small_synth(*r, is_float ? "float" : "integer");
  }
}

TEST(C3dSynthetic, HeaderAnalogCountDisagreeingWithParametersIsResolvedByTheFileSize) {
  Synth s = small_synth();
  s.analog_channels = 2;
  s.analog_per_point_frame = 5;
  s.header_analog = 2;  // wrong: the data holds 10 values per frame
  const auto r = parse_lab(s.build());
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  EXPECT_EQ(r->layout.analog_values_per_frame, 10u);
  EXPECT_FALSE(r->warnings.empty());
  expect_small_synth(*r, "analog mismatch");
}

TEST(C3dSynthetic, UnitsAreConvertedToMetres) {
  for (const auto& [unit, factor] : {std::pair<std::string, double>{"mm", 1000.0}, {"cm", 100.0}, {"m", 1.0}}) {
    Synth s = small_synth();
    s.units = unit;
    const auto r = parse_lab(s.build());
    ASSERT_TRUE(r.ok()) << r.error().to_string();
    EXPECT_EQ(r->trial.source_units, unit);
    EXPECT_EQ(r->trial.at(0, 0), Eigen::Vector3d(100.25, -20.5, 300.0) / factor) << unit;
  }
  Synth bad = small_synth();
  bad.units = "ft";
  const auto r = parse_lab(bad.build());
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error().message, ::testing::HasSubstr("POINT:UNITS"));
  EXPECT_TRUE(r.error().byte_offset.has_value());
}

TEST(C3dSynthetic, LabAxesMapToModelSpace) {
  const std::string bytes = small_synth().build();
  const auto z = parse_c3d(bytes);  // default: +Z up, (x, z, -y)
  ASSERT_TRUE(z.ok());
  EXPECT_EQ(z->trial.at(0, 0), Eigen::Vector3d(100.25, 300.0, 20.5) / 1000.0);
  C3dReadOptions o;
  o.lab_axes = *LabAxes::parse("y,z,x");
  const auto y = parse_c3d(bytes, o);
  ASSERT_TRUE(y.ok());
  EXPECT_EQ(y->trial.at(0, 0), Eigen::Vector3d(-20.5, 300.0, 100.25) / 1000.0);
}

TEST(C3dSynthetic, StripPrefixKeepsFullNamesWhereTheyWouldCollide) {
  Synth s = small_synth();
  s.labels = {"Anna:HEAD", "Ben:HEAD", "Anna:TOE"};
  C3dReadOptions o;
  o.strip_prefix = true;
  const auto r = parse_lab(s.build(), o);
  ASSERT_TRUE(r.ok());
  EXPECT_THAT(r->trial.marker_names, ::testing::ElementsAre("Anna:HEAD", "Ben:HEAD", "TOE"));
  EXPECT_EQ(r->warnings.size(), 2u);
}

TEST(C3dSynthetic, FirstFrameAndTimes) {
  Synth s = small_synth();
  s.first_frame = 41;
  const auto r = parse_lab(s.build());
  ASSERT_TRUE(r.ok());
  EXPECT_THAT(r->trial.frame_numbers, ::testing::ElementsAre(41, 42, 43, 44, 45));
  EXPECT_DOUBLE_EQ(r->trial.times.front(), 0.40);  // (41 - 1) / 100 Hz: frame 1 is at 0 s
  EXPECT_DOUBLE_EQ(r->trial.times.back(), 0.44);
}

TEST(C3dSynthetic, MoreThan255LabelsUseLabels2) {
  Synth s;
  for (int i = 0; i < 300; ++i) s.labels.push_back("M" + std::to_string(i));
  s.frames.assign(2, std::vector<SynthPoint>(300));
  for (int i = 0; i < 300; ++i) s.frames[1][static_cast<std::size_t>(i)] = {1.0 * i, 2.0, 3.0, 0};
  const auto r = parse_lab(s.build());
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  ASSERT_EQ(r->trial.marker_count(), 300u);
  EXPECT_EQ(r->trial.marker_names[254], "M254");
  EXPECT_EQ(r->trial.marker_names[255], "M255");
  EXPECT_EQ(r->trial.marker_names[299], "M299");
  EXPECT_EQ(r->trial.at(1, 299), Eigen::Vector3d(299.0, 2.0, 3.0) / 1000.0);
}

TEST(C3dSynthetic, LongTrialUsesTrialFields) {
  Synth s;
  s.labels = {"P"};
  constexpr std::uint32_t n = 70000;
  s.frames.resize(n);
  for (std::uint32_t f = 0; f < n; ++f) s.frames[f] = {{0.5 * (f % 1000), 1.0, 2.0, 0}};
  s.first_frame = 10;
  s.trial_fields = {{10, 10 + n - 1}};
  s.point_frames_int = static_cast<std::int16_t>(n & 0xFFFF);  // what a 16-bit POINT:FRAMES holds after wrapping
  const auto r = parse_lab(s.build());
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  ASSERT_EQ(r->trial.frame_count(), n);
  EXPECT_EQ(r->trial.frame_numbers.front(), 10);
  EXPECT_EQ(r->trial.frame_numbers.back(), 10 + 69999);
  EXPECT_EQ(r->trial.at(68999, 0).x(), 0.5 * 999 / 1000.0);
  EXPECT_DOUBLE_EQ(r->trial.times.back(), (70009.0 - 1.0) / 100.0);
}

TEST(C3dSynthetic, FramesAsRealParameter) {
  Synth s = small_synth();
  s.point_frames_real = true;
  const auto r = parse_lab(s.build());
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  expect_small_synth(*r, "POINT:FRAMES real");
}

TEST(C3dSynthetic, EventsFromHeaderAndEventGroup) {
  for (auto proc : {C3dProcessor::intel, C3dProcessor::dec, C3dProcessor::mips}) {
    Synth s = small_synth();
    s.proc = proc;
    s.header_events = {{0.5f, "RHS"}, {1.25f, "LTO"}};
    s.events = {{"Foot Strike", "Right", 0.0f, 0.75f}, {"Foot Off", "Left", 1.0f, 2.5f}};
    const auto r = parse_lab(s.build());
    ASSERT_TRUE(r.ok()) << r.error().to_string();
    ASSERT_EQ(r->events.size(), 4u);
    EXPECT_EQ(r->events[0].label, "RHS");
    EXPECT_TRUE(r->events[0].from_header);
    EXPECT_EQ(r->events[0].time_s, 0.5);
    EXPECT_EQ(r->events[1].label, "LTO");
    EXPECT_EQ(r->events[1].time_s, 1.25);
    EXPECT_EQ(r->events[2].label, "Foot Strike");
    EXPECT_EQ(r->events[2].context, "Right");
    EXPECT_FALSE(r->events[2].from_header);
    EXPECT_EQ(r->events[2].time_s, 0.75);
    EXPECT_EQ(r->events[3].context, "Left");
    EXPECT_EQ(r->events[3].time_s, 62.5);  // 1 minute 2.5 seconds
  }
}

// ---------------------------------------------------------------------------------------------
// Writer.

std::filesystem::path scratch_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("rameno_c3d_test_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

MarkerTrial synthetic_trial() {
  MarkerTrial t;
  t.format = "synthetic";
  t.rate_hz = 120.0;
  t.marker_names = {"r_acromion", "r_elbow_lat", "vt1"};
  t.resize(7, 3);
  t.lab_axes = LabAxes::z_up();
  for (std::size_t f = 0; f < 7; ++f)
    for (std::size_t m = 0; m < 3; ++m) {
      // Model-space metres whose millimetre values are float32-exact (multiples of 1/64 mm).
      const double mm_x = 250.0 + 10.0 * static_cast<double>(m) + 0.015625 * static_cast<double>(f);
      t.at(f, m) = Eigen::Vector3d(mm_x, 1400.5 - static_cast<double>(f), -37.25 * static_cast<double>(m + 1)) / 1000.0;
    }
  t.at(3, 1) = MarkerTrial::gap();
  t.at(0, 2) = MarkerTrial::gap();
  return t;
}

TEST(C3dWriter, RoundTripIsExactForFloatRepresentableMillimetres) {
  const MarkerTrial t = synthetic_trial();
  const auto dir = scratch_dir("roundtrip");
  const std::string path = (dir / "out.c3d").string();
  ASSERT_TRUE(write_c3d(path, t).ok());
  auto r = read_c3d(path);
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  EXPECT_TRUE(r->trial == t);
  EXPECT_EQ(r->trial.source_units, "mm");
  EXPECT_EQ(r->trial.format, "c3d");
  EXPECT_TRUE(r->warnings.empty()) << r->warnings.front().to_string();
  std::filesystem::remove_all(dir);
}

TEST(C3dWriter, WrittenBytesFollowTheFormat) {
  const MarkerTrial t = synthetic_trial();
  std::string b;
  ASSERT_EQ(encode_c3d(t, {}, b), std::nullopt);
  ASSERT_EQ(b.size() % 512, 0u);
  auto u16 = [&](std::size_t off) {
    return static_cast<std::uint16_t>(static_cast<std::uint8_t>(b[off]) | static_cast<std::uint8_t>(b[off + 1]) << 8);
  };
  auto f32 = [&](std::size_t off) {
    std::uint32_t u = 0;
    for (int k = 0; k < 4; ++k) u |= static_cast<std::uint32_t>(static_cast<std::uint8_t>(b[off + static_cast<std::size_t>(k)])) << (8 * k);
    return std::bit_cast<float>(u);
  };
  EXPECT_EQ(static_cast<std::uint8_t>(b[0]), 2);     // parameters in block 2
  EXPECT_EQ(static_cast<std::uint8_t>(b[1]), 0x50);  // C3D key
  EXPECT_EQ(u16(2), 3u);                              // points
  EXPECT_EQ(u16(6), 1u);                              // first frame
  EXPECT_EQ(u16(8), 7u);                              // last frame
  EXPECT_LT(f32(12), 0.0f);                           // scale negative: float storage
  EXPECT_EQ(f32(20), 120.0f);                         // rate
  EXPECT_EQ(static_cast<std::uint8_t>(b[512 + 3]), 84);  // Intel
  const std::size_t data = (u16(16) - 1u) * 512u;
  // Frame 0: marker 0 at lab (x, -z, y) of model (x, y, z), in mm; marker 2 a gap (residual -1).
  EXPECT_EQ(f32(data), 250.0f);
  EXPECT_EQ(f32(data + 4), 37.25f);
  EXPECT_EQ(f32(data + 8), 1400.5f);
  EXPECT_EQ(f32(data + 12), 0.0f);
  EXPECT_EQ(f32(data + 2 * 16 + 12), -1.0f);
  EXPECT_EQ(b.size(), (data + 7 * 3 * 16 + 511) / 512 * 512);
}

TEST(C3dWriter, RealFileRoundTripsExactly) {
  for (const auto& [path, unit] : {std::pair<std::string, std::string>{kIrsst, "mm"}, {kTennis, "m"}}) {
    auto a = read_c3d(path);
    ASSERT_TRUE(a.ok());
    std::string bytes;
    C3dWriteOptions o;
    o.units = unit;
    ASSERT_EQ(encode_c3d(a->trial, o, bytes), std::nullopt);
    auto b = parse_c3d(bytes);
    ASSERT_TRUE(b.ok()) << b.error().to_string();
    EXPECT_TRUE(b->trial == a->trial) << path;
  }
}

TEST(C3dWriter, MetresOfArbitraryDoublesRoundTripWithinFloatPrecision) {
  MarkerTrial t = synthetic_trial();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (auto& p : t.positions)
    if (p.allFinite()) p = Eigen::Vector3d(u(rng), u(rng), u(rng));
  for (const std::string unit : {"m", "mm"}) {
    std::string bytes;
    C3dWriteOptions o;
    o.units = unit;
    ASSERT_EQ(encode_c3d(t, o, bytes), std::nullopt);
    auto r = parse_c3d(bytes);
    ASSERT_TRUE(r.ok());
    ASSERT_EQ(r->trial.positions.size(), t.positions.size());
    for (std::size_t i = 0; i < t.positions.size(); ++i) {
      EXPECT_EQ(r->trial.positions[i].allFinite(), t.positions[i].allFinite());
      if (t.positions[i].allFinite()) {
        for (int k = 0; k < 3; ++k)
          EXPECT_NEAR(r->trial.positions[i][k], t.positions[i][k], 6e-8 * std::abs(t.positions[i][k]) + 1e-15);
      }
    }
  }
}

TEST(C3dWriter, LongTrialRoundTrips) {
  MarkerTrial t;
  t.rate_hz = 1000.0;
  t.marker_names = {"P"};
  t.resize(70000, 1);
  for (std::size_t f = 0; f < 70000; ++f) {
    t.frame_numbers[f] = static_cast<std::int64_t>(f) + 5;
    t.times[f] = static_cast<double>(f + 4) / 1000.0;
    t.at(f, 0) = Eigen::Vector3d(static_cast<double>(f % 100), 1.0, 2.0) / 1000.0;
  }
  t.lab_axes = LabAxes::z_up();
  std::string bytes;
  ASSERT_EQ(encode_c3d(t, {}, bytes), std::nullopt);
  auto r = parse_c3d(bytes);
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  EXPECT_EQ(r->trial.frame_count(), 70000u);
  EXPECT_TRUE(r->trial == t);
}

TEST(C3dWriter, TrialWithoutFramesRoundTrips) {
  // Found by c3d_fuzz: TRIAL:ACTUAL_START_FIELD/ACTUAL_END_FIELD cannot say "no frame", and the
  // written file of an empty trial read back with one frame it did not hold.
  MarkerTrial t;
  t.rate_hz = 100.0;
  t.marker_names = {"A", "B", "C"};
  t.resize(0, 3);
  std::string bytes;
  ASSERT_EQ(encode_c3d(t, {}, bytes), std::nullopt);
  auto r = parse_c3d(bytes);
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  EXPECT_EQ(r->trial.frame_count(), 0u);
  EXPECT_EQ(r->trial.marker_names, t.marker_names);
  // Frames without markers would read back as none (c3d_fuzz): refused.
  MarkerTrial frames_only;
  frames_only.rate_hz = 100.0;
  frames_only.resize(5, 0);
  const auto why = encode_c3d(frames_only, {}, bytes);
  ASSERT_TRUE(why.has_value());
  EXPECT_THAT(*why, ::testing::HasSubstr("5 frames but no marker"));
}

TEST(C3dWriter, RefusesWhatC3dCannotHold) {
  MarkerTrial t = synthetic_trial();
  std::string bytes;
  C3dWriteOptions ft;
  ft.units = "ft";
  EXPECT_TRUE(encode_c3d(t, ft, bytes).has_value());
  MarkerTrial holes = t;
  holes.frame_numbers[4] += 1;
  const auto e = encode_c3d(holes, {}, bytes);
  ASSERT_TRUE(e.has_value());
  EXPECT_THAT(*e, ::testing::HasSubstr("consecutive"));
  MarkerTrial no_rate = t;
  no_rate.rate_hz = 0.0;
  EXPECT_TRUE(encode_c3d(no_rate, {}, bytes).has_value());
}

TEST(C3dWriter, NeverOverwritesItsInput) {
  const auto dir = scratch_dir("input");
  const std::string path = (dir / "in.c3d").string();
  ASSERT_TRUE(write_c3d(path, synthetic_trial()).ok());
  auto r = read_c3d(path);
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(write_c3d(path, r->trial).ok());  // source_path is the target
  std::filesystem::remove_all(dir);
}

// ---------------------------------------------------------------------------------------------
// Malformed input: an error with a byte offset, never a crash, hang or huge allocation.

void expect_byte_error(const Result<C3dContents>& r, const std::string& what) {
  ASSERT_FALSE(r.ok()) << what;
  EXPECT_TRUE(r.error().byte_offset.has_value()) << what;
  EXPECT_FALSE(r.error().message.empty()) << what;
}

TEST(C3dMalformed, EmptyAndTinyFiles) {
  const auto r = parse_c3d("", {}, "empty.c3d");
  expect_byte_error(r, "empty");
  EXPECT_EQ(*r.error().byte_offset, 0u);
  EXPECT_THAT(r.error().to_string(), ::testing::StartsWith("empty.c3d: byte 0: "));
  expect_byte_error(parse_c3d(std::string(100, '\x02')), "100 bytes");
}

TEST(C3dMalformed, MissingFileIsAnError) {
  const auto r = read_c3d(kData + "no-such-file.c3d");
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error().message, ::testing::HasSubstr("no such file"));
}

TEST(C3dMalformed, TruncatedFiles) {
  const std::string full = slurp(kProbing);
  ASSERT_EQ(full.size(), 93888u);
  for (std::size_t len : {1u, 2u, 511u, 512u, 513u, 515u, 516u, 700u, 1024u, 1500u, 2047u, 2048u, 2049u, 50000u, 93887u}) {
    const auto r = parse_c3d(std::string_view(full).substr(0, len));
    expect_byte_error(r, "truncated at " + std::to_string(len));
    if (!r.ok()) {
      EXPECT_LE(*r.error().byte_offset, len);
    }
  }
  const auto r = parse_c3d(std::string_view(full).substr(0, 50000));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(*r.error().byte_offset, 50000u);
  EXPECT_THAT(r.error().message, ::testing::HasSubstr("truncated"));
}

TEST(C3dMalformed, HeaderProblems) {
  const std::string full = slurp(kProbing);
  std::string b = full;
  b[1] = 0x51;
  auto r = parse_c3d(b);
  expect_byte_error(r, "key");
  EXPECT_EQ(*r.error().byte_offset, 1u);
  b = full;
  b[0] = static_cast<char>(250);  // parameter block past the end
  r = parse_c3d(b);
  expect_byte_error(r, "parameter pointer");
  EXPECT_EQ(*r.error().byte_offset, 0u);
  b = full;
  b[0] = 0;
  expect_byte_error(parse_c3d(b), "parameter pointer 0");
  b = full;
  b[512 + 3] = 99;  // processor type
  r = parse_c3d(b);
  expect_byte_error(r, "processor");
  EXPECT_EQ(*r.error().byte_offset, 515u);
}

TEST(C3dMalformed, AbsurdCountsAreCheckedAgainstTheFileSize) {
  Synth s = small_synth();
  s.point_used = 65535;
  s.trial_fields = {{1, 0x80000000u}};  // 2^31 frames
  const std::string bytes = s.build();
  const auto r = parse_c3d(bytes);
  expect_byte_error(r, "absurd counts");
  EXPECT_EQ(*r.error().byte_offset, bytes.size());
}

TEST(C3dMalformed, HugeCountsStoredAsRealsAreRejectedBeforeAllocating) {
  Synth s = small_synth();
  s.frames.clear();  // no frames: the file size alone would not bound the labels
  s.point_used_real = 1e9;
  auto r = parse_c3d(s.build());
  expect_byte_error(r, "POINT:USED 1e9");
  EXPECT_THAT(r.error().message, ::testing::HasSubstr("POINT:USED"));
  // A huge ANALOG:USED cannot overflow the frame size: the header's count is used instead.
  Synth a = small_synth();
  a.analog_used_real = 4e15;
  const auto ra = parse_lab(a.build());
  ASSERT_TRUE(ra.ok()) << ra.error().to_string();
  EXPECT_FALSE(ra->warnings.empty());
  expect_small_synth(*ra, "ANALOG:USED 4e15");
}

TEST(C3dMalformed, ParameterWhoseDimensionsOverflow) {
  Synth s = small_synth();
  std::string b = s.build();
  // Append a parameter of 7 dimensions of 255 (about 7e16 reals) after POINT's records: rebuild
  // the section by hand with the huge record first.
  std::string sec(4, '\0');
  sec[2] = 1;
  sec[3] = 84;
  const std::string name = "HUGE";
  sec.push_back(static_cast<char>(name.size()));
  sec.push_back(1);
  sec += name;
  sec += std::string("\x0B\x00", 2);  // link: 11 bytes on
  sec.push_back(4);
  sec.push_back(7);
  sec += std::string(7, static_cast<char>(255));
  sec += std::string("\x00\x00", 2);
  sec.resize(512, '\0');
  std::string file = b.substr(0, 512) + sec + std::string(512, '\0');
  file[16] = 3;  // data block 3
  file[17] = 0;
  const auto r = parse_c3d(file);
  expect_byte_error(r, "overflowing dimensions");
  EXPECT_EQ(*r.error().byte_offset, 512u + 4 + 1 + 1 + 4 + 2 + 2 + 7);
  EXPECT_THAT(r.error().message, ::testing::HasSubstr("HUGE"));
}

TEST(C3dMalformed, CycleInParameterLinks) {
  const std::string full = slurp(kProbing);
  // The first record (a group) starts at byte 516; make its link point backwards to itself.
  std::string b = full;
  const auto name_len = static_cast<std::size_t>(std::abs(static_cast<int>(static_cast<std::int8_t>(b[516]))));
  const std::size_t link = 516 + 2 + name_len;
  const auto back = static_cast<std::uint16_t>(static_cast<std::int16_t>(-static_cast<int>(2 + name_len)));
  b[link] = static_cast<char>(back & 0xFF);
  b[link + 1] = static_cast<char>(back >> 8);
  const auto r = parse_c3d(b);
  expect_byte_error(r, "cycle");
  EXPECT_EQ(*r.error().byte_offset, link);
  // A link past the end of the file.
  b = full;
  b[link] = static_cast<char>(0xFF);
  b[link + 1] = 0x7F;
  b.resize(20000);
  expect_byte_error(parse_c3d(b), "link past the end");
}

TEST(C3dMalformed, RandomBytes) {
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<std::size_t> len(0, 4096);
  int ok = 0;
  for (int i = 0; i < 500; ++i) {
    std::string b(len(rng), '\0');
    for (char& c : b) c = static_cast<char>(byte(rng));
    if (i % 2 == 0 && b.size() > 600) {  // plausible start so the parser gets further
      b[0] = 2;
      b[1] = 0x50;
      b[512 + 3] = static_cast<char>(84 + i % 3);
    }
    const auto r = parse_c3d(b);
    if (r.ok()) {
      ++ok;
    } else {
      EXPECT_TRUE(r.error().byte_offset.has_value());
    }
  }
  EXPECT_LT(ok, 500);
}

TEST(C3dMalformed, FuzzMutatedRealFiles) {
  // Seeded byte mutations of real files: the reader either succeeds or returns an error with a
  // byte offset. Most mutations land in the header and parameter section, where the structure is.
  struct Case {
    std::string path;
    int iterations;
  };
  std::size_t successes = 0, failures = 0;
  for (const auto& c : {Case{kProbing, 4000}, Case{kIrsst, 400}}) {
    const std::string orig = slurp(c.path);
    ASSERT_FALSE(orig.empty());
    const std::size_t structure = std::min<std::size_t>(orig.size(), c.path == kIrsst ? 14336 : 2048);
    std::mt19937_64 rng(20240901);
    std::string b = orig;
    for (int i = 0; i < c.iterations; ++i) {
      b = orig;
      const int mutations = 1 + static_cast<int>(rng() % 8);
      for (int k = 0; k < mutations; ++k) {
        const std::size_t pos = (rng() % 10 < 8) ? rng() % structure : rng() % orig.size();
        switch (rng() % 4) {
          case 0: b[pos] = static_cast<char>(rng() & 0xFF); break;
          case 1: b[pos] = static_cast<char>(b[pos] ^ (1 << (rng() % 8))); break;
          case 2: b[pos] = static_cast<char>(0xFF); break;
          default: b[pos] = 0; break;
        }
      }
      if (rng() % 16 == 0) b.resize(rng() % orig.size());
      const auto r = parse_c3d(b);
      if (r.ok()) {
        ++successes;
        EXPECT_EQ(r->trial.positions.size(), r->trial.frame_count() * r->trial.marker_count());
        EXPECT_EQ(r->trial.times.size(), r->trial.frame_count());
      } else {
        ++failures;
        ASSERT_TRUE(r.error().byte_offset.has_value()) << r.error().message;
        EXPECT_LE(*r.error().byte_offset, b.size());
      }
    }
  }
  RecordProperty("fuzz_successes", static_cast<int>(successes));
  RecordProperty("fuzz_failures", static_cast<int>(failures));
  EXPECT_GT(failures, 0u);
  EXPECT_GT(successes, 0u);
}

}  // namespace
}  // namespace rameno::io
