// Subject calibration (ik/calibrate.hpp, `rameno calibrate`) against simulated subjects whose true
// model the simulator knows (sim/subject.hpp: stature, perturbed arm lengths and joint centres),
// and the errors of the command line.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "rameno/anatomy/defaults.hpp"
#include "rameno/ik/calibrate.hpp"
#include "rameno/io/hanim.hpp"
#include "rameno/io/marker_set.hpp"
#include "rameno/sim/simulate.hpp"
#include "rameno/sim/subject.hpp"
#include "support/bundled.hpp"
#include "cli_support.hpp"

namespace fs = std::filesystem;
using rameno::clitest::TempDir;
using rameno::clitest::run;

namespace {

using namespace rameno;

model::Skeleton default_humanoid() { return rameno::testing::bundled_humanoid(); }
mocap::MarkerSet bundled_set(const std::string& name) { return rameno::testing::bundled_marker_set(name); }

double length(const model::Skeleton& s, const char* a, const char* b) {
  return (s.joint(s.joint_id(a)).center - s.joint(s.joint_id(b)).center).norm();
}

double site_distance(const model::Skeleton& s, const std::string& a, const std::string& b) {
  return (s.site(s.site_id(a)).position - s.site(s.site_id(b)).position).norm();
}

struct Subject {
  double height;
  std::uint64_t seed;
};

// The joint-centre distances that a static trial of the thesis markers determines: trunk and pelvis
// (uniform stature scaling), forearm and hand (the epicondyles and styloids bracket their centres).
// Not here: segments ending at the SC, AC or GH centres, which the simulator moves relative to the
// bones (sim/subject.hpp) and no static marker sees; GH is the functional trial's job.
constexpr std::pair<const char*, const char*> kStaticLengths[] = {
    {"HumanoidRoot", "vt1"}, {"r_hip", "l_hip"}, {"r_hip", "r_knee"}, {"vt1", "skullbase"},
    {"r_elbow", "r_wrist"},  {"vt1", "r_sternoclavicular"},
};

TEST(Calibrate, StaticTrialRecoversTheSubjectsSegmentLengthsWithin5mm) {
  const model::Skeleton base = default_humanoid();
  const mocap::MarkerSet set = bundled_set("thesis");
  for (const Subject subj : {Subject{1.62, 3}, Subject{1.75, 11}, Subject{1.90, 7}}) {
    sim::SubjectOptions so;
    so.height_m = subj.height;
    so.seed = subj.seed;
    const model::Skeleton subject = sim::make_subject(base, so);
    sim::SimulationOptions o;
    o.frames = 300;
    o.seed = subj.seed;
    const auto simulated = sim::simulate(subject, ik::default_calibration_dofs(subject),
                                         sim::MotionSource::of(sim::Motion::static_pose), o);
    const ik::CalibrationResult res = ik::calibrate(base, set, simulated.markers);
    for (const auto& [a, b] : kStaticLengths)
      EXPECT_NEAR(length(res.subject, a, b), length(subject, a, b), 0.005)
          << a << "-" << b << ", height " << subj.height << ", seed " << subj.seed;
    // The clavicle as a bone, from its sternal to its acromial end (the ISB SC and AC landmarks):
    // what the simulator stretches; its rotation centres' extra shifts are no static trial's to see.
    for (const char* side : {"r_", "l_"}) {
      const std::string sc = std::string(side) + "sternoclavicular_site", ac = std::string(side) + "acromioclavicular_site";
      EXPECT_NEAR(site_distance(res.subject, sc, ac), site_distance(subject, sc, ac), 0.005)
          << side << "clavicle, height " << subj.height << ", seed " << subj.seed;
    }
    // The default humanoid is 1.72 m: the segments really had to change.
    EXPECT_GT(std::abs(length(base, "r_elbow", "r_wrist") - length(subject, "r_elbow", "r_wrist")), 0.005);
    EXPECT_LT(res.after_rms_m, res.before_rms_m);
    EXPECT_EQ(res.static_frames, 60u);
  }
}

TEST(Calibrate, CircumductionTrialFindsTheGlenohumeralCentreWithin10mm) {
  const model::Skeleton base = default_humanoid();
  const mocap::MarkerSet set = bundled_set("thesis-scapula");
  for (const Subject subj : {Subject{1.62, 3}, Subject{1.80, 5}}) {
    sim::SubjectOptions so;
    so.height_m = subj.height;
    so.seed = subj.seed;
    const model::Skeleton subject = sim::make_subject(base, so);
    const anatomy::DofModel dofs = ik::default_calibration_dofs(subject);
    sim::SimulationOptions o;
    o.seed = subj.seed;
    for (const char* m : {"r_angulus_acromialis", "r_trigonum_spinae", "r_angulus_inferior"}) o.markers.emplace_back(m);
    o.frames = 300;
    const auto still = sim::simulate(subject, dofs, sim::MotionSource::of(sim::Motion::static_pose), o);
    o.frames = 1400;
    const auto circles = sim::simulate(subject, dofs, sim::MotionSource::of(sim::Motion::circumduction), o);
    ik::FunctionalTrial ft;
    ft.trial = &circles.markers;
    ft.joint = "r_shoulder";
    const ik::CalibrationResult res = ik::calibrate(base, set, still.markers, {ft});
    const auto gh = subject.joint_id("r_shoulder");
    const double err = (res.subject.joint(gh).center - subject.joint(gh).center).norm();
    EXPECT_LT(err, 0.010) << "height " << subj.height << ", seed " << subj.seed;
    ASSERT_EQ(res.functional.size(), 1u);
    EXPECT_EQ(res.functional[0].frame_method, ik::FrameMethod::cluster);
    // The fit's residual is of the order of the 1 mm marker noise.
    EXPECT_LT(res.functional[0].fit_rms_m, 0.003);
    // With the fitted centre the upper arm's length is right too.
    EXPECT_NEAR(length(res.subject, "r_shoulder", "r_elbow"), length(subject, "r_shoulder", "r_elbow"), 0.005);
  }
}

// The subject with its elbow's rotation centre moved by `shift` (rest, model space) while the
// epicondyles and everything distal stay: the mid-epicondyle estimate is then `shift` off, and
// only a functional trial can find the centre.
model::Skeleton with_elbow_shift(const model::Skeleton& s, const Eigen::Vector3d& shift) {
  model::SkeletonBuilder b;
  b.info(s.info());
  for (const auto& j0 : s.joints()) {
    model::Joint j = j0;
    if (j.name == "r_elbow") j.center += shift;
    j.children.clear();
    if (j.parent) b.add_joint(j, std::string_view(s.joint(*j.parent).name));
    else b.add_joint(j);
  }
  for (const auto& seg : s.segments()) b.add_segment(seg, s.joint(seg.joint).name);
  for (const auto& site : s.sites()) b.add_site(site, s.joint(site.joint).name);
  return std::move(b).build();
}

TEST(Calibrate, ElbowFlexionTrialFindsTheFlexionAxisAndTheElbowCentreWithin5mm) {
  const model::Skeleton base = default_humanoid();
  const mocap::MarkerSet set = bundled_set("thesis");
  // 12 mm forward and 5 mm up of the epicondyles' midpoint (perpendicular to the epicondyle axis).
  const Eigen::Vector3d shift(0.0, 0.005, 0.012);
  for (const Subject subj : {Subject{1.62, 3}, Subject{1.85, 8}}) {
    sim::SubjectOptions so;
    so.height_m = subj.height;
    so.seed = subj.seed;
    const model::Skeleton subject = with_elbow_shift(sim::make_subject(base, so), shift);
    const anatomy::DofModel dofs = ik::default_calibration_dofs(subject);
    sim::SimulationOptions o;
    o.seed = subj.seed;
    o.frames = 300;
    const auto still = sim::simulate(subject, dofs, sim::MotionSource::of(sim::Motion::static_pose), o);
    o.frames = 1400;
    const auto flex = sim::simulate(subject, dofs, sim::MotionSource::of(sim::Motion::elbow_flexion), o);
    ik::FunctionalTrial ft;
    ft.trial = &flex.markers;
    ft.joint = "r_elbow";
    const ik::CalibrationResult res = ik::calibrate(base, set, still.markers, {ft});
    ASSERT_EQ(res.functional.size(), 1u);
    const ik::FunctionalReport& f = res.functional[0];
    EXPECT_EQ(f.fit, ik::FunctionalFit::axis);
    EXPECT_EQ(f.frame_method, ik::FrameMethod::cluster);  // the deltoid and the epicondyle markers pose the humerus
    const auto el = subject.joint_id("r_elbow");
    const double err = (res.subject.joint(el).center - subject.joint(el).center).norm();
    EXPECT_LT(err, 0.005) << "height " << subj.height << ", seed " << subj.seed;
    // The centre really moved: the scaled estimate was about the shift off.
    EXPECT_GT((f.center - f.scaled_center).norm(), 0.008);
    // The simulator flexes the elbow about the subject's epicondyle axis (EM -> EL). The forearm's
    // pronation, coupled to the flexion, moves the styloids off pure circles and tilts the fitted
    // axis by about 3° (1.3° with the pronation removed; docs/CALIBRATION.md).
    const Eigen::Vector3d truth = (subject.site(subject.site_id("r_humerus_lateral_epicondyle")).position -
                                   subject.site(subject.site_id("r_humerus_medial_epicondyle")).position)
                                      .normalized();
    EXPECT_LT(std::acos(std::min(1.0, f.axis.dot(truth))) * 180.0 / M_PI, 5.0) << "height " << subj.height;
    EXPECT_NEAR(f.swept_rad * 180.0 / M_PI, 120.0, 5.0);
    // The subject model carries the fitted axis: the elbow's flexion DOF (ISB z, lateral: the
    // model's -x for the right arm) turns about it, by the angle between the two.
    EXPECT_EQ(f.dof_axis, 'z');
    const anatomy::DofModel cal = ik::default_calibration_dofs(res.subject);
    const anatomy::Dof& fz = cal.dof(*cal.find(res.subject, "r_elbow", "z"));
    EXPECT_NEAR(std::abs(fz.axis.dot(f.axis)), 1.0, 1e-9);
    EXPECT_NEAR(f.axis_turned_rad, std::acos(std::abs(f.axis.x())), 1e-9);
    EXPECT_LT(fz.axis.x(), 0.0) << "the flexion sign is kept";
    // The other two axes turned with it: still a right-handed orthonormal frame.
    const Eigen::Matrix3d& fr = cal.joint(res.subject.joint_id("r_elbow")).frame;
    EXPECT_TRUE((fr.transpose() * fr).isIdentity(1e-9));
    EXPECT_NEAR(fr.determinant(), 1.0, 1e-9);
  }
}

TEST(Calibrate, ElbowTrialWithoutFlexionIsRefused) {
  const model::Skeleton base = default_humanoid();
  const mocap::MarkerSet set = bundled_set("thesis");
  sim::SimulationOptions o;
  o.frames = 300;
  const auto still = sim::simulate(base, ik::default_calibration_dofs(base), sim::MotionSource::of(sim::Motion::static_pose), o);
  ik::FunctionalTrial ft;
  ft.trial = &still.markers;
  ft.joint = "r_elbow";
  try {
    (void)ik::calibrate(base, set, still.markers, {ft});
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("for r_elbow"), std::string::npos) << w;
    EXPECT_NE(w.find("does not flex the joint"), std::string::npos) << w;
  }
}

