#include "rameno/anatomy/rhythm.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "rameno/math/angle.hpp"

namespace rameno::anatomy {
namespace {

using math::deg_to_rad;
using math::rad_to_deg;

// Rotations about the coordinate axes written out by hand (column vectors), independent of math/.
Eigen::Matrix3d rx(double a) {
  Eigen::Matrix3d m;
  m << 1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a);
  return m;
}
Eigen::Matrix3d ry(double a) {
  Eigen::Matrix3d m;
  m << std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a);
  return m;
}
Eigen::Matrix3d rz(double a) {
  Eigen::Matrix3d m;
  m << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
  return m;
}

// The Delft shoulder model's thorax axes (X lateral = right, Y up, Z backwards) in ISB thorax
// coordinates (X forward, Y up, Z right): columns are the Delft axes.
Eigen::Matrix3d delft_to_isb() {
  Eigen::Matrix3d p;
  p.col(0) = Eigen::Vector3d::UnitZ();   // lateral = ISB +Z
  p.col(1) = Eigen::Vector3d::UnitY();   // up
  p.col(2) = -Eigen::Vector3d::UnitX();  // backwards = ISB −X
  return p;
}

const Eigen::Vector3d kDown(0, -1, 0), kForward(1, 0, 0), kRight(0, 0, 1), kUp(0, 1, 0);

TEST(Humerothoracic, AnglesMeanWhatIsbSays) {
  // 90° abduction in the frontal plane: the elbow goes to the right (lateral).
  EXPECT_LT((humerothoracic_rotation({0.0, deg_to_rad(90), 0.0}) * kDown - kRight).norm(), 1e-12);
  // 90° elevation in the plane +90°: forward flexion.
  EXPECT_LT((humerothoracic_rotation({deg_to_rad(90), deg_to_rad(90), 0.0}) * kDown - kForward).norm(), 1e-12);
  // Plane −90°: extension, the elbow goes back.
  EXPECT_LT((humerothoracic_rotation({deg_to_rad(-90), deg_to_rad(45), 0.0}) * kDown).dot(kForward), -0.7);
  // Internal rotation positive: with the arm at the side, the front of the humerus (X) turns medially (−Z).
  EXPECT_LT((humerothoracic_rotation({0.0, 0.0, deg_to_rad(30)}) * kForward).z(), -0.49);
}

TEST(Humerothoracic, DecompositionRoundTripsWithNonNegativeElevation) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> pe(-3.0, 3.0), el(0.02, 3.12), ar(-3.0, 3.0);
  for (int i = 0; i < 500; ++i) {
    const HumerothoracicAngles a{pe(rng), el(rng), ar(rng)};
    const HumerothoracicAngles b = humerothoracic_angles(humerothoracic_rotation(a));
    EXPECT_NEAR(b.elevation, a.elevation, 1e-9);
    EXPECT_NEAR(math::wrap_angle(b.plane_of_elevation - a.plane_of_elevation), 0.0, 1e-9);
    EXPECT_NEAR(math::wrap_angle(b.axial_rotation - a.axial_rotation), 0.0, 1e-9);
    // The direction alone gives the same elevation and plane.
    const Eigen::Vector3d y = humerothoracic_rotation(a).col(1);
    const HumerothoracicAngles d = humerus_direction_angles(y);
    EXPECT_NEAR(d.elevation, a.elevation, 1e-9);
    EXPECT_NEAR(math::wrap_angle(d.plane_of_elevation - a.plane_of_elevation), 0.0, 1e-9);
  }
  // The arm along the thorax: elevation 0, the whole turn in the plane.
  const HumerothoracicAngles z = humerothoracic_angles(humerothoracic_rotation({0.3, 0.0, 0.4}));
  EXPECT_NEAR(z.elevation, 0.0, 1e-12);
  EXPECT_NEAR(z.plane_of_elevation + z.axial_rotation, 0.7, 1e-12);
}

