#include "rameno/mocap/filter.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>
#include <random>

namespace rameno::mocap {
namespace {

using math::Biquad;
using math::filtfilt;
using math::zero_lag_butterworth_section;

constexpr double kPi = std::numbers::pi;

/// Least-squares amplitude and phase (radians) of a sinusoid of frequency f over samples [b, e).
std::pair<double, double> fit_sine(const std::vector<double>& x, double f, double fs, std::size_t b, std::size_t e) {
  Eigen::MatrixXd a(static_cast<Eigen::Index>(e - b), 3);
  Eigen::VectorXd y(static_cast<Eigen::Index>(e - b));
  for (std::size_t i = b; i < e; ++i) {
    const double t = static_cast<double>(i) / fs;
    const auto r = static_cast<Eigen::Index>(i - b);
    a(r, 0) = std::sin(2 * kPi * f * t);
    a(r, 1) = std::cos(2 * kPi * f * t);
    a(r, 2) = 1.0;
    y(r) = x[i];
  }
  const Eigen::Vector3d c = a.colPivHouseholderQr().solve(y);
  return {std::hypot(c(0), c(1)), std::atan2(c(1), c(0))};
}

/// Theory: the forward-backward cascade of a 2nd-order Butterworth is |H|² = 1 / (1 + (Ω/Ωc)^4)
/// with Ω = tan(π f / fs); its −3 dB point is at the requested fc, i.e. (Ω(fc)/Ωc)^4 = √2 − 1.
double theoretical_gain(double f, double fc, double fs) {
  const double r4 = std::pow(std::tan(kPi * f / fs) / std::tan(kPi * fc / fs), 4) * (std::sqrt(2.0) - 1.0);
  return 1.0 / (1.0 + r4);
}

std::vector<double> sine(std::size_t n, double f, double fs, double amplitude = 1.0, double phase = 0.0) {
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = amplitude * std::sin(2 * kPi * f * static_cast<double>(i) / fs + phase);
  return x;
}

TEST(LowPass, MagnitudeResponseMatchesTheForwardBackwardButterworth) {
  const double fs = 100.0, fc = 6.0;
  const Biquad q = zero_lag_butterworth_section(fc, fs);
  std::vector<double> scratch;
  for (double f : {0.5, 2.0, 4.0, 6.0, 8.0, 12.0, 20.0}) {
    std::vector<double> x = sine(6000, f, fs);
    filtfilt(q, x, 60, scratch);
    const auto [amp, phase] = fit_sine(x, f, fs, 1000, 5000);
    EXPECT_NEAR(amp, theoretical_gain(f, fc, fs), 2e-5) << f << " Hz";
  }
  // The defining property: −3 dB at the cut-off for the whole double pass.
  std::vector<double> x = sine(6000, fc, fs);
  filtfilt(q, x, 60, scratch);
  EXPECT_NEAR(fit_sine(x, fc, fs, 1000, 5000).first, 1.0 / std::sqrt(2.0), 2e-5);
}

TEST(LowPass, ZeroPhaseLag) {
  const double fs = 100.0, fc = 6.0, f = 3.0;
  const Biquad q = zero_lag_butterworth_section(fc, fs);
  std::vector<double> scratch;
  std::vector<double> x = sine(3000, f, fs, 1.0, 0.3);
  const std::vector<double> in = x;
  filtfilt(q, x, 60, scratch);
  const double in_phase = fit_sine(in, f, fs, 500, 2500).second;
  const double out_phase = fit_sine(x, f, fs, 500, 2500).second;
  EXPECT_NEAR(out_phase, in_phase, 1e-6);
  // The filtered sine peaks at the same sample as the input.
  auto argmax = [](const std::vector<double>& v, std::size_t b, std::size_t e) {
    return static_cast<std::size_t>(std::max_element(v.begin() + static_cast<std::ptrdiff_t>(b), v.begin() + static_cast<std::ptrdiff_t>(e)) - v.begin());
  };
  EXPECT_EQ(argmax(x, 1000, 1034), argmax(in, 1000, 1034));
  // A single forward pass, by contrast, lags.
  const Biquad& one = q;
  std::vector<double> y = in;
  double z1 = 0, z2 = 0;
  for (double& v : y) {
    const double o = one.b0 * v + z1;
    z1 = one.b1 * v - one.a1 * o + z2;
    z2 = one.b2 * v - one.a2 * o;
    v = o;
  }
  EXPECT_LT(fit_sine(y, f, fs, 500, 2500).second, in_phase - 0.1);
}

TEST(LowPass, DcGainIsOneAndConstantsPassUnchanged) {
  const Biquad q = zero_lag_butterworth_section(6.0, 100.0);
  EXPECT_NEAR((q.b0 + q.b1 + q.b2) / (1.0 + q.a1 + q.a2), 1.0, 1e-14);
  std::vector<double> x(200, 0.8125), scratch;
  filtfilt(q, x, 50, scratch);
  for (double v : x) EXPECT_NEAR(v, 0.8125, 1e-14);
}

TEST(LowPass, OddReflectionLimitsEdgeTransients) {
  // A ramp: with odd-reflection padding the ends stay on the ramp; without padding they bend.
  const Biquad q = zero_lag_butterworth_section(6.0, 100.0);
  std::vector<double> ramp(300), scratch;
  for (std::size_t i = 0; i < ramp.size(); ++i) ramp[i] = 0.01 * static_cast<double>(i);
  std::vector<double> padded = ramp, bare = ramp;
  filtfilt(q, padded, 50, scratch);
  filtfilt(q, bare, 0, scratch);
  double err_padded = 0, err_bare = 0;
  for (std::size_t i : {0u, 1u, 2u, 297u, 298u, 299u}) {
    err_padded = std::max(err_padded, std::abs(padded[i] - ramp[i]));
    err_bare = std::max(err_bare, std::abs(bare[i] - ramp[i]));
  }
  EXPECT_LT(err_padded, 1e-6);
  EXPECT_GT(err_bare, 1e-3);
}

MarkerTrial trial_of(const std::vector<double>& xs, double fs) {
  MarkerTrial t;
  t.rate_hz = fs;
  t.marker_names = {"m"};
  t.resize(xs.size(), 1);
  for (std::size_t f = 0; f < xs.size(); ++f) t.at(f, 0) = Eigen::Vector3d(xs[f], -xs[f], 0.5);
  return t;
}

TEST(LowPass, NoiseIsReduced) {
  const double fs = 100.0;
  const std::vector<double> clean = sine(2000, 1.5, fs, 0.05);
  std::mt19937 rng(99);
  std::normal_distribution<double> noise(0.0, 0.002);
  std::vector<double> noisy = clean;
  for (double& v : noisy) v += noise(rng);
  MarkerTrial t = trial_of(noisy, fs);
  LowPassOptions o;
  o.cutoff_hz = 6.0;
  const LowPassReport r = lowpass_filter(t, o);
  EXPECT_TRUE(r.applied);
  EXPECT_EQ(r.segments_filtered, 1u);
  double raw = 0, filtered = 0;
  for (std::size_t i = 0; i < clean.size(); ++i) {
    raw += std::pow(noisy[i] - clean[i], 2);
    filtered += std::pow(t.at(i, 0).x() - clean[i], 2);
  }
  raw = std::sqrt(raw / static_cast<double>(clean.size()));
  filtered = std::sqrt(filtered / static_cast<double>(clean.size()));
  // White noise keeps the share of its power below the cut-off: about sqrt(6/50) of its RMS.
  EXPECT_LT(filtered, 0.5 * raw);
  EXPECT_GT(filtered, 0.1 * raw);
  // The third coordinate (constant) is unchanged.
  for (std::size_t i = 0; i < clean.size(); ++i) EXPECT_NEAR(t.at(i, 0).z(), 0.5, 1e-14);
}

TEST(LowPass, GapsArePreservedAndSegmentsFilteredApart) {
  std::vector<double> xs(200, 1.0);
  for (std::size_t i = 100; i < 200; ++i) xs[i] = 3.0;
  MarkerTrial t = trial_of(xs, 100.0);
  for (std::size_t f = 95; f < 105; ++f) t.at(f, 0) = MarkerTrial::gap();
  for (std::size_t f = 150; f < 160; ++f) t.at(f, 0) = MarkerTrial::gap();
  t.at(110, 0).x() = 3.5;  // a spike in the middle segment (frames 105-149)
  LowPassOptions o;
  o.cutoff_hz = 6.0;
  const LowPassReport r = lowpass_filter(t, o);
  EXPECT_EQ(r.segments_filtered, 3u);
  EXPECT_EQ(r.segments_too_short, 0u);
  for (std::size_t f = 95; f < 105; ++f) EXPECT_TRUE(t.is_gap(f, 0));
  for (std::size_t f = 150; f < 160; ++f) EXPECT_TRUE(t.is_gap(f, 0));
  // Each side's constant stays exact: nothing bleeds across a gap.
  for (std::size_t f = 0; f < 95; ++f) EXPECT_NEAR(t.at(f, 0).x(), 1.0, 1e-13);
  for (std::size_t f = 160; f < 200; ++f) EXPECT_NEAR(t.at(f, 0).x(), 3.0, 1e-13);
  EXPECT_LT(t.at(110, 0).x(), 3.4);  // the spike is smoothed
}

TEST(LowPass, ShortSegmentsAreLeftAndReported) {
  std::vector<double> xs(60);
  for (std::size_t i = 0; i < xs.size(); ++i) xs[i] = std::sin(0.9 * static_cast<double>(i));
  MarkerTrial t = trial_of(xs, 100.0);
  for (std::size_t f = 20; f < 30; ++f) t.at(f, 0) = MarkerTrial::gap();
  for (std::size_t f = 40; f < 60; ++f) t.at(f, 0) = MarkerTrial::gap();
  const MarkerTrial before = t;
  LowPassOptions o;
  o.cutoff_hz = 6.0;  // one period = 17 frames
  const LowPassReport r = lowpass_filter(t, o);
  EXPECT_EQ(r.segments_filtered, 1u);     // frames 0-19
  EXPECT_EQ(r.segments_too_short, 1u);    // frames 30-39
  EXPECT_EQ(r.frames_unfiltered, 10u);
  EXPECT_EQ(r.short_segments_per_marker[0], 1u);
  for (std::size_t f = 30; f < 40; ++f) EXPECT_EQ(t.at(f, 0), before.at(f, 0));
  EXPECT_NE(t.at(10, 0), before.at(10, 0));
}

TEST(LowPass, OffByDefaultAndValidatesTheCutoff) {
  MarkerTrial t = trial_of(sine(100, 10.0, 100.0), 100.0);
  const MarkerTrial before = t;
  const LowPassReport r = lowpass_filter(t, LowPassOptions{});
  EXPECT_FALSE(r.applied);
  EXPECT_TRUE(t == before);
  LowPassOptions o;
  o.cutoff_hz = 50.0;
  EXPECT_THROW(lowpass_filter(t, o), std::invalid_argument);
  o.cutoff_hz = -1.0;
  EXPECT_THROW(lowpass_filter(t, o), std::invalid_argument);
}

}  // namespace
}  // namespace rameno::mocap