TEST(Calibrate, TechnicalMarkersGetSitesWhereTheStaticTrialMeasuredThem) {
  const model::Skeleton base = default_humanoid();
  mocap::MarkerSet set = bundled_set("thesis");
  // A cluster marker on the forearm that the model has no Site for: the simulated subject's Site
  // "r_wrist_rad" measured under another name, placed on r_elbow's segment.
  mocap::MarkerSpec tech;
  tech.name = "FA1";
  tech.site = "fa1_cluster";
  tech.segment = "r_elbow";
  set.markers.push_back(tech);
  sim::SubjectOptions so;
  so.height_m = 1.70;
  so.seed = 2;
  const model::Skeleton subject = sim::make_subject(base, so);
  sim::SimulationOptions o;
  o.frames = 200;
  o.seed = 2;
  o.markers.emplace_back("r_wrist_rad");  // measured twice: once as itself, once as FA1
  auto simulated = sim::simulate(subject, ik::default_calibration_dofs(subject),
                                 sim::MotionSource::of(sim::Motion::static_pose), o);
  simulated.markers.marker_names.back() = "FA1";
  const ik::CalibrationResult res = ik::calibrate(base, set, simulated.markers);
  const auto site = res.subject.find_site("fa1_cluster");
  ASSERT_TRUE(site);
  EXPECT_EQ(res.subject.joint(res.subject.site(*site).joint).name, "r_elbow");
  // Where the subject has that point, within the noise and the model's remaining mismatch.
  EXPECT_LT((res.subject.site(*site).position - subject.site(subject.site_id("r_wrist_rad")).position).norm(), 0.006);
  // Anatomical landmarks move onto the subject's as well: r_wrist_rad, measured as itself, lands
  // where the subject has it.
  bool moved_landmark = false;
  for (const auto& s : res.sites) moved_landmark = moved_landmark || s.site == "r_wrist_rad";
  EXPECT_TRUE(moved_landmark);
  const auto wrist = subject.site_id("r_wrist_rad");
  EXPECT_LT((res.subject.site(res.subject.site_id("r_wrist_rad")).position - subject.site(wrist).position).norm(), 0.006);
  // Unless asked to keep them where scaling put them.
  ik::CalibrationOptions keep;
  keep.place_landmarks = false;
  const ik::CalibrationResult kept = ik::calibrate(base, set, simulated.markers, {}, keep);
  for (const auto& s : kept.sites) EXPECT_NE(s.site, "r_wrist_rad");
}