TEST(Girdle, ClinicalSignsMoveTheBonesTheRightWay) {
  // Clavicle Z runs SC -> AC (lateral). Retraction takes its lateral end back (−X), elevation up,
  // posterior rotation turns its upper side (Y) backwards.
  EXPECT_LT(clavicle_rotation({deg_to_rad(20), 0, 0}).col(2).x(), -0.34);
  EXPECT_GT(clavicle_rotation({0, deg_to_rad(10), 0}).col(2).y(), 0.17);
  EXPECT_LT(clavicle_rotation({0, 0, deg_to_rad(20)}).col(1).x(), -0.34);
  // Scapula Z runs TS -> AA. Internal rotation brings the acromion forward; upward rotation takes
  // the inferior angle (−Y) laterally; posterior tilt takes the upper border (+Y) back.
  EXPECT_GT(scapula_rotation({deg_to_rad(30), 0, 0}).col(2).x(), 0.49);
  EXPECT_GT((-scapula_rotation({0, deg_to_rad(30), 0}).col(1)).z(), 0.49);
  EXPECT_LT(scapula_rotation({0, 0, deg_to_rad(15)}).col(1).x(), -0.25);
  // Round trips.
  const ClavicleAngles c{0.3, 0.2, 0.4};
  const ClavicleAngles c2 = clavicle_angles(clavicle_rotation(c));
  EXPECT_NEAR(c2.retraction, c.retraction, 1e-12);
  EXPECT_NEAR(c2.elevation, c.elevation, 1e-12);
  EXPECT_NEAR(c2.posterior_rotation, c.posterior_rotation, 1e-12);
  const ScapulaAngles s{0.6, 0.5, -0.2};
  const ScapulaAngles s2 = scapula_angles(scapula_rotation(s));
  EXPECT_NEAR(s2.internal_rotation, s.internal_rotation, 1e-12);
  EXPECT_NEAR(s2.upward_rotation, s.upward_rotation, 1e-12);
  EXPECT_NEAR(s2.posterior_tilt, s.posterior_tilt, 1e-12);
}

TEST(Girdle, DelftYzxAnglesConvertByTheDocumentedPermutation) {
  // A Delft segment rotation R_y(a) R_z(b) R_x(c), written in Delft axes for a segment whose own
  // axes are Delft-like, is the ISB rotation P R Pᵀ; the header says Delft (y, z, x) = ISB (α, −β, γ).
  const Eigen::Matrix3d p = delft_to_isb();
  const double a = deg_to_rad(-28.573), b = deg_to_rad(11.680), c = deg_to_rad(7.482);
  const Eigen::Matrix3d delft = ry(a) * rz(b) * rx(c);
  const Eigen::Matrix3d isb = p * delft * p.transpose();
  // Clavicle: retraction = −Cy, elevation = Cz, posterior rotation = Cx.
  EXPECT_LT((clavicle_rotation({-a, b, c}) - isb).norm(), 1e-12);
  // Scapula: internal rotation = Sy, upward rotation = Sz, posterior tilt = Sx.
  const double sy = deg_to_rad(32.047), sz = deg_to_rad(10.669), sx = deg_to_rad(-10.320);
  EXPECT_LT((scapula_rotation({sy, sz, sx}) - p * (ry(sy) * rz(sz) * rx(sx)) * p.transpose()).norm(), 1e-12);
  // Humerus: Delft R_y(Hy) R_z(Hz) R_y(Hyy) is ISB Y–X–Y (plane Hy, elevation Hz, axial Hyy).
  const double hy = 0.4, hz = 1.1, hyy = -0.3;
  EXPECT_LT((humerothoracic_rotation({hy, hz, hyy}) - p * (ry(hy) * rz(hz) * ry(hyy)) * p.transpose()).norm(), 1e-12);
  // And the Delft rest posture reads as the model says: the clavicle retracted, the scapula
  // internally rotated and tilted forward.
  const GirdleAngles rest = de_groot_brand_mean_rest();
  EXPECT_NEAR(rad_to_deg(rest.clavicle.retraction), 28.573, 1e-9);
  EXPECT_NEAR(rad_to_deg(rest.scapula.posterior_tilt), -10.320, 1e-9);
}

