#include "rameno/math/butterworth.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace rameno::math {

Biquad zero_lag_butterworth_section(double cutoff_hz, double rate_hz) {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz))
    throw std::invalid_argument("zero_lag_butterworth_section: the rate must be positive");
  if (!(cutoff_hz > 0.0) || !(cutoff_hz < rate_hz / 2.0))
    throw std::invalid_argument("zero_lag_butterworth_section: the cut-off must be between 0 and half the rate");
  // Winter 2009 §3.4.4.3: correction for two passes, C = (2^(1/n) − 1)^(1/4) with n = 2.
  const double c = std::pow(std::sqrt(2.0) - 1.0, 0.25);
  const double wc = std::tan(std::numbers::pi * cutoff_hz / rate_hz) / c;  // pre-warped section cut-off
  // Bilinear transform of H(s) = wc² / (s² + √2 wc s + wc²) with s = (1 − z⁻¹) / (1 + z⁻¹).
  const double k1 = std::numbers::sqrt2 * wc, k2 = wc * wc;
  const double d = 1.0 + k1 + k2;
  Biquad q;
  q.b0 = k2 / d;
  q.b1 = 2.0 * k2 / d;
  q.b2 = k2 / d;
  q.a1 = 2.0 * (k2 - 1.0) / d;
  q.a2 = (1.0 - k1 + k2) / d;
  return q;
}

namespace {

/// One pass in direct form II transposed, the state started at the steady state of a constant
/// input equal to the first sample (so a constant passes through unchanged).
void pass(const Biquad& q, std::span<double> x) {
  if (x.empty()) return;
  const double x0 = x[0];
  double z2 = (q.b2 - q.a2) * x0;
  double z1 = (q.b1 - q.a1) * x0 + z2;
  for (double& v : x) {
    const double in = v;
    const double out = q.b0 * in + z1;
    z1 = q.b1 * in - q.a1 * out + z2;
    z2 = q.b2 * in - q.a2 * out;
    v = out;
  }
}

}  // namespace

void filtfilt(const Biquad& section, std::span<double> samples, std::size_t pad, std::vector<double>& scratch) {
  const std::size_t n = samples.size();
  if (n < 2) return;
  pad = std::min(pad, n - 1);
  scratch.resize(n + 2 * pad);
  // Odd reflection about the end samples: x[-k] = 2 x[0] − x[k], x[n-1+k] = 2 x[n-1] − x[n-1-k].
  for (std::size_t k = 0; k < pad; ++k) {
    scratch[pad - 1 - k] = 2.0 * samples[0] - samples[k + 1];
    scratch[pad + n + k] = 2.0 * samples[n - 1] - samples[n - 2 - k];
  }
  std::copy(samples.begin(), samples.end(), scratch.begin() + static_cast<std::ptrdiff_t>(pad));
  const std::span<double> all(scratch.data(), n + 2 * pad);
  pass(section, all);
  std::reverse(all.begin(), all.end());
  pass(section, all);
  std::reverse(all.begin(), all.end());
  std::copy(all.begin() + static_cast<std::ptrdiff_t>(pad), all.begin() + static_cast<std::ptrdiff_t>(pad + n),
            samples.begin());
}

}  // namespace rameno::math
