#include "rameno/math/kalman.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace rameno::math {

std::string_view kalman_model_name(KalmanModel m) {
  return m == KalmanModel::constant_velocity ? "cv" : "ca";
}

std::optional<KalmanModel> parse_kalman_model(std::string_view name) {
  if (name == "cv") return KalmanModel::constant_velocity;
  if (name == "ca") return KalmanModel::constant_acceleration;
  return std::nullopt;
}

namespace {

// The prior covariance of the first state, in units of r (diffuse: 1/κ of weight on the prior).
constexpr double kDiffuse = 1e8;
// The search over log10 of the ratio q/r in samples (q T^(2m+1) / r): a grid every two decades
// (the likelihood varies over decades: its peak is several wide), then golden-section search
// within a grid step either side of the grid's best.
constexpr double kLogRatioMin = -14.0, kLogRatioMax = 6.0;
constexpr double kLogRatioStep = 2.0, kLogRatioTolerance = 5e-3;

// Time counted in samples (T = 1): the state is (x, x' T, x'' T²), so F and Q have no T in them
// and the spectral density enters as q T^(2m+1) (header).
template <int N>
struct Model {
  using Vec = Eigen::Matrix<double, N, 1>;
  using Mat = Eigen::Matrix<double, N, N>;
  Mat F, Q1;  // transition; Q for unit spectral density (in samples)
  Model() {
    if constexpr (N == 2) {
      F << 1, 1, 0, 1;
      Q1 << 1.0 / 3, 1.0 / 2, 1.0 / 2, 1;
    } else {
      F << 1, 1, 0.5, 0, 1, 1, 0, 0, 1;
      Q1 << 1.0 / 20, 1.0 / 8, 1.0 / 6, 1.0 / 8, 1.0 / 3, 1.0 / 2, 1.0 / 6, 1.0 / 2, 1;
    }
  }
};

// q in samples: q T^(2m+1) (m = 1 for CV, 2 for CA).
double q_in_samples(KalmanModel m, double q, double dt) {
  return m == KalmanModel::constant_velocity ? q * dt * dt * dt : q * std::pow(dt, 5);
}
double q_from_samples(KalmanModel m, double qs, double dt) {
  return m == KalmanModel::constant_velocity ? qs / (dt * dt * dt) : qs / std::pow(dt, 5);
}

void check_dt(double dt, const char* who) {
  if (!(dt > 0.0) || !std::isfinite(dt)) throw std::invalid_argument(std::string(who) + ": the sample interval must be positive");
}

// First and last finite sample, and how many there are.
struct Span {
  std::size_t first = 0, last = 0, count = 0;
};
Span measured(std::span<const double> y) {
  Span s;
  for (std::size_t k = 0; k < y.size(); ++k) {
    if (!std::isfinite(y[k])) continue;
    if (s.count == 0) s.first = k;
    s.last = k;
    ++s.count;
  }
  return s;
}

// Sums over the innovations after the diffuse start: Σ e²/S, Σ log S, their number.
struct Innovations {
  double weighted_sq = 0.0, log_s = 0.0;
  std::size_t n = 0;
};

// Σ log S without a logarithm per sample (a third of the likelihood's time): the product of four
// factors at a time, its binary exponent taken out (S within 10^±75 stays in range).
struct LogSum {
  double mantissa = 1.0;
  long exponent = 0;
  int pending = 0;
  void add(double s) {
    mantissa *= s;
    if (++pending == 4) normalise();
  }
  void normalise() {
    int e = 0;
    mantissa = std::frexp(mantissa, &e);
    exponent += e;
    pending = 0;
  }
  [[nodiscard]] double value() {
    normalise();
    return std::log(mantissa) + static_cast<double>(exponent) * std::numbers::ln2;
  }
};

// The filter's state written out for the two models (the covariance's unique entries; F's
// structure turns F P Fᵀ into additions): the likelihood's pass runs tens of times per series.
// rts_smooth and kalman_filter use the matrix form (Model), a second implementation of the same.
struct CvState {
  double x0 = 0, x1 = 0;
  double p00 = 0, p01 = 0, p11 = 0;
  double k0 = 0, k1 = 0;  // the last update's gain
  void init(double y, double p) {
    x0 = y;
    p00 = p11 = p;
  }
  void predict_mean() { x0 += x1; }
  void predict_cov(double q) {
    p00 += 2 * p01 + p11 + q / 3;
    p01 += p11 + q / 2;
    p11 += q;
  }
  [[nodiscard]] double variance() const { return p00; }
  void update(double e, double s) {
    k0 = p00 / s;
    k1 = p01 / s;
    p11 -= k1 * p01;
    p01 -= k1 * p00;
    p00 -= k0 * p00;
    update_mean(e);
  }
  void update_mean(double e) {
    x0 += k0 * e;
    x1 += k1 * e;
  }
  [[nodiscard]] bool same_covariance(const CvState& o, double tol) const {
    const double scale = std::max({std::abs(p00), std::abs(p01), std::abs(p11)});
    return std::max({std::abs(p00 - o.p00), std::abs(p01 - o.p01), std::abs(p11 - o.p11)}) <= tol * scale;
  }
};

struct CaState {
  double x0 = 0, x1 = 0, x2 = 0;
  double p00 = 0, p01 = 0, p02 = 0, p11 = 0, p12 = 0, p22 = 0;
  double k0 = 0, k1 = 0, k2 = 0;
  void init(double y, double p) {
    x0 = y;
    p00 = p11 = p22 = p;
  }
  void predict_mean() {
    x0 += x1 + 0.5 * x2;
    x1 += x2;
  }
  void predict_cov(double q) {
    const double a00 = p00 + p01 + 0.5 * p02, a01 = p01 + p11 + 0.5 * p12, a02 = p02 + p12 + 0.5 * p22;
    const double a11 = p11 + p12, a12 = p12 + p22;
    p00 = a00 + a01 + 0.5 * a02 + q / 20;
    p01 = a01 + a02 + q / 8;
    p02 = a02 + q / 6;
    p11 = a11 + a12 + q / 3;
    p12 = a12 + q / 2;
    p22 += q;
  }
  [[nodiscard]] double variance() const { return p00; }
  void update(double e, double s) {
    k0 = p00 / s;
    k1 = p01 / s;
    k2 = p02 / s;
    p22 -= k2 * p02;
    p12 -= k2 * p01;
    p11 -= k1 * p01;
    p02 -= k2 * p00;
    p01 -= k1 * p00;
    p00 -= k0 * p00;
    update_mean(e);
  }
  void update_mean(double e) {
    x0 += k0 * e;
    x1 += k1 * e;
    x2 += k2 * e;
  }
  [[nodiscard]] bool same_covariance(const CaState& o, double tol) const {
    const double scale = std::max({std::abs(p00), std::abs(p01), std::abs(p02), std::abs(p11), std::abs(p12), std::abs(p22)});
    return std::max({std::abs(p00 - o.p00), std::abs(p01 - o.p01), std::abs(p02 - o.p02), std::abs(p11 - o.p11),
                     std::abs(p12 - o.p12), std::abs(p22 - o.p22)}) <= tol * scale;
  }
};

// The forward pass with process noise qs (samples) and measurement variance r: covariances in
// the units of y². Keeps only the running state (no storage): the likelihood's pass.
//
// Steady state: once the predicted covariances of two consecutive measured samples agree to
// kSteady, the gain and S stay as they are until the next gap (a run of measurements without a
// gap is a time-invariant filter), and the covariance recursion is skipped.
template <class State>
Innovations innovations(std::span<const double> y, const Span& sp, double qs, double r) {
  constexpr double kSteady = 1e-13;
  State st;
  st.init(y[sp.first], kDiffuse * r);
  State prev = st, post = st;  // the predicted covariance of the previous measurement; the steady posterior
  Innovations out;
  LogSum log_s;
  std::size_t seen = 0;
  bool steady = false, chained = false;
  double inv_s_steady = 0.0, log_s_steady = 0.0;
  std::size_t steady_n = 0;  // innovations of the current steady run (each log S = log_s_steady)
  for (std::size_t k = sp.first; k <= sp.last; ++k) {
    if (k != sp.first) {
      st.predict_mean();
      if (!steady) st.predict_cov(qs);
    }
    if (!std::isfinite(y[k])) {
      if (steady) {  // the prediction the steady run skipped
        const State mean = st;
        st = post;
        st.x0 = mean.x0;
        st.x1 = mean.x1;
        if constexpr (requires { st.x2; }) st.x2 = mean.x2;
        st.predict_cov(qs);
      }
      steady = chained = false;
      continue;
    }
    const double e = y[k] - st.x0;
    if (steady) {
      st.update_mean(e);
      out.weighted_sq += e * e * inv_s_steady;
      ++steady_n;
      ++out.n;
      continue;
    }
    const double s = st.variance() + r;
    const bool converged = chained && seen >= kDiffuseMeasurements && st.same_covariance(prev, kSteady);
    prev = st;
    st.update(e, s);
    if (++seen > kDiffuseMeasurements) {
      out.weighted_sq += e * e / s;
      log_s.add(s);
      ++out.n;
    }
    chained = true;
    if (converged) {
      steady = true;
      out.log_s += static_cast<double>(steady_n) * log_s_steady;  // the previous steady run's
      steady_n = 0;
      inv_s_steady = 1.0 / s;
      log_s_steady = std::log(s);
      post = st;
    }
  }
  out.log_s += static_cast<double>(steady_n) * log_s_steady + log_s.value();
  return out;
}

Innovations innovations(std::span<const double> y, const Span& sp, KalmanModel model, double qs, double r) {
  return model == KalmanModel::constant_velocity ? innovations<CvState>(y, sp, qs, r) : innovations<CaState>(y, sp, qs, r);
}

constexpr double kLog2Pi = 1.8378770664093453;  // log(2π)

// log L_c at log10 of the ratio in samples; r̂ through *r.
double concentrated(std::span<const double> y, const Span& sp, KalmanModel model, double log_ratio, double* r,
                    std::size_t* n = nullptr) {
  const Innovations in = innovations(y, sp, model, std::pow(10.0, log_ratio), 1.0);
  if (n) *n = in.n;
  if (in.n == 0) {
    *r = 0.0;
    return 0.0;
  }
  const double nn = static_cast<double>(in.n);
  *r = in.weighted_sq / nn;
  // A series the model reproduces exactly (all innovations 0): infinitely likely at r = 0.
  if (!(*r > 0.0)) return std::numeric_limits<double>::infinity();
  return -0.5 * (nn * (kLog2Pi + std::log(*r)) + in.log_s + nn);
}

// Noise (q in samples, r) in units of r: the smoother's mean depends on λ = qs / r only. q = r =
// 0 (a series the model fits exactly) runs with λ = 1 and reports a zero deviation.
struct Unit {
  double lambda = 1.0, r = 0.0;
};
Unit unit_of(KalmanModel model, double dt, const KalmanNoise& noise, const char* who) {
  check_dt(dt, who);
  if (noise.q == 0.0 && noise.r == 0.0) return Unit{};
  if (!(noise.r > 0.0) || !std::isfinite(noise.r) || !(noise.q >= 0.0) || !std::isfinite(noise.q))
    throw std::invalid_argument(std::string(who) + ": the noise must have r > 0 and q >= 0 (or q = r = 0)");
  return Unit{q_in_samples(model, noise.q, dt) / noise.r, noise.r};
}

// Per sample in the workspace: predicted mean and covariance, filtered mean and covariance.
template <int N>
constexpr std::size_t kStride = 2 * N + 2 * N * N;

// The forward pass over [first, last] with r = 1 and process noise λ (samples), storing every
// sample's predicted and filtered state in buf (the smoother's backward pass reads them).
template <int N>
void forward_store(std::span<const double> y, const Span& sp, double lambda, double* buf) {
  static const Model<N> m;
  using Vec = typename Model<N>::Vec;
  using Mat = typename Model<N>::Mat;
  const Mat Q = lambda * m.Q1;
  Vec x = Vec::Zero();
  x(0) = y[sp.first];
  Mat P = kDiffuse * Mat::Identity();
  for (std::size_t k = sp.first; k <= sp.last; ++k) {
    double* s = buf + (k - sp.first) * kStride<N>;
    Eigen::Map<Vec> xp(s), xf(s + N);
    Eigen::Map<Mat> Pp(s + 2 * N), Pf(s + 2 * N + N * N);
    if (k != sp.first) {
      x = m.F * x;
      P = m.F * P * m.F.transpose() + Q;
    }
    xp = x;
    Pp = P;
    if (std::isfinite(y[k])) {
      const double e = y[k] - x(0);
      const double sk = P(0, 0) + 1.0;
      const Vec pc = P.col(0);
      x += pc * (e / sk);
      P -= pc * pc.transpose() / sk;
      P = 0.5 * (P + P.transpose()).eval();
    }
    xf = x;
    Pf = P;
  }
}

std::size_t stride(KalmanModel model) {
  return model == KalmanModel::constant_velocity ? kStride<2> : kStride<3>;
}

void prepare(std::span<const double> y, std::span<double> out, const char* who) {
  if (y.size() != out.size()) throw std::invalid_argument(std::string(who) + ": the output has the wrong size");
}

template <int N>
KalmanRun filter_impl(std::span<const double> y, std::span<double> out, const Span& sp, const Unit& u, double* buf) {
  forward_store<N>(y, sp, u.lambda, buf);
  KalmanRun run{true, sp.count, 0.0};
  double var = 0.0;
  for (std::size_t k = sp.first; k <= sp.last; ++k) {
    const double* s = buf + (k - sp.first) * kStride<N>;
    const bool meas = std::isfinite(y[k]);
    out[k] = s[N];  // filtered mean's x (the prediction in a gap: the filter leaves it as predicted)
    if (meas) var += s[2 * N + N * N];
  }
  run.sd = std::sqrt(u.r * var / static_cast<double>(sp.count));
  return run;
}

template <int N>
KalmanRun smooth_impl(std::span<const double> y, std::span<double> out, const Span& sp, const Unit& u, double* buf) {
  static const Model<N> m;
  using Vec = typename Model<N>::Vec;
  using Mat = typename Model<N>::Mat;
  forward_store<N>(y, sp, u.lambda, buf);
  // Measured or not, read before out[k] is written: out may be y.
  double var = 0.0;
  const double* last = buf + (sp.last - sp.first) * kStride<N>;
  Vec xs = Eigen::Map<const Vec>(last + N);
  Mat Ps = Eigen::Map<const Mat>(last + 2 * N + N * N);
  var += Ps(0, 0);
  out[sp.last] = xs(0);
  for (std::size_t k = sp.last; k-- > sp.first;) {
    const double* s = buf + (k - sp.first) * kStride<N>;
    const double* n = s + kStride<N>;
    const Eigen::Map<const Vec> xf(s + N), xp_next(n);
    const Eigen::Map<const Mat> Pf(s + 2 * N + N * N), Pp_next(n + 2 * N);
    // C = Pf Fᵀ Pp⁻¹ (Pp symmetric positive definite): Cᵀ = Pp⁻¹ (F Pf).
    const Mat C = Pp_next.ldlt().solve(m.F * Pf).transpose();
    xs = xf + C * (xs - xp_next);
    Ps = Pf + C * (Ps - Pp_next) * C.transpose();
    const bool meas = std::isfinite(y[k]);
    out[k] = xs(0);
    if (meas) var += Ps(0, 0);
  }
  return KalmanRun{true, sp.count, std::sqrt(u.r * std::max(0.0, var) / static_cast<double>(sp.count))};
}

template <class Impl2, class Impl3>
KalmanRun run(std::span<const double> y, std::span<double> out, KalmanModel model, double dt, const KalmanNoise& noise,
              KalmanWorkspace& ws, const char* who, Impl2 impl2, Impl3 impl3) {
  prepare(y, out, who);
  const Unit u = unit_of(model, dt, noise, who);
  const Span sp = measured(y);
  if (sp.count < kMinKalmanMeasurements) {
    if (out.data() != y.data()) std::copy(y.begin(), y.end(), out.begin());
    return KalmanRun{false, sp.count, 0.0};
  }
  // A series the model fits exactly (q = r = 0) without a gap to bridge: it is its own estimate.
  if (u.r == 0.0 && sp.count == sp.last - sp.first + 1) {
    if (out.data() != y.data()) std::copy(y.begin(), y.end(), out.begin());
    return KalmanRun{true, sp.count, 0.0};
  }
  const std::size_t need = (sp.last - sp.first + 1) * stride(model);
  if (ws.buffer.size() < need) ws.buffer.resize(need);
  // Outside the measured span the series is unchanged.
  if (out.data() != y.data()) {
    std::copy(y.begin(), y.begin() + static_cast<std::ptrdiff_t>(sp.first), out.begin());
    std::copy(y.begin() + static_cast<std::ptrdiff_t>(sp.last + 1), y.end(),
              out.begin() + static_cast<std::ptrdiff_t>(sp.last + 1));
  }
  return model == KalmanModel::constant_velocity ? impl2(y, out, sp, u, ws.buffer.data())
                                                 : impl3(y, out, sp, u, ws.buffer.data());
}

}  // namespace

