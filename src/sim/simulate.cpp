#include "rameno/sim/simulate.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "random.hpp"
#include "rameno/anatomy/defaults.hpp"
#include "rameno/anatomy/isb_frames.hpp"
#include "rameno/math/angle.hpp"
#include "rameno/math/euler.hpp"
#include "rameno/math/rotation.hpp"
#include "rameno/model/pose.hpp"

namespace rameno::sim {
namespace {

// Random streams (random.hpp): each seeded from the trial seed and its own id, so that e.g. adding
// gaps does not change the noise.
constexpr std::uint64_t kNoiseStream = 2, kGapStream = 3, kSwayStream = 4;

const std::vector<std::string> kPelvis{"r_pelvis", "l_pelvis", "sacrum_cra"};

Eigen::Vector3d unit(const Eigen::Vector3d& v, const std::string& what) {
  const double n = v.norm();
  if (!(n > 1e-9)) throw std::invalid_argument("simulate: " + what + " is degenerate in the subject");
  return v / n;
}

Eigen::Vector3d site_of(const model::Skeleton& s, const std::string& name, const std::string& fallback = {}) {
  if (auto id = s.find_site(name)) return s.site(*id).position;
  if (!fallback.empty())
    if (auto id = s.find_site(fallback)) return s.site(*id).position;
  throw std::invalid_argument("simulate: the subject has no Site " + name + (fallback.empty() ? "" : " or " + fallback));
}

model::JointId child_joint(const model::Skeleton& s, const char* name, model::JointId parent) {
  const auto j = s.find_joint(name);
  if (!j || s.joint(*j).parent != parent)
    throw std::invalid_argument(std::string("simulate: the subject has no joint ") + name + " below " + s.joint(parent).name);
  return *j;
}

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

std::string number(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

Eigen::Quaterniond quat(const Eigen::Matrix3d& m) { return math::quat_from_matrix(m); }

}  // namespace

const std::vector<std::string>& thesis_arm_markers() {
  static const std::vector<std::string> names{"r_pelvis",  "l_pelvis",    "sacrum_cra",  "vt1",
                                              "r_acromion", "r_deltoid",  "r_elbow_lat", "r_elbow_med",
                                              "r_wrist_rad", "r_wrist_uln", "r_hand"};
  return names;
}

MotionSource MotionSource::of(Motion m) {
  MotionSource s;
  s.name = std::string(motion_code(m));
  s.builtin = m;
  return s;
}

MotionSource MotionSource::from_curves(std::string name, MotionCurves curves) {
  MotionSource s;
  s.name = std::move(name);
  s.curves = std::move(curves);
  return s;
}

ArmPosture MotionSource::at(std::size_t frame, std::size_t frames, double rate_hz) const {
  if (builtin) return builtin_arm_motion(*builtin, frames > 1 ? static_cast<double>(frame) / static_cast<double>(frames - 1) : 0.0);
  return curves.at(static_cast<double>(frame) / rate_hz);
}

std::vector<double> joint_dof_angles(const anatomy::DofModel& dofs, model::JointId j, const Eigen::Quaterniond& rotation,
                                     const std::vector<double>* reference) {
  const anatomy::JointDofs& jd = dofs.joint(j);
  if (jd.count == 0) return {};
  // The joint's application order, innermost first, completed with the axes it lacks (outermost).
  std::string seq = jd.sequence;
  for (char c : std::string("xyz"))
    if (seq.find(c) == std::string::npos) seq += c;
  const auto es = math::parse_euler_sequence(seq);
  if (!es) throw std::invalid_argument("joint_dof_angles: joint sequence \"" + jd.sequence + "\" is not an axis sequence");
  // DofModel: R = R(a3, q3) R(a2, q2) R(a1, q1) about the frame's axes = extrinsic (s1 s2 s3).
  Eigen::Vector3d a = math::euler_decompose(*es, math::matrix_from_quat(rotation), jd.frame, math::EulerConvention::Extrinsic);
  const std::size_t n = static_cast<std::size_t>(jd.count);
  const bool has_reference = reference && reference->size() == n;
  if (n == 3) {
    // Continuous curves: the solution nearest to the reference (the previous frame). Near gimbal
    // lock the outer two angles are ill-defined and a jump is inherent; there, and without a
    // reference, the solution with the smaller angles, so that e.g. GH abduction beyond 90° reads
    // as such rather than as a folded 80° with the other two DOFs near 180°.
    const Eigen::Vector3d ref = has_reference ? Eigen::Vector3d((*reference)[0], (*reference)[1], (*reference)[2])
                                              : Eigen::Vector3d::Zero();
    if (has_reference && math::gimbal_lock_margin(*es, ref[1]) > math::deg_to_rad(15.0)) {
      a = math::euler_closest(*es, a, ref);
    } else {
      const Eigen::Vector3d b = math::euler_alternative(*es, a);
      if (b.norm() < a.norm()) a = b;
    }
  } else if (has_reference) {
    for (std::size_t k = 0; k < n; ++k)
      a[static_cast<Eigen::Index>(k)] = math::unwrap_angle(a[static_cast<Eigen::Index>(k)], (*reference)[k]);
  }
  std::vector<double> out(n);
  for (std::size_t k = 0; k < n; ++k) out[k] = a[static_cast<Eigen::Index>(k)];
  return out;
}

namespace {

// ---- the steps of simulate() ----------------------------------------------------------------

void check_inputs(const model::Skeleton& s, const anatomy::DofModel& dofs, const MotionSource& motion,
                  const SimulationOptions& o) {
  if (o.frames < 2) throw std::invalid_argument("simulate: a trial needs at least 2 frames");
  if (!(o.rate_hz > 0.0) || !std::isfinite(o.rate_hz)) throw std::invalid_argument("simulate: the rate must be positive");
  if (!(o.noise_sd_m >= 0.0) || !(o.artefact.scale >= 0.0) || !(o.sway_rad >= 0.0) || !std::isfinite(o.noise_sd_m) ||
      !std::isfinite(o.artefact.scale) || !std::isfinite(o.sway_rad))
    throw std::invalid_argument("simulate: noise, artefact and sway amplitudes must be finite and not negative");
  if (o.gap_min_frames < 1 || o.gap_max_frames < o.gap_min_frames)
    throw std::invalid_argument("simulate: gap lengths must satisfy 1 <= min <= max");
  if (dofs.joint_count() != s.joint_count())
    throw std::invalid_argument("simulate: the DOF model was not built for this subject");
  if (!motion.builtin)
    if (auto why_not = motion.curves.invalid_reason()) throw std::invalid_argument("simulate: " + *why_not);
}

anatomy::IsbShoulderFrames shoulder_frames(const model::Skeleton& s) {
  std::string why;
  const auto isb = anatomy::isb_shoulder_frames(s, &why);
  if (!isb) throw std::invalid_argument("simulate: " + why);
  return *isb;
}

// The subject's own rest girdle, from which the rhythm's changes are counted.
anatomy::ShoulderRhythm subject_rhythm(const anatomy::IsbShoulderFrames& isb, const Eigen::Matrix3d& h_rest,
                                       anatomy::RhythmModel model) {
  const Eigen::Matrix3d& t0 = isb.thorax_rest;
  anatomy::GirdleAngles rest;
  rest.clavicle = anatomy::clavicle_angles(t0.transpose() * isb.clavicle_rest);
  rest.scapula = anatomy::scapula_angles(t0.transpose() * isb.scapula_rest);
  const anatomy::HumerothoracicAngles rest_dir = anatomy::humerus_direction_angles(h_rest.col(1));
  return anatomy::ShoulderRhythm(model, rest, rest_dir.plane_of_elevation, rest_dir.elevation);
}

// The subject's right arm and trunk as the simulation moves them (model space at rest).
struct Arm {
  anatomy::IsbShoulderFrames isb;  // thorax, clavicle (SC), scapula (AC), humerus (GH) and their rest frames
  model::JointId elbow, wrist;
  Eigen::Matrix3d h_rest;          // humerus in thorax axes at rest
  anatomy::ShoulderRhythm rhythm;
  Eigen::Vector3d flex_axis, pro_axis, wflex_axis, dev_axis;
  std::vector<model::JointId> spine;  // the vertebrae from the thorax down