TEST(Calibrate, BadInputsAreNamed) {
  const model::Skeleton base = default_humanoid();
  mocap::MarkerSet set = bundled_set("thesis");
  sim::SimulationOptions o;
  o.frames = 50;
  const auto simulated = sim::simulate(base, ik::default_calibration_dofs(base),
                                       sim::MotionSource::of(sim::Motion::static_pose), o);
  // A scaling rule naming a joint the model lacks.
  mocap::MarkerSet bad = set;
  bad.scaling[1].joints = {"r_clavicle_typo"};
  try {
    (void)ik::calibrate(base, bad, simulated.markers);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("r_clavicle_typo"), std::string::npos) << e.what();
  }
  // A technical marker on a segment the model lacks.
  bad = set;
  mocap::MarkerSpec tech;
  tech.name = "r_hand";  // replaces the hand entry
  tech.site = "cluster_site";
  tech.segment = "r_tentacle";
  bad.markers.back() = tech;
  bad.markers.erase(std::find_if(bad.markers.begin(), bad.markers.end(), [](auto& m) { return m.name == "r_hand" && m.site == "r_hand"; }));
  bad.scaling.clear();
  try {
    (void)ik::calibrate(base, bad, simulated.markers);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("r_tentacle"), std::string::npos) << e.what();
  }
  // A functional trial in which the joint's segment carries no marker.
  ik::FunctionalTrial ft;
  ft.trial = &simulated.markers;
  ft.joint = "l_shoulder";
  try {
    (void)ik::calibrate(base, set, simulated.markers, {ft});
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no marker of the set is carried by l_shoulder"), std::string::npos) << e.what();
  }
}