double kalman_log_likelihood(std::span<const double> y, KalmanModel model, double dt, const KalmanNoise& noise) {
  check_dt(dt, "kalman_log_likelihood");
  if (!(noise.r > 0.0) || !std::isfinite(noise.r) || !(noise.q >= 0.0) || !std::isfinite(noise.q))
    throw std::invalid_argument("kalman_log_likelihood: the noise must have r > 0 and q >= 0");
  const Span sp = measured(y);
  if (sp.count <= kDiffuseMeasurements) return 0.0;
  const Innovations in = innovations(y, sp, model, q_in_samples(model, noise.q, dt), noise.r);
  return -0.5 * (static_cast<double>(in.n) * kLog2Pi + in.log_s + in.weighted_sq);
}

ConcentratedLikelihood concentrated_kalman_log_likelihood(std::span<const double> y, KalmanModel model, double dt,
                                                          double ratio) {
  check_dt(dt, "concentrated_kalman_log_likelihood");
  if (!(ratio >= 0.0) || !std::isfinite(ratio))
    throw std::invalid_argument("concentrated_kalman_log_likelihood: the ratio q/r must be >= 0");
  const Span sp = measured(y);
  ConcentratedLikelihood c;
  if (sp.count <= kDiffuseMeasurements) return c;
  const Innovations in = innovations(y, sp, model, q_in_samples(model, ratio, dt), 1.0);
  c.innovations = in.n;
  const double nn = static_cast<double>(in.n);
  c.r = in.weighted_sq / nn;
  c.log_likelihood = c.r > 0.0 ? -0.5 * (nn * (kLog2Pi + std::log(c.r)) + in.log_s + nn)
                               : std::numeric_limits<double>::infinity();
  return c;
}