TEST(DeGrootBrand, RegressionValuesAtNinetyDegreesOfAbduction) {
  // Hand-evaluated published equations, Delft mean rest posture, Hy = 0, Hz = 90 (degrees):
  // Cy = −4.983 − 0.242·90 + 0.851·(−28.573) = −51.078623  -> retraction 51.078623
  // Cz = 3.917 + 0.123·90 + 0.493·11.680 = 20.74524
  // Sy = −1.203 − 0.049·90 + 0.901·32.047 = 23.261347
  // Sz = 3.095 + 0.396·90 + 0.414·10.669 = 43.151966
  // Sx = 0.659 + 0.184·90 + 0.886·(−10.320) = 8.07548
  const GirdleAngles g = de_groot_brand_2001(0.0, deg_to_rad(90));
  EXPECT_NEAR(rad_to_deg(g.clavicle.retraction), 51.078623, 1e-6);
  EXPECT_NEAR(rad_to_deg(g.clavicle.elevation), 20.74524, 1e-6);
  EXPECT_NEAR(rad_to_deg(g.scapula.internal_rotation), 23.261347, 1e-6);
  EXPECT_NEAR(rad_to_deg(g.scapula.upward_rotation), 43.151966, 1e-6);
  EXPECT_NEAR(rad_to_deg(g.scapula.posterior_tilt), 8.07548, 1e-6);
  // Flexion (Hy = 90) protracts the scapula by 0.140·90 = 12.6° relative to abduction.
  const GirdleAngles f = de_groot_brand_2001(deg_to_rad(90), deg_to_rad(90));
  EXPECT_NEAR(rad_to_deg(f.scapula.internal_rotation - g.scapula.internal_rotation), 12.6, 1e-9);
}

TEST(DeGrootBrand, ClavicleAxialRotationKeepsTheAcJointClosestToRest) {
  const GirdleAngles rest = de_groot_brand_mean_rest();
  // At rest the rest relation is met exactly.
  EXPECT_NEAR(clavicle_axial_rotation_min_ac(rest.clavicle.retraction, rest.clavicle.elevation, rest.scapula, rest),
              rest.clavicle.posterior_rotation, 1e-12);
  // Elsewhere the result is a minimum of the AC residual angle (compared with its neighbours).
  const Eigen::Matrix3d mp = clavicle_rotation(rest.clavicle).transpose() * scapula_rotation(rest.scapula);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (int i = 0; i < 50; ++i) {
    const double retr = rest.clavicle.retraction + u(rng), elev = rest.clavicle.elevation + u(rng);
    const ScapulaAngles sc{rest.scapula.internal_rotation + u(rng), rest.scapula.upward_rotation + u(rng),
                           rest.scapula.posterior_tilt + u(rng)};
    const double g = clavicle_axial_rotation_min_ac(retr, elev, sc, rest);
    auto residual = [&](double gamma) {
      const Eigen::Matrix3d e = (clavicle_rotation({retr, elev, gamma}) * mp).transpose() * scapula_rotation(sc);
      return std::acos(std::clamp(0.5 * (e.trace() - 1.0), -1.0, 1.0));
    };
    EXPECT_LE(residual(g), residual(g + 1e-3) + 1e-12);
    EXPECT_LE(residual(g), residual(g - 1e-3) + 1e-12);
    EXPECT_LE(residual(g), residual(g + 0.3));
  }
}