TEST(CalibrateCli, WritesASubjectModelThatSolveReadsAndAReport) {
  TempDir dir("calibrate-cli");
  const std::string st = (dir.path / "STATIC.tsv").string(), abd = (dir.path / "ABD.tsv").string();
  ASSERT_EQ(run("simulate STATIC --frames 200 --height 1.66 --seed 4 --quiet -o " + st), 0);
  ASSERT_EQ(run("simulate ABD --frames 300 --height 1.66 --seed 4 --quiet -o " + abd), 0);
  const std::string subj = (dir.path / "subject.x3d").string();
  std::string out;
  ASSERT_EQ(run("calibrate " + st + " --model default --markers thesis -o " + subj, &out), 0) << out;
  EXPECT_NE(out.find("scale factors"), std::string::npos) << out;
  std::ifstream rep(dir.path / "subject.calibration.json");
  ASSERT_TRUE(rep.good());
  const nlohmann::json j = nlohmann::json::parse(rep);
  EXPECT_EQ(j["format"], "rameno-calibration");
  EXPECT_LT(j["marker_error_m"]["after"]["rms"].get<double>(), j["marker_error_m"]["before"]["rms"].get<double>());
  EXPECT_TRUE(fs::exists(dir.path / "subject.calibration.txt"));
  // The calibrated model solves the subject's ABD closer than the default humanoid does.
  ASSERT_EQ(run("solve " + abd + " --model default --quiet -o " + (dir.path / "d").string(), &out), 0) << out;
  ASSERT_EQ(run("solve " + abd + " --model " + subj + " --quiet -o " + (dir.path / "c").string(), &out), 0) << out;
  auto rms = [&](const char* d) {
    std::ifstream in(dir.path / d / "summary.json");
    return nlohmann::json::parse(in)["marker_error_m"]["rms"].get<double>();
  };
  EXPECT_LT(rms("c"), rms("d"));
  // The elbow axis from a simulated flexion trial: reported with its direction and sweep.
  const std::string flex = (dir.path / "ELBOWFLEX.tsv").string();
  ASSERT_EQ(run("simulate ELBOWFLEX --height 1.66 --seed 4 --quiet -o " + flex), 0);
  ASSERT_EQ(run("calibrate " + st + " --functional " + flex + ":r_elbow -o " + (dir.path / "el.x3d").string(), &out), 0) << out;
  EXPECT_NE(out.find("functional r_elbow axis from"), std::string::npos) << out;
  std::ifstream erep(dir.path / "el.calibration.json");
  const nlohmann::json ej = nlohmann::json::parse(erep);
  ASSERT_EQ(ej["functional"].size(), 1u);
  EXPECT_EQ(ej["functional"][0]["fit"], "axis");
  EXPECT_NEAR(ej["functional"][0]["swept_deg"].get<double>(), 120.0, 5.0);
  // The epicondyle axis of the default humanoid is the model's -x (right arm, lateral).
  EXPECT_LT(ej["functional"][0]["axis"][0].get<double>(), -0.99);
  // The subject file carries the turned axes (limitOrientation), and reads back with them.
  auto el = io::read_hanim((dir.path / "el.x3d").string());
  ASSERT_TRUE(el.ok()) << el.error().to_string();
  const Eigen::Matrix3d fr = anatomy::default_joint_spec(*el, el->joint_id("r_elbow")).frame;
  const Eigen::Vector3d fitted(ej["functional"][0]["axis"][0].get<double>(), ej["functional"][0]["axis"][1].get<double>(),
                               ej["functional"][0]["axis"][2].get<double>());
  EXPECT_NEAR(std::abs(fr.col(2).dot(fitted)), 1.0, 1e-6);  // the X3D file's 7 significant digits
  EXPECT_GT(ej["functional"][0]["dof_axis_turned_deg"].get<double>(), 0.5);
}

