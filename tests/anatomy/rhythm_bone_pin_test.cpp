// rameno's shoulder rhythm against measured bone motion: the scapulothoracic curves of the
// studies in ../shared/data/spartacus-shoulder-kinematics (bone pins, 3-D imaging; GPL-3, so read
// here at test time and never copied into the project) that report elevation in the scapular
// plane in the ISB Y-X'-Z'' sequence. Each study's signs are its own, so what is compared is the
// size of the change between 30 and 120 degrees of humerothoracic elevation: how far the scapula
// rotates upwards and tilts backwards while the arm rises, which is what rameno's rhythm adds to a
// subject's rest posture (anatomy/rhythm.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "rameno/anatomy/rhythm.hpp"
#include "rameno/math/angle.hpp"

namespace rameno::anatomy {
namespace {

namespace fs = std::filesystem;

// A two-column curve: humerothoracic elevation (deg), joint angle (deg), sorted by elevation.
std::vector<std::pair<double, double>> read_curve(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::vector<std::pair<double, double>> out;
  while (std::getline(in, line)) {
    if (line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // a byte-order mark
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream s(line);
    double x = 0.0, y = 0.0;
    if (s >> x >> y) out.emplace_back(x, y);
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Linear interpolation; NaN outside the curve (1 degree of slack for digitising).
double at(const std::vector<std::pair<double, double>>& c, double x) {
  if (c.size() < 2 || x < c.front().first - 1.0 || x > c.back().first + 1.0) return std::nan("");
  for (std::size_t i = 1; i < c.size(); ++i)
    if (x <= c[i].first || i + 1 == c.size()) {
      const auto& [x0, y0] = c[i - 1];
      const auto& [x1, y1] = c[i];
      return y0 + (y1 - y0) * (x - x0) / (x1 - x0);
    }
  return std::nan("");
}

struct Study {
  const char* folder;
  const char* upward;  // the study's upward/medial rotation curve
  const char* tilt;
};
// The mean curves of the studies with scapular-plane elevation in Y-X'-Z'' (index/dataset_clean_of_joint_data.csv).
constexpr Study kStudies[] = {
    {"#3_Chu_et_al", "ST_medRotation_elevationScapular.csv", "ST_tilt_elevationScapular.csv"},
    {"#11_Ludewig_et_al", "ST_medRotation_elevationScapular.csv", "ST_tilt_elevationScapular.csv"},
    {"#13_Matsumura_et_al", "ST_medRotation_elevationScapular.csv", "ST_tilt_elevationScapular.csv"},
};

// Internal rotation (the studies' "protraction", ISB Y) changes little between 30 and 120 degrees
// in all three studies, with their own signs: 1.3 to 6.6 degrees either way. rameno's rhythms turn
// the scapula no more than the study that turns it most.
TEST(RhythmBonePins, TheScapulasInternalRotationChangesAsLittleAsInTheMeasuredStudies) {
  const fs::path root = fs::path(RAMENO_SHARED_DATA_DIR) / "spartacus-shoulder-kinematics" / "studies";
  if (!fs::exists(root)) GTEST_SKIP() << root << " is absent";
  double largest = 0.0, smallest = 1e9;
  for (const Study& s : kStudies) {
    const auto c = read_curve(root / s.folder / "ST_protraction_elevationScapular.csv");
    const double d = std::abs(at(c, 120.0) - at(c, 30.0));
    ASSERT_TRUE(std::isfinite(d)) << s.folder;
    largest = std::max(largest, d);
    smallest = std::min(smallest, d);
  }
  EXPECT_LT(largest, 10.0) << "the studies' internal rotation changes little with elevation";
  for (const RhythmModel model : {RhythmModel::combined, RhythmModel::ludewig_2009, RhythmModel::de_groot_brand_2001,
                                  RhythmModel::ludewig_planes}) {
    const ShoulderRhythm rhythm(model, de_groot_brand_mean_rest(), kScapularPlane, math::deg_to_rad(30.0));
    const double d = std::abs(math::rad_to_deg(rhythm(kScapularPlane, math::deg_to_rad(120.0)).scapula.internal_rotation -
                                               rhythm(kScapularPlane, math::deg_to_rad(30.0)).scapula.internal_rotation));
    EXPECT_LE(d, largest) << rhythm_model_name(model) << ": internal rotation changes " << d << " deg";
    std::printf("%-16s internal rotation changes %.1f deg (studies %.1f-%.1f)\n", std::string(rhythm_model_name(model)).c_str(), d,
                smallest, largest);
  }
}

TEST(RhythmBonePins, TheScapulasRiseAndTiltFrom30To120DegreesLieWithinTheMeasuredStudies) {
  const fs::path root = fs::path(RAMENO_SHARED_DATA_DIR) / "spartacus-shoulder-kinematics" / "studies";
  if (!fs::exists(root)) GTEST_SKIP() << root << " is absent";
  std::vector<double> upward, tilt;
  for (const Study& s : kStudies) {
    const auto u = read_curve(root / s.folder / s.upward), t = read_curve(root / s.folder / s.tilt);
    const double du = std::abs(at(u, 120.0) - at(u, 30.0)), dt = std::abs(at(t, 120.0) - at(t, 30.0));
    ASSERT_TRUE(std::isfinite(du) && std::isfinite(dt)) << s.folder;
    upward.push_back(du);
    tilt.push_back(dt);
  }
  // The studies disagree by several degrees: the comparison is with their range, widened by 3°.
  const auto [umin, umax] = std::minmax_element(upward.begin(), upward.end());
  const auto [tmin, tmax] = std::minmax_element(tilt.begin(), tilt.end());
  EXPECT_GT(*umax - *umin, 2.0) << "the studies are not one curve";
  for (const RhythmModel model : {RhythmModel::combined, RhythmModel::ludewig_2009, RhythmModel::de_groot_brand_2001,
                                  RhythmModel::ludewig_planes}) {
    const ShoulderRhythm rhythm(model, de_groot_brand_mean_rest(), kScapularPlane, math::deg_to_rad(30.0));
    const ScapulaAngles a = rhythm(kScapularPlane, math::deg_to_rad(30.0)).scapula;
    const ScapulaAngles b = rhythm(kScapularPlane, math::deg_to_rad(120.0)).scapula;
    const double du = math::rad_to_deg(b.upward_rotation - a.upward_rotation);
    const double dt = math::rad_to_deg(b.posterior_tilt - a.posterior_tilt);
    // Upwards and backwards, as every study has it.
    EXPECT_GT(du, 0.0) << rhythm_model_name(model);
    EXPECT_GT(dt, 0.0) << rhythm_model_name(model);
    EXPECT_GE(du, *umin - 3.0) << rhythm_model_name(model) << ": upward rotation " << du << " deg";
    EXPECT_LE(du, *umax + 3.0) << rhythm_model_name(model) << ": upward rotation " << du << " deg";
    EXPECT_GE(dt, *tmin - 3.0) << rhythm_model_name(model) << ": posterior tilt " << dt << " deg";
    EXPECT_LE(dt, *tmax + 3.0) << rhythm_model_name(model) << ": posterior tilt " << dt << " deg";
    std::printf("%-16s upward rotation +%.1f deg (studies %.1f-%.1f), posterior tilt +%.1f deg (studies %.1f-%.1f)\n",
                std::string(rhythm_model_name(model)).c_str(), du, *umin, *umax, dt, *tmin, *tmax);
  }
}

// The studies that measured the scapula in frontal-plane abduction and in forward flexion, ISB
// Y-X'-Z'' (index/dataset_clean_of_joint_data.csv), each with its own sign for internal rotation.
constexpr const char* kPlaneStudies[] = {"#11_Ludewig_et_al", "#13_Matsumura_et_al", "#16_Oki_et_al"};

// In flexion the scapula is turned inwards (internal rotation, ISB Y) more than in abduction, in
// every one of these studies and already at 30° of elevation: 5.7 to 13.1° more at 30°, 16.7 to
// 19.6° at 90°. Printed beside them: the three-plane model's difference (Ludewig's own, the first
// of the studies) and the combined model's.
TEST(RhythmBonePins, FlexionTurnsTheScapulaInwardsMoreThanAbductionAsTheStudiesMeasured) {
  const fs::path root = fs::path(RAMENO_SHARED_DATA_DIR) / "spartacus-shoulder-kinematics" / "studies";
  if (!fs::exists(root)) GTEST_SKIP() << root << " is absent";
  const ShoulderRhythm planes(RhythmModel::ludewig_planes, de_groot_brand_mean_rest());
  const ShoulderRhythm combined(RhythmModel::combined, de_groot_brand_mean_rest());
  for (const double e : {30.0, 60.0, 90.0, 120.0}) {
    double lo = 1e9, hi = -1e9;
    for (const char* folder : kPlaneStudies) {
      const auto front = read_curve(root / folder / "ST_protraction_elevationFrontal.csv");
      const auto flex = read_curve(root / folder / "ST_protraction_elevationSagittal.csv");
      const double f = at(front, e), s = at(flex, e);
      ASSERT_TRUE(std::isfinite(f) && std::isfinite(s)) << folder << " at " << e;
      // The study's sign: the scapula is turned inwards by 20-50° in either plane.
      const double sign = s < 0.0 ? -1.0 : 1.0;
      ASSERT_GT(sign * f, 15.0) << folder;
      const double d = sign * (s - f);
      EXPECT_GT(d, 0.0) << folder << " at " << e << " deg: flexion turns the scapula inwards more";
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
    auto difference = [&](const ShoulderRhythm& r) {
      return math::rad_to_deg(r(math::deg_to_rad(90.0), math::deg_to_rad(e)).scapula.internal_rotation -
                              r(0.0, math::deg_to_rad(e)).scapula.internal_rotation);
    };
    std::printf("%5.0f deg: flexion - abduction internal rotation %.1f (ludewig-planes), %.1f (combined); studies %.1f-%.1f\n", e,
                difference(planes), difference(combined), lo, hi);
  }
}

// ludewig_2009_planes is Ludewig et al. 2009's table: the study's curves in the three planes at
// 30, 60, 90 and 120° of elevation, with the study's signs turned into this file's clinical terms
// (upward rotation = −medRotation, clavicle elevation = −SC elevation, retraction = −SC protraction).
TEST(RhythmBonePins, TheThreePlaneTableIsLudewigsCurves) {
  const fs::path dir = fs::path(RAMENO_SHARED_DATA_DIR) / "spartacus-shoulder-kinematics" / "studies" / "#11_Ludewig_et_al";
  if (!fs::exists(dir)) GTEST_SKIP() << dir << " is absent";
  const std::pair<const char*, double> planes[] = {{"Frontal", 0.0}, {"Scapular", 40.0}, {"Sagittal", 90.0}};
  struct Quantity {
    const char* file;
    double sign;
    double (*of)(const GirdleAngles&);
  };
  const Quantity quantities[] = {
      {"ST_medRotation", -1.0, [](const GirdleAngles& g) { return g.scapula.upward_rotation; }},
      {"ST_protraction", 1.0, [](const GirdleAngles& g) { return g.scapula.internal_rotation; }},
      {"ST_tilt", 1.0, [](const GirdleAngles& g) { return g.scapula.posterior_tilt; }},
      {"SC_elevation", -1.0, [](const GirdleAngles& g) { return g.clavicle.elevation; }},
      {"SC_protraction", -1.0, [](const GirdleAngles& g) { return g.clavicle.retraction; }},
      {"SC_rotation", 1.0, [](const GirdleAngles& g) { return g.clavicle.posterior_rotation; }},
  };
  int compared = 0;
  for (const auto& [plane, plane_deg] : planes)
    for (const Quantity& q : quantities) {
      const auto curve = read_curve(dir / (std::string(q.file) + "_elevation" + plane + ".csv"));
      for (const double e : {30.0, 60.0, 90.0, 120.0}) {
        const double study = q.sign * at(curve, e);
        ASSERT_TRUE(std::isfinite(study)) << q.file << " " << plane << " at " << e;
        const double model = math::rad_to_deg(q.of(ludewig_2009_planes(math::deg_to_rad(plane_deg), math::deg_to_rad(e))));
        EXPECT_NEAR(model, study, 0.051) << q.file << " " << plane << " at " << e;
        ++compared;
      }
    }
  EXPECT_EQ(compared, 72);
}

}  // namespace
}  // namespace rameno::anatomy