TEST(Ludewig, TableValuesAtTheKnots) {
  const double up[] = {15.5, 26.0, 34.4, 43.5};
  for (int k = 0; k < 4; ++k) {
    const GirdleAngles g = ludewig_2009(deg_to_rad(30.0 * (k + 1)));
    EXPECT_NEAR(rad_to_deg(g.scapula.upward_rotation), up[k], 1e-9);
    EXPECT_NEAR(rad_to_deg(g.scapula.internal_rotation), 38.5, 1e-9);
  }
  EXPECT_NEAR(rad_to_deg(ludewig_2009(deg_to_rad(30)).scapula.posterior_tilt), -11.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(ludewig_2009(deg_to_rad(120)).scapula.posterior_tilt), 3.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(ludewig_2009(deg_to_rad(30)).clavicle.retraction), 24.6, 1e-9);
  EXPECT_NEAR(rad_to_deg(ludewig_2009(deg_to_rad(120)).clavicle.posterior_rotation), 24.3, 1e-9);
  EXPECT_NEAR(rad_to_deg(ludewig_2009(deg_to_rad(120)).clavicle.elevation), 16.9, 1e-9);
  // Halfway between knots, and the extension below 30° by the first segment (26 − 15.5 per 30°).
  EXPECT_NEAR(rad_to_deg(ludewig_2009(deg_to_rad(75)).scapula.upward_rotation), 30.2, 1e-9);
  EXPECT_NEAR(rad_to_deg(ludewig_2009(0.0).scapula.upward_rotation), 5.0, 1e-9);
  // GH:ST about 2:1 between 30° and 120° (Inman): ST upward rotation 28° of 90° elevation.
  const double st = rad_to_deg(ludewig_2009(deg_to_rad(120)).scapula.upward_rotation -
                               ludewig_2009(deg_to_rad(30)).scapula.upward_rotation);
  EXPECT_NEAR((90.0 - st) / st, 2.2, 0.1);
}

TEST(ShoulderRhythm, RestIsTheSubjectsOwnPostureWhateverThePlane) {
  GirdleAngles rest;
  rest.clavicle = {deg_to_rad(20), deg_to_rad(8), 0.0};
  rest.scapula = {deg_to_rad(32), deg_to_rad(5), deg_to_rad(-10)};
  for (RhythmModel m : {RhythmModel::combined, RhythmModel::de_groot_brand_2001, RhythmModel::ludewig_2009,
                        RhythmModel::ludewig_planes}) {
    const ShoulderRhythm rhythm(m, rest);
    for (double plane : {-1.5, 0.0, 0.7, 2.2}) {
      const GirdleAngles g = rhythm(plane, 0.0);
      EXPECT_NEAR(g.clavicle.retraction, rest.clavicle.retraction, 1e-12);
      EXPECT_NEAR(g.clavicle.elevation, rest.clavicle.elevation, 1e-12);
      EXPECT_NEAR(g.clavicle.posterior_rotation, rest.clavicle.posterior_rotation, 1e-12);
      EXPECT_NEAR(g.scapula.internal_rotation, rest.scapula.internal_rotation, 1e-12);
      EXPECT_NEAR(g.scapula.upward_rotation, rest.scapula.upward_rotation, 1e-12);
      EXPECT_NEAR(g.scapula.posterior_tilt, rest.scapula.posterior_tilt, 1e-12);
    }
    // Continuous: a degree of elevation moves no angle by more than a degree.
    const GirdleAngles g1 = rhythm(2.0, deg_to_rad(1));
    EXPECT_LT(std::abs(g1.scapula.upward_rotation - rest.scapula.upward_rotation), deg_to_rad(1));
    EXPECT_LT(std::abs(g1.scapula.internal_rotation - rest.scapula.internal_rotation), deg_to_rad(1));
  }
}

TEST(ShoulderRhythm, RestNeedNotBeAtZeroElevation) {
  // A model whose thorax leans back 2.3° has its hanging humerus at 2.3° of elevation (plane 90°).
  GirdleAngles rest;
  rest.scapula = {deg_to_rad(32), deg_to_rad(5), deg_to_rad(-10)};
  const double plane0 = deg_to_rad(90), elev0 = deg_to_rad(2.3);
  const ShoulderRhythm rhythm(RhythmModel::de_groot_brand_2001, rest, plane0, elev0);
  const GirdleAngles g = rhythm(plane0, elev0);
  EXPECT_NEAR(g.scapula.upward_rotation, rest.scapula.upward_rotation, 1e-12);
  EXPECT_NEAR(g.scapula.internal_rotation, rest.scapula.internal_rotation, 1e-12);
  EXPECT_NEAR(g.clavicle.posterior_rotation, rest.clavicle.posterior_rotation, 1e-12);
  // 120° of abduction from there: 0.396 · (120 − 2.3) more upward rotation, and the plane term
  // (weight 1 at 120°, sin² 2.3° at rest) changes by −0.079 · (0 − 90 · sin² 2.3°).
  const GirdleAngles h = rhythm(0.0, deg_to_rad(120));
  const double w0 = std::pow(std::sin(deg_to_rad(2.3)), 2);
  EXPECT_NEAR(rad_to_deg(h.scapula.upward_rotation - rest.scapula.upward_rotation), 0.396 * (120 - 2.3) + 0.079 * 90 * w0,
              1e-9);
}

