#pragma once
/// \file
/// Kalman filtering and Rauch–Tung–Striebel (RTS) smoothing of a uniformly sampled scalar series,
/// with missing samples (NaN = no measurement), under the continuous white-noise kinematic models
/// (Bar-Shalom, Li & Kirubarajan 2001, "Estimation with Applications to Tracking and Navigation",
/// §6.2.2 and §6.2.3):
///
///   constant velocity     state s = (x, ẋ),    ẍ  = w(t), E[w(t) w(τ)] = q δ(t − τ)  (q: units²/s³)
///   constant acceleration state s = (x, ẋ, ẍ), d³x/dt³ = w(t)                         (q: units²/s⁵)
///
/// discretised exactly over the sample interval T: s_{k+1} = F s_k + w_k, w_k ~ N(0, Q) with
///
///   CV: F = [1 T; 0 1],                    Q = q [T³/3 T²/2; T²/2 T]
///   CA: F = [1 T T²/2; 0 1 T; 0 0 1],      Q = q [T⁵/20 T⁴/8 T³/6; T⁴/8 T³/3 T²/2; T³/6 T²/2 T]
///
/// and measured as y_k = x_k + v_k, v_k ~ N(0, r). The filter starts at the first measurement with
/// the mean (y, 0, 0) and a diffuse covariance κ r I (κ = 10⁸): the prior's weight on the first
/// measurements is 1/κ, so a line (CV) or a parabola (CA) is reproduced to ~10⁻⁸ of its slope.
///
/// Noise by maximum likelihood (Harvey 1989, "Forecasting, Structural Time Series Models and the
/// Kalman Filter", §3.4): the innovations e_k = y_k − x̂_{k|k−1} with variances S_k give
///
///   log L(q, r) = −½ Σ_k [log(2π S_k) + e_k² / S_k]
///
/// over every measurement but the first three (kDiffuseMeasurements: those the diffuse start
/// absorbs, the same for both models so that their likelihoods compare). Every covariance of a
/// filter run with ratio λ = q/r is r times that of the run with (λ, 1), so S_k = r S̃_k, and r
/// can be concentrated out: r̂(λ) = (1/n) Σ e_k² / S̃_k, and
///
///   log L_c(λ) = −½ [n log(2π r̂) + Σ log S̃_k + n],
///
/// a one-dimensional search over log λ (a grid every two decades, then golden-section refinement). The
/// smoothed mean depends on λ only. Internally time is counted in samples (T = 1; q T^(2m+1) with
/// m = 1 for CV and 2 for CA), so the search does not depend on the rate.
///
/// Leading and trailing samples without a measurement are returned unchanged (NaN stays NaN): a
/// line or parabola continued beyond the data is not evidence. Samples without a measurement
/// between two measured ones are bridged by the smoother (for CV, the cubic interpolation between
/// the smoothed states at the gap's ends).

#include <cstddef>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

