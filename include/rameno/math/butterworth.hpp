#pragma once
/// \file
/// Zero-lag low-pass Butterworth filtering, as biomechanics uses it
/// (Winter 2009, "Biomechanics and Motor Control of Human Movement", 4th ed., §3.4.4): one
/// second-order Butterworth section run forward and then backward over the data. The double pass
/// cancels the phase lag and squares the magnitude response, giving a fourth-order zero-lag filter
/// with |H_total(f)| = |H_2(f)|^2 = 1 / (1 + (Ω(f) / Ω_c)^4), where Ω(f) = tan(π f / f_s) is the
/// bilinear transform's pre-warped frequency.
///
/// Cut-off correction (Winter §3.4.4.3): each pass attenuates, so a section designed at the
/// requested cut-off would put the cascade's −3 dB point below it. The section's pre-warped cut-off
/// is raised to Ω_c = tan(π f_c / f_s) / C with C = (2^(1/2) − 1)^(1/4) ≈ 0.802 (two passes), so
/// that the forward-backward response is exactly 1/√2 (−3 dB) at the requested f_c. (Winter applies
/// C to f_c before pre-warping; the two agree to first order in f_c / f_s and this form is exact.)
///

#include <cstddef>
#include <span>
#include <vector>

namespace rameno::math {

/// y[n] = b0 x[n] + b1 x[n-1] + b2 x[n-2] − a1 y[n-1] − a2 y[n-2] (a0 = 1).
struct Biquad {
  double b0 = 1, b1 = 0, b2 = 0, a1 = 0, a2 = 0;
};

/// The second-order Butterworth low-pass section whose forward-backward application has its −3 dB
/// point at cutoff_hz (corrected as above). Throws std::invalid_argument unless
/// 0 < cutoff_hz < rate_hz / 2.
Biquad zero_lag_butterworth_section(double cutoff_hz, double rate_hz);

/// Runs `section` forward then backward over `samples` in place, after padding both ends with
/// `pad` odd-reflected samples (clamped to samples.size() − 1). `scratch` is reused storage (no
/// allocation once large enough).
void filtfilt(const Biquad& section, std::span<double> samples, std::size_t pad, std::vector<double>& scratch);

}  // namespace rameno::math
