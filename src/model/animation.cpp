#include "rameno/model/animation.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "rameno/math/butterworth.hpp"
#include "rameno/math/douglas_peucker.hpp"
#include "rameno/math/rotation.hpp"
#include "rameno/math/slerp.hpp"

namespace rameno::model {

namespace {

constexpr double kMovingTolerance = 1e-9;  // rad: a joint whose rotation never exceeds this is at rest

void check_fits(const Skeleton& s, const Motion& m, const char* who) {
  m.validate();
  if (m.joint_count != s.joint_count())
    throw std::invalid_argument(std::string(who) + ": the motion is for " + std::to_string(m.joint_count) +
                                " joints, the skeleton has " + std::to_string(s.joint_count()));
}

std::vector<double> key_fractions(const Motion& m) {
  std::vector<double> k(m.frame_count(), 0.0);
  const double d = m.duration();
  for (std::size_t f = 0; f < k.size(); ++f) k[f] = d > 0.0 ? (m.times[f] - m.times.front()) / d : 0.0;
  if (d > 0.0) k.back() = 1.0;  // exactly, whatever the rounding
  return k;
}

template <class T>
void pick(const std::vector<std::size_t>& kept, const std::vector<double>& fractions, const std::vector<T>& values,
          std::vector<double>& keys_out, std::vector<T>& values_out) {
  keys_out.clear();
  values_out.clear();
  for (const std::size_t i : kept) {
    keys_out.push_back(fractions[i]);
    values_out.push_back(values[i]);
  }
}

}  // namespace

SmoothingReport smooth_motion(Motion& m, double cutoff_hz) {
  m.validate();
  SmoothingReport rep;
  rep.cutoff_hz = cutoff_hz;
  const std::size_t n = m.frame_count();
  if (!(cutoff_hz > 0.0) || !std::isfinite(cutoff_hz))
    throw std::invalid_argument("smooth_motion: the cut-off must be a positive frequency in Hz");
  if (n < 4) return rep;
  const double step = m.duration() / static_cast<double>(n - 1);
  if (!(step > 0.0)) throw std::invalid_argument("smooth_motion: the frames have no time step");
  for (std::size_t f = 1; f < n; ++f)
    if (std::abs((m.times[f] - m.times[f - 1]) - step) > 0.01 * step)
      throw std::invalid_argument("smooth_motion: the frames are not evenly spaced in time (frame " +
                                  std::to_string(m.frame_numbers[f]) + "), so no filter rate applies");
  rep.rate_hz = 1.0 / step;
  if (!(cutoff_hz < rep.rate_hz / 2.0))
    throw std::invalid_argument("smooth_motion: the cut-off " + std::to_string(cutoff_hz) +
                                " Hz is not below half the frame rate (" + std::to_string(rep.rate_hz / 2.0) + " Hz)");
  const math::Biquad section = math::zero_lag_butterworth_section(cutoff_hz, rep.rate_hz);
  rep.pad_frames = static_cast<std::size_t>(std::ceil(3.0 * rep.rate_hz / cutoff_hz));
  rep.applied = true;

  std::vector<double> line(n), scratch;
  const auto smooth_quaternions = [&](std::vector<Eigen::Quaterniond>& curve, std::optional<JointId> joint) {
    std::vector<Eigen::Quaterniond> original = curve;
    math::make_sign_continuous(curve);
    for (int c = 0; c < 4; ++c) {
      for (std::size_t f = 0; f < n; ++f) line[f] = curve[f].coeffs()[c];
      math::filtfilt(section, line, rep.pad_frames, scratch);
      for (std::size_t f = 0; f < n; ++f) curve[f].coeffs()[c] = line[f];
    }
    for (std::size_t f = 0; f < n; ++f) {
      curve[f].normalize();
      const double change = math::angle_between(curve[f], original[f]);
      if (change > rep.max_rotation_change_rad) {
        rep.max_rotation_change_rad = change;
        rep.max_rotation_joint = joint;
        rep.max_rotation_frame = f;
      }
    }
  };
  smooth_quaternions(m.root_rotation, std::nullopt);
  for (std::size_t j = 0; j < m.joint_count; ++j) {
    const JointId id{static_cast<std::int32_t>(j)};
    if (!m.joint_moves(id)) continue;  // the identity filters to itself
    std::vector<Eigen::Quaterniond> curve = m.joint_curve(id);
    smooth_quaternions(curve, id);
    for (std::size_t f = 0; f < n; ++f) m.rotation(f, id) = curve[f];
  }
  const std::vector<Eigen::Vector3d> translation = m.root_translation;
  for (int c = 0; c < 3; ++c) {
    for (std::size_t f = 0; f < n; ++f) line[f] = m.root_translation[f][c];
    math::filtfilt(section, line, rep.pad_frames, scratch);
    for (std::size_t f = 0; f < n; ++f) m.root_translation[f][c] = line[f];
  }
  for (std::size_t f = 0; f < n; ++f)
    rep.max_translation_change_m = std::max(rep.max_translation_change_m, (m.root_translation[f] - translation[f]).norm());
  return rep;
}

Keyframes make_keyframes(const Skeleton& s, const Motion& m, const KeyReduction& reduction) {
  check_fits(s, m, "make_keyframes");
  const std::size_t n = m.frame_count();
  if (n == 0) throw std::invalid_argument("make_keyframes: the motion has no frame");
  Keyframes out;
  out.cycle_interval_s = m.duration() > 0.0 ? m.duration() : 1.0;
  const std::vector<double> fractions = key_fractions(m);
  const auto all = [](std::size_t count) {
    std::vector<std::size_t> v(count);
    for (std::size_t i = 0; i < count; ++i) v[i] = i;
    return v;
  };
  const auto reduce_positions = [&](const std::vector<Eigen::Vector3d>& p, const std::vector<double>& t) {
    return reduction.position_m ? math::reduce_position_keys(p, t, *reduction.position_m) : all(p.size());
  };
  const auto reduce_rotations = [&](const std::vector<Eigen::Quaterniond>& q) {
    return reduction.rotation_rad ? math::reduce_rotation_keys(q, m.times, *reduction.rotation_rad) : all(q.size());
  };

  // Root: translation t = T + P c − c and rotation P · R_0 (see Keyframes).
  const JointId root = s.root();
  const Eigen::Vector3d c = s.joint(root).center;
  std::vector<Eigen::Vector3d> root_t(n);
  std::vector<Eigen::Quaterniond> root_r(n);
  for (std::size_t f = 0; f < n; ++f) {
    root_t[f] = m.root_translation[f] + m.root_rotation[f] * c - c;
    root_r[f] = (m.root_rotation[f] * m.rotation(f, root)).normalized();
  }
  math::make_sign_continuous(root_r);
  {
    const auto kept = reduce_positions(root_t, m.times);
    pick(kept, fractions, root_t, out.root_translation.keys, out.root_translation.values);
    out.root_translation.samples = n;
    out.position_stats.curves += 1;
    out.position_stats.samples += n;
    out.position_stats.keys += kept.size();
  }
  const auto add_rotation = [&](JointId j, std::vector<Eigen::Quaterniond> curve) {
    math::make_sign_continuous(curve);
    RotationKeys rk;
    rk.joint = j;
    rk.samples = n;
    const auto kept = reduce_rotations(curve);
    pick(kept, fractions, curve, rk.keys, rk.values);
    out.rotation_stats.curves += 1;
    out.rotation_stats.samples += n;
    out.rotation_stats.keys += kept.size();
    out.rotations.push_back(std::move(rk));
  };
  add_rotation(root, root_r);
  for (std::size_t j = 1; j < s.joint_count(); ++j) {
    const JointId id{static_cast<std::int32_t>(j)};
    if (m.joint_moves(id, kMovingTolerance)) add_rotation(id, m.joint_curve(id));
  }

  // Measured markers: only the frames where the marker was seen.
  for (std::size_t k = 0; k < m.marker_count(); ++k) {
    std::vector<Eigen::Vector3d> p;
    std::vector<double> t, frac;
    for (std::size_t f = 0; f < n; ++f) {
      const Eigen::Vector3d& x = m.marker(f, k);
      if (!x.allFinite()) continue;
      p.push_back(x);
      t.push_back(m.times[f]);
      frac.push_back(fractions[f]);
    }
    if (p.empty()) continue;
    PositionKeys pk;
    pk.samples = p.size();
    const auto kept = reduce_positions(p, t);
    pick(kept, frac, p, pk.keys, pk.values);
    out.position_stats.curves += 1;
    out.position_stats.samples += p.size();
    out.position_stats.keys += kept.size();
    out.markers.emplace_back(m.marker_names[k], std::move(pk));
  }
  return out;
}

std::vector<Eigen::Vector3d> continuous_euler(std::span<const Eigen::Quaterniond> curve, math::EulerSequence sequence) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(curve.size());
  for (const auto& q : curve) {
    const Eigen::Vector3d a = math::euler_decompose(sequence, math::matrix_from_quat(q));
    out.push_back(out.empty() ? a : math::euler_closest(sequence, a, out.back()));
  }
  return out;
}

}  // namespace rameno::model