namespace rameno::math {

enum class KalmanModel {
  constant_velocity,      ///< (x, ẋ), white acceleration
  constant_acceleration,  ///< (x, ẋ, ẍ), white jerk
};

/// "cv", "ca"; parse_kalman_model returns nullopt for any other name.
[[nodiscard]] std::string_view kalman_model_name(KalmanModel m);
[[nodiscard]] std::optional<KalmanModel> parse_kalman_model(std::string_view name);

/// The noise of a model: q in units²/s³ (CV) or units²/s⁵ (CA), r in units².
struct KalmanNoise {
  double q = 0.0;  ///< spectral density of the white driving noise (≥ 0)
  double r = 0.0;  ///< variance of one measurement (> 0)
};

/// Measurements the diffuse start absorbs, left out of every likelihood.
inline constexpr std::size_t kDiffuseMeasurements = 3;
/// Fewer finite samples than this: smoothing and filtering return the series unchanged.
inline constexpr std::size_t kMinKalmanMeasurements = 4;
/// Fewer finite samples than this: no maximum-likelihood estimate (five innovations at least).
inline constexpr std::size_t kMinNoiseEstimateMeasurements = kDiffuseMeasurements + 5;

/// Storage for the filter's states of one series (sized on first use to the series length, then
/// reused: no allocation for a series no longer than the last).
struct KalmanWorkspace {
  std::vector<double> buffer;
};

/// The log-likelihood of the innovations of `y` (sample interval dt, seconds) under `model` with
/// `noise`, as above. Throws std::invalid_argument for dt ≤ 0, r ≤ 0 or q < 0 (or non-finite).
/// Fewer than kDiffuseMeasurements + 1 measurements: 0 (no innovation counts).
[[nodiscard]] double kalman_log_likelihood(std::span<const double> y, KalmanModel model, double dt,
                                           const KalmanNoise& noise);

/// The likelihood with r concentrated out at the ratio λ = q / r (1/s³ for CV, 1/s⁵ for CA).
struct ConcentratedLikelihood {
  double log_likelihood = 0.0;  ///< log L_c(λ) = log L(λ r̂, r̂)
  double r = 0.0;               ///< r̂(λ), units²
  std::size_t innovations = 0;  ///< n
};
/// Throws std::invalid_argument for dt ≤ 0 or λ < 0 (or non-finite).
[[nodiscard]] ConcentratedLikelihood concentrated_kalman_log_likelihood(std::span<const double> y, KalmanModel model,
                                                                        double dt, double ratio);

/// A maximum-likelihood estimate of the noise.
struct KalmanNoiseEstimate {
  KalmanNoise noise;
  double log_likelihood = 0.0;  ///< at the estimate (comparable between models for the same series)
  std::size_t innovations = 0;
  /// The ratio q/r ended on a bound of the search (10⁻¹⁴ … 10⁶ per sample^(2m+1)): the series is
  /// as smooth as the model gets (lower), or shows no measurement noise the model can tell (upper).
  bool at_bound = false;
};

/// The noise of `y` by maximum likelihood over log(q/r) (allocates nothing). nullopt with fewer
/// than kMinNoiseEstimateMeasurements finite samples. A series the model fits exactly (a constant,
/// a line for CV) has r̂ = 0: the estimate is then q = r = 0, which rts_smooth accepts (it
/// reproduces such a series). Throws std::invalid_argument for dt ≤ 0.
[[nodiscard]] std::optional<KalmanNoiseEstimate> estimate_kalman_noise(std::span<const double> y, KalmanModel model,
                                                                       double dt);

/// What a filter or smoother run did.
struct KalmanRun {
  bool changed = false;         ///< false: the series was returned unchanged (fewer than kMinKalmanMeasurements)
  std::size_t measurements = 0; ///< finite samples of y
  /// RMS over the measured samples of the estimate's own standard deviation √P₀₀ (units): what the
  /// model expects the error of `out` to be. 0 for q = r = 0.
  double sd = 0.0;
};

/// The causal Kalman filter: out[k] = x̂_{k|k} (x̂_{k|k−1} in an interior gap), from the first to
/// the last measurement; outside that, out = y. `out` may be `y` itself. Throws
/// std::invalid_argument for sizes that differ, dt ≤ 0, or noise that is neither valid (r > 0,
/// q ≥ 0) nor q = r = 0.
KalmanRun kalman_filter(std::span<const double> y, std::span<double> out, KalmanModel model, double dt,
                        const KalmanNoise& noise, KalmanWorkspace& ws);

/// The RTS smoother (fixed-interval: every measurement informs every sample): out[k] = x̂_{k|N}
/// from the first to the last measurement; outside that, out = y. `out` may be `y` itself. At
/// the last measurement the smoother equals the filter. Throws as kalman_filter.
KalmanRun rts_smooth(std::span<const double> y, std::span<double> out, KalmanModel model, double dt,
                     const KalmanNoise& noise, KalmanWorkspace& ws);

}  // namespace rameno::math