TEST(ShoulderRhythm, CombinedIsLudewigInTheScapularPlaneAndDeGrootBrandAcrossPlanes) {
  GirdleAngles rest;
  rest.clavicle = {deg_to_rad(20), deg_to_rad(8), deg_to_rad(2)};
  rest.scapula = {deg_to_rad(32), deg_to_rad(5), deg_to_rad(-10)};
  const ShoulderRhythm c(RhythmModel::combined, rest);
  const GirdleAngles l0 = ludewig_2009(0.0);
  for (double e : {30.0, 75.0, 120.0, 150.0}) {
    const GirdleAngles g = c(deg_to_rad(40), deg_to_rad(e)), l = ludewig_2009(deg_to_rad(e));
    EXPECT_NEAR(g.scapula.upward_rotation - rest.scapula.upward_rotation, l.scapula.upward_rotation - l0.scapula.upward_rotation, 1e-12);
    EXPECT_NEAR(g.scapula.posterior_tilt - rest.scapula.posterior_tilt, l.scapula.posterior_tilt - l0.scapula.posterior_tilt, 1e-12);
    EXPECT_NEAR(g.clavicle.retraction - rest.clavicle.retraction, l.clavicle.retraction - l0.clavicle.retraction, 1e-12);
    EXPECT_NEAR(g.clavicle.posterior_rotation - rest.clavicle.posterior_rotation,
                l.clavicle.posterior_rotation - l0.clavicle.posterior_rotation, 1e-12);
  }
  // Frontal-plane abduction against the scapular plane at 120° (plane weight 1): de Groot & Brand's
  // slopes times −40°.
  const GirdleAngles abd = c(0.0, deg_to_rad(120)), scap = c(deg_to_rad(40), deg_to_rad(120));
  EXPECT_NEAR(rad_to_deg(abd.clavicle.retraction - scap.clavicle.retraction), -0.120 * -40, 1e-9);
  EXPECT_NEAR(rad_to_deg(abd.scapula.internal_rotation - scap.scapula.internal_rotation), 0.140 * -40, 1e-9);
  EXPECT_NEAR(rad_to_deg(abd.scapula.upward_rotation - scap.scapula.upward_rotation), -0.079 * -40, 1e-9);
  EXPECT_NEAR(abd.clavicle.posterior_rotation, scap.clavicle.posterior_rotation, 1e-12);
  // The plane is an angle: crossing ±180° (the arm pointing medially) changes nothing abruptly.
  for (RhythmModel m : {RhythmModel::combined, RhythmModel::de_groot_brand_2001}) {
    const ShoulderRhythm r(m, rest);
    const GirdleAngles a = r(deg_to_rad(179.9), deg_to_rad(60)), b = r(deg_to_rad(-179.9), deg_to_rad(60));
    EXPECT_NEAR(a.scapula.internal_rotation, b.scapula.internal_rotation, deg_to_rad(0.05));
    EXPECT_NEAR(a.clavicle.retraction, b.clavicle.retraction, deg_to_rad(0.05));
  }
  EXPECT_EQ(parse_rhythm_model("combined"), RhythmModel::combined);
  EXPECT_EQ(parse_rhythm_model(rhythm_model_name(RhythmModel::ludewig_2009)), RhythmModel::ludewig_2009);
}