  Arm(const model::Skeleton& s, anatomy::RhythmModel model)
      : isb(shoulder_frames(s)), elbow(child_joint(s, "r_elbow", isb.humerus)), wrist(child_joint(s, "r_wrist", elbow)),
        h_rest(isb.thorax_rest.transpose() * isb.humerus_rest), rhythm(subject_rhythm(isb, h_rest, model)) {
    // Distal axes from the landmarks (model space at rest; right arm): elbow flexion about EM -> EL
    // (the forearm comes forward), pronation about wrist -> elbow (the palm turns backwards), wrist
    // flexion about the ulnar -> radial styloid line (the fingers go towards the palm), ulnar
    // deviation about flexion axis x distal direction.
    const Eigen::Vector3d el = site_of(s, "r_humerus_lateral_epicondyle", "r_elbow_lat");
    const Eigen::Vector3d em = site_of(s, "r_humerus_medial_epicondyle", "r_elbow_med");
    const Eigen::Vector3d rs = site_of(s, "r_radial_styloid", "r_wrist_rad");
    const Eigen::Vector3d us = site_of(s, "r_ulnar_styloid", "r_wrist_uln");
    flex_axis = unit(el - em, "the epicondyle axis");
    pro_axis = unit(s.joint(elbow).center - s.joint(wrist).center, "the forearm");
    wflex_axis = unit(rs - us, "the styloid axis");
    dev_axis = unit(wflex_axis.cross(-pro_axis), "the wrist deviation axis");
    // The spine carries the trunk's motion, spread evenly over its vertebrae up to the thorax.
    for (model::JointId j = isb.thorax;; j = *s.joint(j).parent) {
      if (anatomy::is_vertebra(s.joint(j).name)) spine.push_back(j);
      if (!s.joint(j).parent) break;
    }
  }

