#pragma once
/// \file
/// What the libFuzzer targets of tests/fuzz share: the input as a string_view, a sink the
/// optimiser cannot remove, and functions that touch every value a reader returned, so that a
/// reader which hands back a vector shorter than it claims, an uninitialised number or a dangling
/// name shows under AddressSanitizer / UndefinedBehaviorSanitizer instead of going unnoticed.
/// A failed parse must carry a message: an empty one aborts (a reader bug, docs/ARCHITECTURE.md
/// "Errors").

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

#include "rameno/io/result.hpp"
#include "rameno/mocap/marker_trial.hpp"
#include "rameno/model/skeleton.hpp"

namespace rameno::fuzz {

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

/// Where the touched values go; volatile so that the sums are computed.
inline volatile double g_sink = 0.0;

inline void sink(double v) { g_sink = g_sink + (v == v ? v : 1.0); }
inline void sink(const std::string& s) {
  std::size_t h = s.size();
  for (const char c : s) h = h * 31 + static_cast<unsigned char>(c);
  sink(static_cast<double>(h % 1000003));
}

template <class T>
inline void check_failure(const Result<T>& r) {
  if (r.ok()) return;
  const std::string text = r.error().to_string();
  sink(text);
  if (r.error().message.empty()) {
    std::fprintf(stderr, "reader failed without a message: %s\n", text.c_str());
    std::abort();
  }
}

inline void touch(const std::vector<Warning>& warnings) {
  for (const Warning& w : warnings) {
    sink(w.to_string());
    sink(static_cast<double>(w.line));
  }
}

inline void touch(const mocap::MarkerTrial& t) {
  sink(t.format);
  sink(t.rate_hz);
  sink(t.source_units);
  for (const auto& n : t.marker_names) sink(n);
  for (const auto f : t.frame_numbers) sink(static_cast<double>(f));
  for (const double v : t.times) sink(v);
  for (const auto& p : t.positions) sink(p.x() + p.y() + p.z());
  for (const auto f : t.filled) sink(f);
  for (const auto& [k, v] : t.metadata) {
    sink(k);
    sink(v);
  }
  // The accessors the rest of rameno uses, over the whole trial: at() reads frame * markers +
  // marker, so positions shorter than the counts claim shows here.
  for (std::size_t f = 0; f < t.frame_count(); ++f)
    for (std::size_t m = 0; m < t.marker_count(); ++m) sink(t.is_gap(f, m) ? 1.0 : t.at(f, m).norm());
  for (std::size_t m = 0; m < t.marker_count(); ++m) sink(static_cast<double>(mocap::gap_stats(t, m).gap_frames));
  sink(t.duration_s());
}

inline void touch(const model::Skeleton& s) {
  for (const auto& j : s.joints()) {
    sink(j.name);
    sink(j.center.sum());
    for (const double v : j.llimit) sink(v);
    for (const double v : j.ulimit) sink(v);
    sink(j.limit_orientation.coeffs().sum());
    sink(j.stiffness[0] + j.stiffness[1] + j.stiffness[2]);
    if (j.parent) sink(s.joints().at(static_cast<std::size_t>(j.parent->value)).center.x());
    for (const auto c : j.children) sink(s.joints().at(static_cast<std::size_t>(c.value)).center.y());
  }
  for (const auto& g : s.segments()) {
    sink(g.name);
    sink(g.mass + g.center_of_mass.sum());
    sink(s.joints().at(static_cast<std::size_t>(g.joint.value)).center.z());
  }
  for (const auto& site : s.sites()) {
    sink(site.name);
    sink(site.position.sum());
    sink(s.joints().at(static_cast<std::size_t>(site.joint.value)).center.z());
    if (site.segment) sink(s.segments().at(static_cast<std::size_t>(site.segment->value)).mass);
  }
}

/// Aborts, naming `what`, when something written from a parsed result does not read back.
inline void require(bool ok, const char* what) {
  if (ok) return;
  std::fprintf(stderr, "%s\n", what);
  std::abort();
}

/// a and b within a relative 1e-9 (NaN equal to NaN).
inline bool near(double a, double b) {
  if (a != a || b != b) return (a != a) == (b != b);
  if (a == b) return true;
  return std::abs(a - b) <= 1e-9 * std::max({1.0, std::abs(a), std::abs(b)});
}
template <class V>
inline bool near_all(const V& a, const V& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < static_cast<std::size_t>(a.size()); ++i)
    if (!near(a[i], b[i])) return false;
  return true;
}
inline bool near(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return std::abs(std::abs(a.coeffs().dot(b.coeffs())) - a.coeffs().norm() * b.coeffs().norm()) <= 1e-9;
}

/// The same skeleton up to floating-point rounding: names, hierarchy, attachments and H-Anim
/// information exactly, numbers within a relative 1e-9. A model written as X3D stores rotations
/// as axis and angle, whose conversion from a quaternion and back is not exact to the last bit
/// (a folded rest rotation of 5.7e15 rad came back 6e-17 away: found by vrml_fuzz).
inline bool same_skeleton(const model::Skeleton& a, const model::Skeleton& b) {
  if (a.joints().size() != b.joints().size() || a.segments().size() != b.segments().size() ||
      a.sites().size() != b.sites().size())
    return false;
  const auto& ia = a.info();
  const auto& ib = b.info();
  if (ia.name != ib.name || ia.version != ib.version || ia.loa != ib.loa || ia.info != ib.info ||
      !near_all(ia.translation, ib.translation) || !near(ia.rotation, ib.rotation))
    return false;
  for (std::size_t i = 0; i < a.joints().size(); ++i) {
    const auto& x = a.joints()[i];
    const auto& y = b.joints()[i];
    if (x.name != y.name || x.parent != y.parent || x.children != y.children || !near_all(x.center, y.center) ||
        !near_all(x.llimit, y.llimit) || !near_all(x.ulimit, y.ulimit) || !near(x.limit_orientation, y.limit_orientation) ||
        !near_all(x.stiffness, y.stiffness))
      return false;
  }
  for (std::size_t i = 0; i < a.segments().size(); ++i) {
    const auto& x = a.segments()[i];
    const auto& y = b.segments()[i];
    if (x.name != y.name || x.joint != y.joint || !near(x.mass, y.mass) || !near_all(x.center_of_mass, y.center_of_mass))
      return false;
  }
  for (std::size_t i = 0; i < a.sites().size(); ++i) {
    const auto& x = a.sites()[i];
    const auto& y = b.sites()[i];
    if (x.name != y.name || x.joint != y.joint || x.segment != y.segment || !near_all(x.position, y.position)) return false;
  }
  return true;
}

}  // namespace rameno::fuzz