std::optional<KalmanNoiseEstimate> estimate_kalman_noise(std::span<const double> y, KalmanModel model, double dt) {
  check_dt(dt, "estimate_kalman_noise");
  const Span sp = measured(y);
  if (sp.count < kMinNoiseEstimateMeasurements) return std::nullopt;
  double r = 0.0;
  auto f = [&](double lr) { return concentrated(y, sp, model, lr, &r); };
  // The grid first: the likelihood need not be unimodal over twenty decades.
  double best_lr = kLogRatioMin, best = -std::numeric_limits<double>::infinity();
  for (double lr = kLogRatioMin; lr <= kLogRatioMax + 1e-9; lr += kLogRatioStep) {
    const double v = f(lr);
    if (v > best) {
      best = v;
      best_lr = lr;
    }
    if (std::isinf(v)) break;  // every innovation 0: nothing is more likely
  }
  KalmanNoiseEstimate est;
  if (std::isinf(best)) {
    // Every innovation is 0: the series is what the model predicts exactly (e.g. a constant).
    est.log_likelihood = best;
    est.innovations = sp.count - kDiffuseMeasurements;
    return est;
  }
  // Golden-section search for the maximum within a grid step of the grid's best (clipped to the bounds).
  double a = std::max(kLogRatioMin, best_lr - kLogRatioStep), b = std::min(kLogRatioMax, best_lr + kLogRatioStep);
  constexpr double g = 0.6180339887498949;  // (√5 − 1) / 2
  double c = b - g * (b - a), d = a + g * (b - a);
  double fc = f(c), fd = f(d);
  while (b - a > kLogRatioTolerance) {
    if (fc > fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - g * (b - a);
      fc = f(c);
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + g * (b - a);
      fd = f(d);
    }
  }
  double lr = 0.5 * (a + b);
  double flr = f(lr);
  if (best > flr) {  // the grid point itself (a bound, or a flat likelihood)
    lr = best_lr;
    flr = best;
  }
  std::size_t n = 0;
  flr = concentrated(y, sp, model, lr, &r, &n);
  est.noise.r = r;
  est.noise.q = q_from_samples(model, std::pow(10.0, lr), dt) * r;
  est.log_likelihood = flr;
  est.innovations = n;
  est.at_bound = lr <= kLogRatioMin + 2 * kLogRatioTolerance || lr >= kLogRatioMax - 2 * kLogRatioTolerance;
  return est;
}

KalmanRun kalman_filter(std::span<const double> y, std::span<double> out, KalmanModel model, double dt,
                        const KalmanNoise& noise, KalmanWorkspace& ws) {
  return run(y, out, model, dt, noise, ws, "kalman_filter", filter_impl<2>, filter_impl<3>);
}

KalmanRun rts_smooth(std::span<const double> y, std::span<double> out, KalmanModel model, double dt,
                     const KalmanNoise& noise, KalmanWorkspace& ws) {
  return run(y, out, model, dt, noise, ws, "rts_smooth", smooth_impl<2>, smooth_impl<3>);
}

}  // namespace rameno::math