TEST(LudewigPlanes, TheScapularPlanesUpwardRotationIsLudewig2009s) {
  // The two encodings of the published scapular-plane upward rotation agree, at the knots and
  // between (ludewig_2009's other quantities are linear between their 30° and 120° values).
  for (double e : {0.0, 30.0, 45.0, 90.0, 105.0, 150.0}) {
    EXPECT_NEAR(ludewig_2009_planes(kScapularPlane, deg_to_rad(e)).scapula.upward_rotation,
                ludewig_2009(deg_to_rad(e)).scapula.upward_rotation, 1e-12)
        << e;
  }
  // The frontal plane and flexion at 90° of elevation, as published (the table in rhythm.hpp).
  const GirdleAngles f = ludewig_2009_planes(0.0, deg_to_rad(90)), s = ludewig_2009_planes(deg_to_rad(90), deg_to_rad(90));
  EXPECT_NEAR(rad_to_deg(f.scapula.internal_rotation), 30.8, 1e-9);
  EXPECT_NEAR(rad_to_deg(s.scapula.internal_rotation), 47.8, 1e-9);
  EXPECT_NEAR(rad_to_deg(f.scapula.upward_rotation), 36.5, 1e-9);
  EXPECT_NEAR(rad_to_deg(s.clavicle.retraction), 24.8, 1e-9);
  // Between planes, linear: 65° is halfway from the scapular plane (39.0) to flexion (47.8).
  EXPECT_NEAR(rad_to_deg(ludewig_2009_planes(deg_to_rad(65), deg_to_rad(90)).scapula.internal_rotation), 43.4, 1e-9);
  // Beyond the outer planes the end segment goes on for 30°; around the back, from 120° to 330°
  // (= −30°), the two ends are joined linearly.
  const double ir120 = ludewig_2009_planes(deg_to_rad(120), deg_to_rad(90)).scapula.internal_rotation;
  EXPECT_NEAR(rad_to_deg(ir120), 47.8 + (47.8 - 39.0) * 30.0 / 50.0, 1e-9);
  const double irm30 = ludewig_2009_planes(deg_to_rad(-30), deg_to_rad(90)).scapula.internal_rotation;
  EXPECT_NEAR(rad_to_deg(irm30), 30.8 - (39.0 - 30.8) * 30.0 / 40.0, 1e-9);
  EXPECT_NEAR(ludewig_2009_planes(deg_to_rad(150), deg_to_rad(90)).scapula.internal_rotation,
              ir120 + (irm30 - ir120) * 30.0 / 210.0, 1e-12);
  EXPECT_NEAR(ludewig_2009_planes(deg_to_rad(-70), deg_to_rad(90)).scapula.internal_rotation,
              ir120 + (irm30 - ir120) * 170.0 / 210.0, 1e-12);
}

TEST(LudewigPlanes, ThePlanesPartIsWholeFrom30DegreesAndFadesInBelow) {
  GirdleAngles rest;
  rest.scapula = {deg_to_rad(32), deg_to_rad(5), deg_to_rad(-10)};
  const ShoulderRhythm r(RhythmModel::ludewig_planes, rest);
  // Frontal against scapular plane: from 30° on, the tables' difference itself (31.2 − 38.5 at 30°).
  auto ir_difference = [&](double e) {
    return rad_to_deg(r(0.0, deg_to_rad(e)).scapula.internal_rotation - r(kScapularPlane, deg_to_rad(e)).scapula.internal_rotation);
  };
  EXPECT_NEAR(ir_difference(30), 31.2 - 38.5, 1e-9);
  EXPECT_NEAR(ir_difference(120), 30.6 - 37.2, 1e-9);
  // At 15°, half of it (sin² 45°), of the tables extended below 30° by their first segments.
  const double front15 = 31.2 - (30.5 - 31.2) / 2.0, scap15 = 38.5 - (38.8 - 38.5) / 2.0;
  EXPECT_NEAR(ir_difference(15), 0.5 * (front15 - scap15), 1e-9);
  EXPECT_NEAR(ShoulderRhythm::plane_weight_planes(0.0), 0.0, 1e-15);
  EXPECT_NEAR(ShoulderRhythm::plane_weight_planes(deg_to_rad(30)), 1.0, 1e-15);
  EXPECT_NEAR(ShoulderRhythm::plane_weight_planes(deg_to_rad(100)), 1.0, 1e-15);
  // The plane is an angle: the girdle is continuous all the way round, across ±180° and across
  // the cut 180° from the scapular plane (behind the body) where the published plane is wrapped;
  // around the back the ends at 120° and −30° are joined linearly.
  for (const double at : {180.0, 220.0, 330.0}) {
    const GirdleAngles a = r(deg_to_rad(at - 1e-4), deg_to_rad(60)), b = r(deg_to_rad(at + 1e-4), deg_to_rad(60));
    EXPECT_NEAR(a.scapula.internal_rotation, b.scapula.internal_rotation, deg_to_rad(1e-3)) << at;
    EXPECT_NEAR(a.clavicle.retraction, b.clavicle.retraction, deg_to_rad(1e-3)) << at;
  }
  const double ir120 = ludewig_2009_planes(deg_to_rad(120), deg_to_rad(60)).scapula.internal_rotation;
  const double irm30 = ludewig_2009_planes(deg_to_rad(-30), deg_to_rad(60)).scapula.internal_rotation;
  EXPECT_NEAR(ludewig_2009_planes(deg_to_rad(225), deg_to_rad(60)).scapula.internal_rotation, (ir120 + irm30) / 2, 1e-12);
  EXPECT_EQ(parse_rhythm_model("ludewig-planes"), RhythmModel::ludewig_planes);
  EXPECT_EQ(rhythm_model_name(RhythmModel::ludewig_planes), "ludewig-planes");
}