// Real data (Kinetics Toolkit wheelchair racing, Apache-2.0, copied into tests/data): the bundled
// set has no landmark but the sternum and lateral epicondyles, so the default humanoid cannot
// place the propulsion at all; calibrated from the static trial and the five probing trials it
// solves every frame with a median marker error under the 3 cm at which solve warns.
TEST(CalibrateCli, RealWheelchairDataWithProbedLandmarks) {
  const fs::path k = fs::path(RAMENO_TEST_DATA_DIR) / "c3d" / "ktk-wheelchair-racing";
  TempDir dir("calibrate-ktk");
  std::string probing;
  for (const auto& [file, landmark] : {std::pair{"acromion_R", "AcromionR"}, {"medial_epicondyle_R", "MedialEpicondyleR"},
                                       {"olecrane_R", "OlecraneR"}, {"radial_styloid_R", "RadialStyloidR"},
                                       {"ulnar_styloid_R", "UlnarStyloidR"}})
    probing += " --probing " + (k / (std::string("kinematics_racing_probing_") + file + ".c3d")).string() + ":" + landmark;
  const std::string subj = (dir.path / "subject.x3d").string();
  std::string out;
  ASSERT_EQ(run("calibrate " + (k / "kinematics_racing_static.c3d").string() + " --markers ktk-wheelchair" + probing +
                    " -o " + subj,
                &out),
            0)
      << out;
  EXPECT_EQ(out.find("mm from its Site"), std::string::npos) << "each trial probes its own landmark: " << out;
  std::ifstream rep(dir.path / "subject.calibration.json");
  const nlohmann::json j = nlohmann::json::parse(rep);
  ASSERT_EQ(j["probed"].size(), 5u);
  std::map<std::string, nlohmann::json> probed;
  for (const auto& p : j["probed"]) {
    probed[p["landmark"]] = p;
    // The pointer is rigid (its definition fits to a fraction of a millimetre) and was held still.
    EXPECT_LT(p["probe_fit_rms_m"].get<double>(), 0.001) << p.dump();
    EXPECT_LT(p["spread_m"].get<double>(), 0.005) << p.dump();
    EXPECT_GT(p["frames"].get<int>(), 100) << p.dump();
  }
  // Anatomy the probes must reproduce (independent of rameno's model): the forearm, epicondyles
  // to styloids, is 22-30 cm in adults.
  bool medial = false;
  for (const auto& m : j["markers"]) medial = medial || m["marker"] == "MedialEpicondyleR";
  EXPECT_TRUE(medial) << "the probed landmark takes part in the calibration";
  double forearm = 0.0;
  for (const auto& sf : j["scale_factors"])
    if (sf["rule"] == "r_forearm")
      for (const auto& pr : sf["pairs"]) forearm = std::max(forearm, pr["measured_m"].get<double>());
  EXPECT_GT(forearm, 0.22);
  EXPECT_LT(forearm, 0.30);
  // The propulsion: the default humanoid places no frame; the calibrated one solves all of them.
  const std::string prop = (k / "kinematics_racing_propulsion.c3d").string();
  EXPECT_EQ(run("solve " + prop + " --markers ktk-wheelchair --quiet -o " + (dir.path / "d").string(), &out), 1) << out;
  EXPECT_NE(out.find("the root markers WheelchairRearR, WheelchairRearL, WheelchairFront"), std::string::npos) << out;
  EXPECT_NE(out.find("have no Site"), std::string::npos) << out;
  EXPECT_NE(out.find("rameno calibrate"), std::string::npos) << out;
  ASSERT_EQ(run("solve " + prop + " --model " + subj + " --markers ktk-wheelchair --solver dls -o " +
                    (dir.path / "c").string(),
                &out),
            0)
      << out;
  std::ifstream in(dir.path / "c" / "summary.json");
  const nlohmann::json sj = nlohmann::json::parse(in);
  EXPECT_EQ(sj["frames"].get<int>(), 700);
  EXPECT_LT(sj["marker_error_m"]["median"].get<double>(), 0.030);
  EXPECT_EQ(out.find("rameno calibrate"), std::string::npos) << "solve still suggests calibrating: " << out;
  // The elbow does not move as a hinge between these clusters: the axis fit is refused, and says so.
  EXPECT_EQ(run("calibrate " + (k / "kinematics_racing_static.c3d").string() + " --markers ktk-wheelchair --functional " +
                    prop + ":r_elbow -o " + (dir.path / "elbow.x3d").string(),
                &out),
            1)
      << out;
  EXPECT_NE(out.find("not about one fixed axis"), std::string::npos) << out;
}

