#include "rameno/anatomy/rhythm.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "rameno/math/angle.hpp"
#include "rameno/math/euler.hpp"

namespace rameno::anatomy {

using math::deg_to_rad;
using math::rad_to_deg;

Eigen::Matrix3d humerothoracic_rotation(const HumerothoracicAngles& a) {
  return math::euler_compose(math::kYXY, Eigen::Vector3d(a.plane_of_elevation, -a.elevation, a.axial_rotation));
}

HumerothoracicAngles humerothoracic_angles(const Eigen::Matrix3d& rotation) {
  if (!rotation.allFinite()) throw std::invalid_argument("humerothoracic_angles: the rotation is not finite");
  // The principal proper-Euler solution has its middle angle in [0, π]; ISB's is −elevation ≤ 0,
  // which is the other of the two solutions.
  Eigen::Vector3d e = math::euler_decompose(math::kYXY, rotation);
  if (e[1] > 0.0) e = math::euler_alternative(math::kYXY, e);
  return HumerothoracicAngles{e[0], -e[1], e[2]};
}

HumerothoracicAngles humerus_direction_angles(const Eigen::Vector3d& humerus_y) {
  const double n = humerus_y.norm();
  if (!(n > 0.0) || !humerus_y.allFinite())
    throw std::invalid_argument("humerus_direction_angles: the humerus axis is zero or not finite");
  const Eigen::Vector3d d = -humerus_y / n;  // towards the elbow
  const double horizontal = std::hypot(d.x(), d.z());
  HumerothoracicAngles a;
  a.elevation = std::atan2(horizontal, -d.y());
  // d = (sin E sin P, −cos E, sin E cos P) for R_Y(P) R_X(−E) applied to −Y.
  a.plane_of_elevation = horizontal > 1e-15 ? std::atan2(d.x(), d.z()) : 0.0;
  return a;
}

Eigen::Matrix3d clavicle_rotation(const ClavicleAngles& a) {
  return math::euler_compose(math::kYXZ, Eigen::Vector3d(-a.retraction, -a.elevation, a.posterior_rotation));
}

ClavicleAngles clavicle_angles(const Eigen::Matrix3d& rotation) {
  const Eigen::Vector3d e = math::euler_decompose(math::kYXZ, rotation);
  return ClavicleAngles{-e[0], -e[1], e[2]};
}

Eigen::Matrix3d scapula_rotation(const ScapulaAngles& a) {
  return math::euler_compose(math::kYXZ, Eigen::Vector3d(a.internal_rotation, -a.upward_rotation, a.posterior_tilt));
}

ScapulaAngles scapula_angles(const Eigen::Matrix3d& rotation) {
  const Eigen::Vector3d e = math::euler_decompose(math::kYXZ, rotation);
  return ScapulaAngles{e[0], -e[1], e[2]};
}

GirdleAngles de_groot_brand_mean_rest() {
  // Delft C0 = (y, z, x) = (−28.573, 11.680, 7.482)°, S0 = (32.047, 10.669, −10.320)°; Delft
  // (y, z, x) = ISB (α, −β, γ), so retraction = −C0y, elevation = C0z, posterior rotation = C0x,
  // internal rotation = S0y, upward rotation = S0z, posterior tilt = S0x.
  GirdleAngles g;
  g.clavicle = {deg_to_rad(28.573), deg_to_rad(11.680), deg_to_rad(7.482)};
  g.scapula = {deg_to_rad(32.047), deg_to_rad(10.669), deg_to_rad(-10.320)};
  return g;
}

double clavicle_axial_rotation_min_ac(double retraction, double elevation, const ScapulaAngles& scapula,
                                      const GirdleAngles& rest) {
  // Clavicle C(γ) = C' · R_Z(γ) (γ about its own long axis, ISB Z). The scapula relative to the
  // clavicle should stay M_p = C_restᵀ S_rest: maximise trace((C(γ) M_p)ᵀ S) = trace(R_Z(γ)ᵀ N)
  // with N = C'ᵀ S M_pᵀ, i.e. cos γ (N00 + N11) + sin γ (N10 − N01) + N22.
  const Eigen::Matrix3d c_prime = clavicle_rotation(ClavicleAngles{retraction, elevation, 0.0});
  const Eigen::Matrix3d mp = clavicle_rotation(rest.clavicle).transpose() * scapula_rotation(rest.scapula);
  const Eigen::Matrix3d n = c_prime.transpose() * scapula_rotation(scapula) * mp.transpose();
  return std::atan2(n(1, 0) - n(0, 1), n(0, 0) + n(1, 1));
}

GirdleAngles de_groot_brand_2001(double plane_of_elevation, double elevation, const GirdleAngles& rest) {
  const double hy = rad_to_deg(plane_of_elevation), hz = rad_to_deg(elevation);
  GirdleAngles g;
  g.clavicle.retraction = deg_to_rad(4.983 - 0.120 * hy + 0.242 * hz + 0.851 * rad_to_deg(rest.clavicle.retraction));
  g.clavicle.elevation = deg_to_rad(3.917 - 0.046 * hy + 0.123 * hz + 0.493 * rad_to_deg(rest.clavicle.elevation));
  g.scapula.internal_rotation =
      deg_to_rad(-1.203 + 0.140 * hy - 0.049 * hz + 0.901 * rad_to_deg(rest.scapula.internal_rotation));
  g.scapula.upward_rotation = deg_to_rad(3.095 - 0.079 * hy + 0.396 * hz + 0.414 * rad_to_deg(rest.scapula.upward_rotation));
  g.scapula.posterior_tilt = deg_to_rad(0.659 - 0.028 * hy + 0.184 * hz + 0.886 * rad_to_deg(rest.scapula.posterior_tilt));
  g.clavicle.posterior_rotation =
      clavicle_axial_rotation_min_ac(g.clavicle.retraction, g.clavicle.elevation, g.scapula, rest);
  return g;
}

namespace {

// Ludewig et al. 2009, scapular-plane elevation (docs/SIMULATOR.md): knots in degrees of
// humerothoracic elevation; where the source gives only the 30° and 120° values the quantity is
// linear between them.
constexpr std::array<double, 4> kLudewigKnots{30.0, 60.0, 90.0, 120.0};
constexpr std::array<double, 4> kUpwardRotation{15.5, 26.0, 34.4, 43.5};
constexpr double kInternalRotation = 38.5;

double linear_between(double at30, double at120, double e_deg) { return at30 + (at120 - at30) * (e_deg - 30.0) / 90.0; }

double piecewise(const std::array<double, 4>& v, double e_deg) {
  std::size_t i = 0;
  while (i + 2 < kLudewigKnots.size() && e_deg > kLudewigKnots[i + 1]) ++i;
  const double t = (e_deg - kLudewigKnots[i]) / (kLudewigKnots[i + 1] - kLudewigKnots[i]);
  return v[i] + t * (v[i + 1] - v[i]);
}

// Ludewig et al. 2009's three planes (rhythm.hpp's table), degrees: per quantity, per plane
// (frontal, scapular, flexion), the values at kLudewigKnots.
constexpr std::array<double, 3> kLudewigPlanes{0.0, 40.0, 90.0};
using PlaneTable = std::array<std::array<double, 4>, 3>;
constexpr PlaneTable kPlanesUpward{{{15.6, 26.5, 36.5, 46.4}, {15.5, 26.0, 34.4, 43.5}, {15.1, 24.4, 32.9, 43.3}}};
constexpr PlaneTable kPlanesInternal{{{31.2, 30.5, 30.8, 30.6}, {38.5, 38.8, 39.0, 37.2}, {44.3, 46.7, 47.8, 43.5}}};
constexpr PlaneTable kPlanesTilt{{{-10.2, -6.1, -2.1, 3.8}, {-11.2, -6.8, -2.8, 2.7}, {-10.4, -5.7, -1.4, 5.4}}};
constexpr PlaneTable kPlanesClavElevation{{{14.3, 16.8, 18.1, 19.5}, {11.5, 14.4, 15.5, 16.9}, {10.1, 12.0, 13.5, 14.5}}};
constexpr PlaneTable kPlanesRetraction{{{31.3, 37.3, 40.6, 44.0}, {24.6, 29.0, 32.0, 36.3}, {20.4, 22.7, 24.8, 31.7}}};
constexpr PlaneTable kPlanesClavRotation{{{3.1, 8.6, 15.8, 24.8}, {1.9, 8.2, 15.2, 24.3}, {0.0, 6.6, 14.1, 25.0}}};
constexpr double kPlaneBeyond = 30.0;  // how far past the outer planes their end segment goes on (degrees)

// Piecewise linear in the plane (degrees) between the three planes' values; the end segments go on
// for kPlaneBeyond, and around the back (from 120° to 330° = −30°) the two ends are joined
// linearly, so that the value is continuous all the way round.
double across_planes(const std::array<double, 3>& v, double plane_deg) {
  auto inner = [&](double p) {
    const std::size_t i = p > kLudewigPlanes[1] ? 1 : 0;
    const double t = (p - kLudewigPlanes[i]) / (kLudewigPlanes[i + 1] - kLudewigPlanes[i]);
    return v[i] + t * (v[i + 1] - v[i]);
  };
  const double lo = kLudewigPlanes.front() - kPlaneBeyond, hi = kLudewigPlanes.back() + kPlaneBeyond;
  double p = std::fmod(plane_deg - lo, 360.0);
  if (p < 0.0) p += 360.0;
  p += lo;  // in [lo, lo + 360)
  if (p <= hi) return inner(p);
  const double t = (p - hi) / (lo + 360.0 - hi);
  return inner(hi) + t * (inner(lo) - inner(hi));
}

double planes_at(const PlaneTable& table, double plane_deg, double e_deg) {
  return across_planes({piecewise(table[0], e_deg), piecewise(table[1], e_deg), piecewise(table[2], e_deg)}, plane_deg);
}

}  // namespace

GirdleAngles ludewig_2009_planes(double plane_of_elevation, double elevation) {
  const double p = rad_to_deg(plane_of_elevation), e = rad_to_deg(elevation);
  GirdleAngles g;
  g.scapula.upward_rotation = deg_to_rad(planes_at(kPlanesUpward, p, e));
  g.scapula.internal_rotation = deg_to_rad(planes_at(kPlanesInternal, p, e));
  g.scapula.posterior_tilt = deg_to_rad(planes_at(kPlanesTilt, p, e));
  g.clavicle.elevation = deg_to_rad(planes_at(kPlanesClavElevation, p, e));
  g.clavicle.retraction = deg_to_rad(planes_at(kPlanesRetraction, p, e));
  g.clavicle.posterior_rotation = deg_to_rad(planes_at(kPlanesClavRotation, p, e));
  return g;
}

GirdleAngles ludewig_2009(double elevation) {
  const double e = rad_to_deg(elevation);
  GirdleAngles g;
  g.scapula.upward_rotation = deg_to_rad(piecewise(kUpwardRotation, e));
  g.scapula.posterior_tilt = deg_to_rad(linear_between(-11.0, 3.0, e));
  g.scapula.internal_rotation = deg_to_rad(kInternalRotation);
  g.clavicle.elevation = deg_to_rad(linear_between(11.5, 16.9, e));
  g.clavicle.retraction = deg_to_rad(linear_between(24.6, 36.3, e));
  g.clavicle.posterior_rotation = deg_to_rad(linear_between(1.9, 24.3, e));
  return g;
}

std::optional<RhythmModel> parse_rhythm_model(std::string_view name) {
  if (name == "combined") return RhythmModel::combined;
  if (name == "de-groot-brand" || name == "degroot" || name == "dgb") return RhythmModel::de_groot_brand_2001;
  if (name == "ludewig") return RhythmModel::ludewig_2009;
  if (name == "ludewig-planes") return RhythmModel::ludewig_planes;
  return std::nullopt;
}

std::string_view rhythm_model_name(RhythmModel model) {
  switch (model) {
    case RhythmModel::combined: return "combined";
    case RhythmModel::de_groot_brand_2001: return "de-groot-brand";
    case RhythmModel::ludewig_2009: return "ludewig";
    case RhythmModel::ludewig_planes: return "ludewig-planes";
  }
  return "?";
}

ShoulderRhythm::ShoulderRhythm(RhythmModel model, const GirdleAngles& rest, double rest_plane, double rest_elevation)
    : model_(model), rest_(rest), rest_plane_(rest_plane), rest_elevation_(std::clamp(rest_elevation, 0.0, math::kPi)),
      zero_(published(rest_plane_, rest_elevation_)) {}

double ShoulderRhythm::plane_weight(double elevation) {
  const double s = std::sin(std::clamp(elevation, 0.0, math::kHalfPi));
  return s * s;
}

double ShoulderRhythm::plane_weight_planes(double elevation) {
  const double s = std::sin(3.0 * std::clamp(elevation, 0.0, math::kPi / 6.0));
  return s * s;
}

GirdleAngles ShoulderRhythm::published(double plane_of_elevation, double elevation) const {
  // A plane is an angle; the regressions are linear in it. Take the representative within 180° of
  // the scapular plane, so the cut lies behind the body on the far side, where no arm goes.
  plane_of_elevation = kScapularPlane + math::wrap_angle(plane_of_elevation - kScapularPlane);
  if (model_ == RhythmModel::de_groot_brand_2001)
    return de_groot_brand_2001(plane_weight(elevation) * plane_of_elevation, elevation, rest_);
  if (model_ == RhythmModel::ludewig_planes) {
    // The scapular plane's values plus the plane's part, faded in with elevation.
    const double w = plane_weight_planes(elevation);
    const GirdleAngles in_plane = ludewig_2009_planes(plane_of_elevation, elevation);
    const GirdleAngles scapular = ludewig_2009_planes(kScapularPlane, elevation);
    auto blend = [w](double at, double sc) { return sc + w * (at - sc); };
    GirdleAngles g;
    g.clavicle.retraction = blend(in_plane.clavicle.retraction, scapular.clavicle.retraction);
    g.clavicle.elevation = blend(in_plane.clavicle.elevation, scapular.clavicle.elevation);
    g.clavicle.posterior_rotation = blend(in_plane.clavicle.posterior_rotation, scapular.clavicle.posterior_rotation);
    g.scapula.internal_rotation = blend(in_plane.scapula.internal_rotation, scapular.scapula.internal_rotation);
    g.scapula.upward_rotation = blend(in_plane.scapula.upward_rotation, scapular.scapula.upward_rotation);
    g.scapula.posterior_tilt = blend(in_plane.scapula.posterior_tilt, scapular.scapula.posterior_tilt);
    return g;
  }
  GirdleAngles g = ludewig_2009(elevation);
  if (model_ == RhythmModel::combined) {
    const double d = plane_weight(elevation) * (plane_of_elevation - kScapularPlane);  // radians
    const double* b = kDeGrootBrandPlaneSlopes;
    g.clavicle.retraction += b[0] * d;
    g.clavicle.elevation += b[1] * d;
    g.scapula.internal_rotation += b[2] * d;
    g.scapula.upward_rotation += b[3] * d;
    g.scapula.posterior_tilt += b[4] * d;
  }
  return g;
}

GirdleAngles ShoulderRhythm::operator()(double plane_of_elevation, double elevation) const {
  const double e = std::clamp(elevation, 0.0, math::kPi);
  const GirdleAngles now = published(plane_of_elevation, e);
  const GirdleAngles& zero = zero_;
  GirdleAngles g = rest_;
  g.clavicle.retraction += now.clavicle.retraction - zero.clavicle.retraction;
  g.clavicle.elevation += now.clavicle.elevation - zero.clavicle.elevation;
  g.scapula.internal_rotation += now.scapula.internal_rotation - zero.scapula.internal_rotation;
  g.scapula.upward_rotation += now.scapula.upward_rotation - zero.scapula.upward_rotation;
  g.scapula.posterior_tilt += now.scapula.posterior_tilt - zero.scapula.posterior_tilt;
  // Ludewig's table gives the clavicle's axial rotation; de Groot & Brand's regression does not, and
  // alone it is the one that keeps this subject's AC joint nearest its rest relation.
  g.clavicle.posterior_rotation =
      model_ == RhythmModel::de_groot_brand_2001
          ? clavicle_axial_rotation_min_ac(g.clavicle.retraction, g.clavicle.elevation, g.scapula, rest_)
          : rest_.clavicle.posterior_rotation + now.clavicle.posterior_rotation - zero.clavicle.posterior_rotation;
  return g;
}

}  // namespace rameno::anatomy