  // The joints the simulation moves, in skeleton order.
  [[nodiscard]] std::vector<model::JointId> moving() const {
    std::vector<model::JointId> joints = spine;
    for (auto j : {isb.clavicle, isb.scapula, isb.humerus, elbow, wrist}) joints.push_back(j);
    std::sort(joints.begin(), joints.end());
    return joints;
  }
};

// Markers and the scapular / humeral joints they sit on.
struct MarkerModel {
  std::vector<model::SiteId> sites;  // per marker
  std::vector<double> twist_lag;     // per marker: how far it lags the humerus's axial rotation
  std::vector<bool> acromion;        // per marker: slides on the acromion at high elevation
  model::SiteId ts, ai, aa;          // the scapula's landmarks, for the truth
};

MarkerModel marker_model(const model::Skeleton& s, const SimulationOptions& o, model::JointId gh) {
  MarkerModel mk;
  for (const auto& m : o.markers) {
    const auto id = s.find_site(m);
    if (!id) throw std::invalid_argument("simulate: the subject has no Site " + m + " for the marker of that name");
    mk.sites.push_back(*id);
  }
  mk.twist_lag.assign(o.markers.size(), 0.0);
  mk.acromion.assign(o.markers.size(), false);
  for (std::size_t m = 0; m < o.markers.size(); ++m) {
    if (o.markers[m] == "r_deltoid") mk.twist_lag[m] = o.artefact.scale * o.artefact.deltoid_twist_lag;
    if (o.markers[m] == "r_elbow_lat" || o.markers[m] == "r_elbow_med")
      mk.twist_lag[m] = o.artefact.scale * o.artefact.epicondyle_twist_lag;
    mk.acromion[m] = o.markers[m] == "r_acromion";
    if (mk.twist_lag[m] != 0.0 && s.site(mk.sites[m]).joint != gh)
      throw std::invalid_argument("simulate: the Site " + o.markers[m] + " is not carried by r_shoulder");
  }
  mk.ts = s.site_id("r_trigonum_spinae");
  mk.ai = s.site_id("r_angulus_inferior");
  mk.aa = s.site_id("r_angulus_acromialis");
  return mk;
}

// The trial and its truth with their headers and every frame allocated.
SimulatedTrial empty_trial(const MotionSource& motion, const SimulationOptions& o) {
  SimulatedTrial out;
  mocap::MarkerTrial& trial = out.markers;
  trial.format = "synthetic";
  trial.marker_names = o.markers;
  trial.rate_hz = o.rate_hz;
  trial.resize(o.frames, o.markers.size());
  trial.lab_axes = o.lab_axes;
  trial.source_units = "mm";
  trial.metadata["NO_OF_CAMERAS"] = std::to_string(o.cameras);
  trial.metadata["DESCRIPTION"] = "rameno simulate " + motion.name + " (synthetic; seed " + std::to_string(o.seed) + ")";

  GroundTruth& truth = out.truth;
  truth.rate_hz = o.rate_hz;
  truth.frame_numbers = trial.frame_numbers;
  truth.times = trial.times;
  truth.lab_axes = o.lab_axes;
  truth.metadata["motion"] = motion.name;
  truth.metadata["seed"] = std::to_string(o.seed);
  truth.metadata["frames"] = std::to_string(o.frames);
  truth.metadata["noise_mm"] = number(o.noise_sd_m * 1000.0);
  truth.metadata["sta"] = number(o.artefact.scale);
  truth.metadata["sta_acromion_mm"] = number(o.artefact.acromion_slide_m * 1000.0);
  truth.metadata["sta_deltoid_lag"] = number(o.artefact.deltoid_twist_lag);
  truth.metadata["sta_epicondyle_lag"] = number(o.artefact.epicondyle_twist_lag);
  truth.metadata["sway_deg"] = number(math::rad_to_deg(o.sway_rad));
  truth.metadata["gaps"] = std::to_string(o.gaps);
  truth.metadata["rhythm"] = std::string(anatomy::rhythm_model_name(o.rhythm));
  truth.frames.resize(o.frames);
  return out;
}

// Trunk: the motion's own angles plus the sway (slow, incommensurate frequencies), spread evenly
// over the spine.
void pose_trunk(const Arm& arm, const SimulationOptions& o, const std::array<double, 3>& sway_phase, double t,
                const ArmPosture& a, model::Pose& pose) {
  double flex = a.trunk_flexion, lateral = a.trunk_lateral_bending, axial = a.trunk_axial_rotation;
  if (o.sway_rad > 0.0) {
    flex += o.sway_rad * std::sin(math::kTwoPi * 0.23 * t + sway_phase[0]);
    lateral += 0.6 * o.sway_rad * std::sin(math::kTwoPi * 0.17 * t + sway_phase[1]);
    axial += 0.4 * o.sway_rad * std::sin(math::kTwoPi * 0.11 * t + sway_phase[2]);
  }
  if (arm.spine.empty()) return;
  const double n = static_cast<double>(arm.spine.size());
  // Model axes: forward flexion about +X (the humanoid's left), bending to the right about +Z,
  // turning to the left about +Y.
  const Eigen::Quaterniond v = Eigen::AngleAxisd(axial / n, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(lateral / n, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(flex / n, Eigen::Vector3d::UnitX());
  for (auto j : arm.spine) pose.joint_rotations[static_cast<std::size_t>(j.value)] = v;
}

// One frame's shoulder: the humerus relative to the thorax, the girdle the rhythm gives it, the
// scapula in the world and the girdle's joint rotations.
struct Shoulder {
  Eigen::Matrix3d h_rel, w_scap;
  anatomy::HumerothoracicAngles dir;
  anatomy::GirdleAngles girdle;
  Eigen::Quaterniond r_sc, r_ac, r_gh;
};

// Poses the arm on the thorax's world orientation `w_thorax`.
Shoulder pose_arm(const Arm& arm, const Eigen::Matrix3d& w_thorax, const ArmPosture& a, model::Pose& pose) {
  const Eigen::Matrix3d& t0 = arm.isb.thorax_rest;
  const Eigen::Matrix3d& c0 = arm.isb.clavicle_rest;
  const Eigen::Matrix3d& s0 = arm.isb.scapula_rest;
  const Eigen::Matrix3d& h0 = arm.isb.humerus_rest;
  // Humerus relative to the thorax (ISB thorax axes), then the rhythm from its true elevation.
  Shoulder sh;
  const Eigen::Matrix3d swing_twist =
      anatomy::humerothoracic_rotation({a.plane_of_elevation, a.elevation, a.twist - a.plane_of_elevation});
  sh.h_rel = swing_twist * arm.h_rest;
  sh.dir = anatomy::humerus_direction_angles(sh.h_rel.col(1));
  sh.girdle = arm.rhythm(sh.dir.plane_of_elevation, sh.dir.elevation);
  const Eigen::Matrix3d c_rel = anatomy::clavicle_rotation(sh.girdle.clavicle);
  const Eigen::Matrix3d s_rel = anatomy::scapula_rotation(sh.girdle.scapula);

  // Segment orientations in the world, then joint rotations in each parent's frame.
  const Eigen::Matrix3d w_clav = w_thorax * t0 * c_rel * c0.transpose();
  sh.w_scap = w_thorax * t0 * s_rel * s0.transpose();
  const Eigen::Matrix3d w_hum = w_thorax * t0 * sh.h_rel * h0.transpose();
  sh.r_sc = quat(w_thorax.transpose() * w_clav);
  sh.r_ac = quat(w_clav.transpose() * sh.w_scap);
  sh.r_gh = quat(sh.w_scap.transpose() * w_hum);
  pose.joint_rotations[static_cast<std::size_t>(arm.isb.clavicle.value)] = sh.r_sc;
  pose.joint_rotations[static_cast<std::size_t>(arm.isb.scapula.value)] = sh.r_ac;
  pose.joint_rotations[static_cast<std::size_t>(arm.isb.humerus.value)] = sh.r_gh;
  pose.joint_rotations[static_cast<std::size_t>(arm.elbow.value)] =
      (Eigen::AngleAxisd(a.elbow_flexion, arm.flex_axis) * Eigen::AngleAxisd(a.pronation, arm.pro_axis)).normalized();
  pose.joint_rotations[static_cast<std::size_t>(arm.wrist.value)] =
      (Eigen::AngleAxisd(a.wrist_flexion, arm.wflex_axis) * Eigen::AngleAxisd(a.wrist_deviation, arm.dev_axis))
          .normalized();
  return sh;
}

// Markers of frame f: Sites, then soft-tissue artefact, then noise.
void record_markers(const Arm& arm, const MarkerModel& mk, const SimulationOptions& o, const ArmPosture& a,
                    const Shoulder& sh, const model::KinematicsWorkspace& ws, detail::Random& noise, std::size_t f,
                    mocap::MarkerTrial& trial) {
  // Medial and backwards along the scapula's spine, in its ISB frame (X forward, Z lateral).
  const Eigen::Vector3d slide_dir = Eigen::Vector3d(-0.5, 0.0, -std::sqrt(0.75));
  const Eigen::Vector3d gh_w = ws.joint_position[static_cast<std::size_t>(arm.isb.humerus.value)];
  const Eigen::Vector3d elbow_w = ws.joint_position[static_cast<std::size_t>(arm.elbow.value)];
  const Eigen::Vector3d hum_axis = unit(gh_w - elbow_w, "the humerus");
  const double slide = o.artefact.scale * o.artefact.acromion_slide_m *
                       smoothstep((sh.dir.elevation - math::deg_to_rad(60.0)) / math::deg_to_rad(90.0));
  for (std::size_t m = 0; m < o.markers.size(); ++m) {
    Eigen::Vector3d p = ws.site_position[static_cast<std::size_t>(mk.sites[m].value)];
    if (mk.twist_lag[m] != 0.0) p = gh_w + Eigen::AngleAxisd(-mk.twist_lag[m] * a.twist, hum_axis) * (p - gh_w);
    if (mk.acromion[m]) p += slide * (sh.w_scap * arm.isb.scapula_rest * slide_dir);
    if (o.noise_sd_m > 0.0)
      for (int k = 0; k < 3; ++k) p[k] += o.noise_sd_m * noise.normal();
    trial.at(f, m) = p;
  }
}

void record_truth(const Arm& arm, const MarkerModel& mk, const model::Pose& pose, const Shoulder& sh,
                  const model::KinematicsWorkspace& ws, TruthFrame& tf) {
  auto site = [&](model::SiteId id) { return ws.site_position[static_cast<std::size_t>(id.value)]; };
  auto joint = [&](model::JointId id) { return ws.joint_position[static_cast<std::size_t>(id.value)]; };
  tf.root_translation = pose.root_translation;
  tf.root_rotation = pose.root_rotation;
  // Principal ISB angles: near the thorax's axis plane and axial rotation trade off (their sum
  // is what is defined), so no unwrapping could make both continuous there.
  tf.humerothoracic = anatomy::humerothoracic_angles(sh.h_rel);
  tf.humerothoracic_rotation = quat(sh.h_rel);
  tf.girdle = sh.girdle;
  tf.joint_rotations = {sh.r_sc, sh.r_ac, sh.r_gh};
  tf.points[static_cast<std::size_t>(TruthPoint::trigonum_spinae)] = site(mk.ts);
  tf.points[static_cast<std::size_t>(TruthPoint::angulus_inferior)] = site(mk.ai);
  tf.points[static_cast<std::size_t>(TruthPoint::angulus_acromialis)] = site(mk.aa);
  tf.points[static_cast<std::size_t>(TruthPoint::glenohumeral)] = joint(arm.isb.humerus);
  tf.points[static_cast<std::size_t>(TruthPoint::acromioclavicular)] = joint(arm.isb.scapula);
  tf.points[static_cast<std::size_t>(TruthPoint::sternoclavicular)] = joint(arm.isb.clavicle);
}

// Poses the subject frame by frame into `out`'s markers and truth; returns the rotations of the
// `moving` joints, frame by frame, for the DOF columns.
std::vector<Eigen::Quaterniond> simulate_frames(const model::Skeleton& s, const Arm& arm, const MarkerModel& mk,
                                                const MotionSource& motion, const SimulationOptions& o,
                                                const std::vector<model::JointId>& moving, SimulatedTrial& out) {
  std::vector<Eigen::Quaterniond> rotations(o.frames * moving.size());
  detail::Random noise(detail::mix_seed(o.seed, kNoiseStream ^ detail::name_hash(motion.name)));
  detail::Random sway_rng(detail::mix_seed(o.seed, kSwayStream));
  std::array<double, 3> sway_phase{};
  for (double& p : sway_phase) p = sway_rng.uniform(0.0, math::kTwoPi);

  model::Pose pose(s);
  pose.root_translation = o.position;
  pose.root_rotation = Eigen::Quaterniond(Eigen::AngleAxisd(o.heading_rad, Eigen::Vector3d::UnitY()));
  model::KinematicsWorkspace ws(s);
  for (std::size_t f = 0; f < o.frames; ++f) {
    const double t = static_cast<double>(f) / o.rate_hz;
    const ArmPosture a = motion.at(f, o.frames, o.rate_hz);
    for (auto& r : pose.joint_rotations) r = Eigen::Quaterniond::Identity();
    pose_trunk(arm, o, sway_phase, t, a, pose);
    model::forward_kinematics(s, pose, ws);
    const Eigen::Matrix3d w_thorax = ws.joint_rotation[static_cast<std::size_t>(arm.isb.thorax.value)];
    const Shoulder sh = pose_arm(arm, w_thorax, a, pose);
    model::forward_kinematics(s, pose, ws);
    record_markers(arm, mk, o, a, sh, ws, noise, f, out.markers);
    record_truth(arm, mk, pose, sh, ws, out.truth.frames[f]);
    for (std::size_t k = 0; k < moving.size(); ++k)
      rotations[f * moving.size() + k] = pose.joint_rotations[static_cast<std::size_t>(moving[k].value)];
  }
  return rotations;
}

// Gaps, from their own stream.
void add_gaps(const SimulationOptions& o, const MotionSource& motion, mocap::MarkerTrial& trial) {
  std::vector<std::size_t> candidates;
  for (std::size_t m = 0; m < o.markers.size(); ++m) {
    const auto& name = o.markers[m];
    const bool listed = o.gap_markers.empty()
                            ? std::find(kPelvis.begin(), kPelvis.end(), name) == kPelvis.end()
                            : std::find(o.gap_markers.begin(), o.gap_markers.end(), name) != o.gap_markers.end();
    if (listed) candidates.push_back(m);
  }
  if (candidates.empty()) throw std::invalid_argument("simulate: no marker may have gaps");
  detail::Random rng(detail::mix_seed(o.seed, kGapStream ^ detail::name_hash(motion.name)));
  for (std::size_t g = 0; g < o.gaps; ++g) {
    const std::size_t m = candidates[rng.below(candidates.size())];
    const std::size_t length = o.gap_min_frames + rng.below(o.gap_max_frames - o.gap_min_frames + 1);
    const std::size_t start = rng.below(o.frames);
    for (std::size_t f = start; f < std::min(o.frames, start + length); ++f) trial.at(f, m) = mocap::MarkerTrial::gap();
  }
}

// One DOF column of the truth.
struct Column {
  std::size_t joint_slot;    // index into `moving`
  std::size_t dof_in_joint;  // DofModel order within the joint
};

// DOF columns: the moving joints whose rotation ever leaves the identity, proximal first, each
// joint's DOFs in x, y, z order (as angles.csv); their labels go to `labels`.
std::vector<Column> dof_columns(const model::Skeleton& s, const anatomy::DofModel& dofs,
                                const std::vector<model::JointId>& moving,
                                const std::vector<Eigen::Quaterniond>& rotations, std::size_t frames,
                                std::vector<std::string>& labels) {
  std::vector<Column> columns;
  for (std::size_t slot = 0; slot < moving.size(); ++slot) {
    bool moves = false;
    for (std::size_t f = 0; f < frames && !moves; ++f)
      moves = math::rotation_angle(rotations[f * moving.size() + slot]) > 1e-12;
    const auto& jd = dofs.joint(moving[slot]);
    if (!moves || jd.count <= 0) continue;
    std::vector<std::size_t> order(static_cast<std::size_t>(jd.count));
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
      return dofs.dof(anatomy::DofIndex{jd.first + static_cast<std::int32_t>(x)}).name <
             dofs.dof(anatomy::DofIndex{jd.first + static_cast<std::int32_t>(y)}).name;
    });
    for (auto k : order) {
      columns.push_back({slot, k});
      labels.push_back(dofs.label(s, anatomy::DofIndex{jd.first + static_cast<std::int32_t>(k)}));
    }
  }
  return columns;
}

// The columns' angles, frame by frame, each joint's continuous with its previous frame.
void dof_angles(const anatomy::DofModel& dofs, const std::vector<model::JointId>& moving,
                const std::vector<Eigen::Quaterniond>& rotations, std::size_t frames,
                const std::vector<Column>& columns, std::vector<double>& angles) {
  angles.assign(frames * columns.size(), 0.0);
  std::vector<std::vector<double>> previous(moving.size());
  for (std::size_t f = 0; f < frames; ++f) {
    std::vector<std::vector<double>> now(moving.size());
    for (std::size_t c = 0; c < columns.size(); ++c) {
      const std::size_t slot = columns[c].joint_slot;
      if (c > 0 && columns[c - 1].joint_slot == slot) continue;  // the joint's first column computes it
      const Eigen::Quaterniond& r = rotations[f * moving.size() + slot];
      now[slot] = joint_dof_angles(dofs, moving[slot], r, f > 0 ? &previous[slot] : nullptr);
    }
    for (std::size_t c = 0; c < columns.size(); ++c)
      angles[f * columns.size() + c] = now[columns[c].joint_slot][columns[c].dof_in_joint];
    previous = std::move(now);
  }
}

}  // namespace

SimulatedTrial simulate(const model::Skeleton& s, const anatomy::DofModel& dofs, const MotionSource& motion,
                        const SimulationOptions& o) {
  check_inputs(s, dofs, motion, o);
  const Arm arm(s, o.rhythm);
  const MarkerModel mk = marker_model(s, o, arm.isb.humerus);
  SimulatedTrial out = empty_trial(motion, o);
  // The joints the simulation moves; their rotations are kept per frame for the DOF columns.
  const std::vector<model::JointId> moving = arm.moving();
  const std::vector<Eigen::Quaterniond> rotations = simulate_frames(s, arm, mk, motion, o, moving, out);
  if (o.gaps > 0) add_gaps(o, motion, out.markers);
  const std::vector<Column> columns = dof_columns(s, dofs, moving, rotations, o.frames, out.truth.dof_labels);
  dof_angles(dofs, moving, rotations, o.frames, columns, out.truth.dof_angles);
  return out;
}

}  // namespace rameno::sim