TEST(CalibrateCli, ProbingMistakesAreNamed) {
  const fs::path k = fs::path(RAMENO_TEST_DATA_DIR) / "c3d" / "ktk-wheelchair-racing";
  TempDir dir("calibrate-probing");
  const std::string base = "calibrate " + (k / "kinematics_racing_static.c3d").string() + " --markers ktk-wheelchair -o " +
                           (dir.path / "s.x3d").string() + " --probing ";
  const std::string acromion = (k / "kinematics_racing_probing_acromion_R.c3d").string();
  std::string out;
  EXPECT_EQ(run(base + acromion, &out), 2) << out;  // no landmark named
  EXPECT_NE(out.find("expected TRIAL:LANDMARK[:PROBE]"), std::string::npos) << out;
  EXPECT_EQ(run(base + acromion + ":Sternum", &out), 2) << out;  // a measured marker, not a probed one
  EXPECT_NE(out.find("marker \"Sternum\""), std::string::npos) << out;
  EXPECT_NE(out.find("has no \"cluster\""), std::string::npos) << out;
  EXPECT_EQ(run(base + acromion + ":AcromionR --probing " + acromion + ":AcromionR", &out), 2) << out;
  EXPECT_NE(out.find("AcromionR is probed twice"), std::string::npos) << out;
  EXPECT_NE(out.find("Run 'rameno calibrate --help'"), std::string::npos) << out;
  EXPECT_EQ(run(base + acromion + ":AcromionR:pen", &out), 2) << out;
  EXPECT_NE(out.find("no probe \"pen\""), std::string::npos) << out;
  EXPECT_NE(out.find("it defines ktk-pointer"), std::string::npos) << out;
  // A trial without the pointer in it.
  EXPECT_EQ(run(base + (k / "kinematics_racing_propulsion.c3d").string() + ":AcromionR", &out), 1) << out;
  EXPECT_NE(out.find("shows three markers of the probe ktk-pointer"), std::string::npos) << out;
  EXPECT_NE(out.find("the pointer is not in this trial"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir.path / "s.x3d"));
  // The acromion's probing trial given for the medial epicondyle: accepted (the pointer and the
  // cluster are there), but the landmark cannot come near its Site, and the user is told.
  EXPECT_EQ(run(base + acromion + ":MedialEpicondyleR", &out), 0) << out;
  EXPECT_NE(out.find("probed landmark MedialEpicondyleR is"), std::string::npos) << out;
  EXPECT_NE(out.find("probes MedialEpicondyleR"), std::string::npos) << out;
}