TEST(ShoulderRhythm, IncrementsAreThePublishedSlopes) {
  GirdleAngles rest;
  rest.clavicle = {deg_to_rad(20), deg_to_rad(8), 0.0};
  rest.scapula = {deg_to_rad(32), deg_to_rad(5), deg_to_rad(-10)};
  const ShoulderRhythm dgb(RhythmModel::de_groot_brand_2001, rest);
  // From 90° on the plane term is the full published one: upward rotation gains 0.396·E − 0.079·Hy.
  const GirdleAngles a = dgb(deg_to_rad(40), deg_to_rad(120));
  EXPECT_NEAR(rad_to_deg(a.scapula.upward_rotation - rest.scapula.upward_rotation), 0.396 * 120 - 0.079 * 40, 1e-9);
  EXPECT_NEAR(rad_to_deg(a.clavicle.retraction - rest.clavicle.retraction), 0.242 * 120 - 0.120 * 40, 1e-9);
  // Below 90° the plane term is weighted by sin²(elevation): at 30°, one quarter; at 45°, one half.
  const GirdleAngles b = dgb(deg_to_rad(90), deg_to_rad(30));
  EXPECT_NEAR(rad_to_deg(b.scapula.internal_rotation - rest.scapula.internal_rotation), -0.049 * 30 + 0.140 * 90 * 0.25,
              1e-9);
  EXPECT_NEAR(ShoulderRhythm::plane_weight(deg_to_rad(30)), 0.25, 1e-12);
  EXPECT_NEAR(ShoulderRhythm::plane_weight(deg_to_rad(45)), 0.5, 1e-12);
  EXPECT_NEAR(ShoulderRhythm::plane_weight(deg_to_rad(150)), 1.0, 1e-12);
  // Ludewig: the table's change from 0° (extrapolated) and the plane ignored.
  const ShoulderRhythm lud(RhythmModel::ludewig_2009, rest);
  const GirdleAngles c = lud(deg_to_rad(-60), deg_to_rad(90));
  EXPECT_NEAR(rad_to_deg(c.scapula.upward_rotation - rest.scapula.upward_rotation), 34.4 - 5.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(lud(deg_to_rad(80), deg_to_rad(90)).scapula.upward_rotation), rad_to_deg(c.scapula.upward_rotation),
              1e-9);
  // Names.
  EXPECT_EQ(parse_rhythm_model("ludewig"), RhythmModel::ludewig_2009);
  EXPECT_EQ(parse_rhythm_model(rhythm_model_name(RhythmModel::de_groot_brand_2001)), RhythmModel::de_groot_brand_2001);
  EXPECT_FALSE(parse_rhythm_model("inman").has_value());
}

}  // namespace
}  // namespace rameno::anatomy