TEST(CalibrateCli, MalformedInputsGiveClearErrors) {
  TempDir dir("calibrate-bad");
  const std::string st = (dir.path / "S.tsv").string();
  ASSERT_EQ(run("simulate STATIC --frames 50 --quiet -o " + st), 0);
  std::string out;
  EXPECT_EQ(run("calibrate " + st + " -o " + (dir.path / "x.wrl").string(), &out), 2);
  EXPECT_NE(out.find("X3D"), std::string::npos) << out;
  // A scaling pair naming a marker the set lacks: file, line and what is wrong.
  const fs::path set = dir.path / "set.json";
  std::ofstream(set) << "{\n  \"markers\": [ { \"name\": \"a\" }, { \"name\": \"b\" } ],\n  \"scaling\": [\n"
                        "    { \"name\": \"arm\", \"joints\": [\"r_shoulder\"], \"pairs\": [[\"a\", \"c\"]] }\n  ]\n}\n";
  EXPECT_EQ(run("calibrate " + st + " --markers " + set.string() + " -o " + (dir.path / "s.x3d").string(), &out), 1);
  EXPECT_NE(out.find("set.json:4"), std::string::npos) << out;
  EXPECT_NE(out.find("\"c\" is neither a marker of this set"), std::string::npos) << out;
  // An elbow "flexion" trial without flexion: refused, naming the joint and why.
  EXPECT_EQ(run("calibrate " + st + " --functional " + st + ":r_elbow -o " + (dir.path / "s.x3d").string(), &out), 1);
  EXPECT_NE(out.find("r_elbow: axis fit: the markers do not circle about an axis"), std::string::npos) << out;
  // A functional trial naming a joint the model lacks.
  EXPECT_EQ(run("calibrate " + st + " --functional " + st + ":r_wing -o " + (dir.path / "s.x3d").string(), &out), 1);
  EXPECT_NE(out.find("no joint \"r_wing\""), std::string::npos) << out;
  // A missing static trial.
  EXPECT_EQ(run("calibrate " + (dir.path / "none.tsv").string() + " -o " + (dir.path / "s.x3d").string(), &out), 1);
  EXPECT_FALSE(fs::exists(dir.path / "s.x3d"));
}

}  // namespace
