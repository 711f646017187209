#include "rameno/mocap/simulate.hpp"

#include <algorithm>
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

namespace rameno::mocap {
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

SimulatedTrial simulate(const model::Skeleton& s, const anatomy::DofModel& dofs, const MotionSource& motion,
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

  std::string why;
  const auto isb = anatomy::isb_shoulder_frames(s, &why);
  if (!isb) throw std::invalid_argument("simulate: " + why);
  const model::JointId thorax = isb->thorax, sc = isb->clavicle, ac = isb->scapula, gh = isb->humerus;
  const model::JointId elbow = child_joint(s, "r_elbow", gh), wrist = child_joint(s, "r_wrist", elbow);
  const Eigen::Matrix3d& t0 = isb->thorax_rest;
  const Eigen::Matrix3d& c0 = isb->clavicle_rest;
  const Eigen::Matrix3d& s0 = isb->scapula_rest;
  const Eigen::Matrix3d& h0 = isb->humerus_rest;
  const Eigen::Matrix3d h_rest = t0.transpose() * h0;  // humerus in thorax axes at rest

  // The subject's own rest girdle, from which the rhythm's changes are counted.
  anatomy::GirdleAngles rest;
  rest.clavicle = anatomy::clavicle_angles(t0.transpose() * c0);
  rest.scapula = anatomy::scapula_angles(t0.transpose() * s0);
  const anatomy::HumerothoracicAngles rest_dir = anatomy::humerus_direction_angles(h_rest.col(1));
  const anatomy::ShoulderRhythm rhythm(o.rhythm, rest, rest_dir.plane_of_elevation, rest_dir.elevation);

  // Distal axes from the landmarks (model space at rest; right arm): elbow flexion about EM -> EL
  // (the forearm comes forward), pronation about wrist -> elbow (the palm turns backwards), wrist
  // flexion about the ulnar -> radial styloid line (the fingers go towards the palm), ulnar
  // deviation about flexion axis x distal direction.
  const Eigen::Vector3d el = site_of(s, "r_humerus_lateral_epicondyle", "r_elbow_lat");
  const Eigen::Vector3d em = site_of(s, "r_humerus_medial_epicondyle", "r_elbow_med");
  const Eigen::Vector3d rs = site_of(s, "r_radial_styloid", "r_wrist_rad");
  const Eigen::Vector3d us = site_of(s, "r_ulnar_styloid", "r_wrist_uln");
  const Eigen::Vector3d flex_axis = unit(el - em, "the epicondyle axis");
  const Eigen::Vector3d pro_axis = unit(s.joint(elbow).center - s.joint(wrist).center, "the forearm");
  const Eigen::Vector3d wflex_axis = unit(rs - us, "the styloid axis");
  const Eigen::Vector3d dev_axis = unit(wflex_axis.cross(-pro_axis), "the wrist deviation axis");

  // The spine carries the trunk's motion, spread evenly over its vertebrae up to the thorax.
  std::vector<model::JointId> spine;
  for (model::JointId j = thorax;; j = *s.joint(j).parent) {
    if (anatomy::is_vertebra(s.joint(j).name)) spine.push_back(j);
    if (!s.joint(j).parent) break;
  }

  // Markers and the scapular / humeral joints they sit on.
  std::vector<model::SiteId> marker_sites;
  for (const auto& m : o.markers) {
    const auto id = s.find_site(m);
    if (!id) throw std::invalid_argument("simulate: the subject has no Site " + m + " for the marker of that name");
    marker_sites.push_back(*id);
  }
  std::vector<double> twist_lag(o.markers.size(), 0.0);
  std::vector<bool> acromion(o.markers.size(), false);
  for (std::size_t m = 0; m < o.markers.size(); ++m) {
    if (o.markers[m] == "r_deltoid") twist_lag[m] = o.artefact.scale * o.artefact.deltoid_twist_lag;
    if (o.markers[m] == "r_elbow_lat" || o.markers[m] == "r_elbow_med")
      twist_lag[m] = o.artefact.scale * o.artefact.epicondyle_twist_lag;
    acromion[m] = o.markers[m] == "r_acromion";
    if (twist_lag[m] != 0.0 && s.site(marker_sites[m]).joint != gh)
      throw std::invalid_argument("simulate: the Site " + o.markers[m] + " is not carried by r_shoulder");
  }
  // Medial and backwards along the scapula's spine, in its ISB frame (X forward, Z lateral).
  const Eigen::Vector3d slide_dir = Eigen::Vector3d(-0.5, 0.0, -std::sqrt(0.75));
  const model::SiteId ts = s.site_id("r_trigonum_spinae"), ai = s.site_id("r_angulus_inferior"),
                      aa = s.site_id("r_angulus_acromialis");

  SimulatedTrial out;
  MarkerTrial& trial = out.markers;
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

  // The joints the simulation moves; their rotations are kept per frame for the DOF columns.
  std::vector<model::JointId> moving = spine;
  for (auto j : {sc, ac, gh, elbow, wrist}) moving.push_back(j);
  std::sort(moving.begin(), moving.end());
  std::vector<Eigen::Quaterniond> rotations(o.frames * moving.size());

  detail::Random noise(detail::mix_seed(o.seed, kNoiseStream ^ detail::name_hash(motion.name)));
  detail::Random sway_rng(detail::mix_seed(o.seed, kSwayStream));
  double sway_phase[3];
  for (double& p : sway_phase) p = sway_rng.uniform(0.0, math::kTwoPi);

  model::Pose pose(s);
  pose.root_translation = o.position;
  pose.root_rotation = Eigen::Quaterniond(Eigen::AngleAxisd(o.heading_rad, Eigen::Vector3d::UnitY()));
  model::KinematicsWorkspace ws(s);

  for (std::size_t f = 0; f < o.frames; ++f) {
    const double t = static_cast<double>(f) / o.rate_hz;
    const ArmPosture a = motion.at(f, o.frames, o.rate_hz);
    for (auto& r : pose.joint_rotations) r = Eigen::Quaterniond::Identity();

    // Trunk: the motion's own angles plus the sway (slow, incommensurate frequencies).
    double flex = a.trunk_flexion, lateral = a.trunk_lateral_bending, axial = a.trunk_axial_rotation;
    if (o.sway_rad > 0.0) {
      flex += o.sway_rad * std::sin(math::kTwoPi * 0.23 * t + sway_phase[0]);
      lateral += 0.6 * o.sway_rad * std::sin(math::kTwoPi * 0.17 * t + sway_phase[1]);
      axial += 0.4 * o.sway_rad * std::sin(math::kTwoPi * 0.11 * t + sway_phase[2]);
    }
    if (!spine.empty()) {
      const double n = static_cast<double>(spine.size());
      // Model axes: forward flexion about +X (the humanoid's left), bending to the right about +Z,
      // turning to the left about +Y.
      const Eigen::Quaterniond v = Eigen::AngleAxisd(axial / n, Eigen::Vector3d::UnitY()) *
                                   Eigen::AngleAxisd(lateral / n, Eigen::Vector3d::UnitZ()) *
                                   Eigen::AngleAxisd(flex / n, Eigen::Vector3d::UnitX());
      for (auto j : spine) pose.joint_rotations[static_cast<std::size_t>(j.value)] = v;
    }
    model::forward_kinematics(s, pose, ws);
    const Eigen::Matrix3d w_thorax = ws.joint_rotation[static_cast<std::size_t>(thorax.value)];

    // Humerus relative to the thorax (ISB thorax axes), then the rhythm from its true elevation.
    const Eigen::Matrix3d swing_twist =
        anatomy::humerothoracic_rotation({a.plane_of_elevation, a.elevation, a.twist - a.plane_of_elevation});
    const Eigen::Matrix3d h_rel = swing_twist * h_rest;
    const anatomy::HumerothoracicAngles dir = anatomy::humerus_direction_angles(h_rel.col(1));
    const anatomy::GirdleAngles girdle = rhythm(dir.plane_of_elevation, dir.elevation);
    const Eigen::Matrix3d c_rel = anatomy::clavicle_rotation(girdle.clavicle);
    const Eigen::Matrix3d s_rel = anatomy::scapula_rotation(girdle.scapula);

    // Segment orientations in the world, then joint rotations in each parent's frame.
    const Eigen::Matrix3d w_clav = w_thorax * t0 * c_rel * c0.transpose();
    const Eigen::Matrix3d w_scap = w_thorax * t0 * s_rel * s0.transpose();
    const Eigen::Matrix3d w_hum = w_thorax * t0 * h_rel * h0.transpose();
    const Eigen::Quaterniond r_sc = quat(w_thorax.transpose() * w_clav);
    const Eigen::Quaterniond r_ac = quat(w_clav.transpose() * w_scap);
    const Eigen::Quaterniond r_gh = quat(w_scap.transpose() * w_hum);
    pose.joint_rotations[static_cast<std::size_t>(sc.value)] = r_sc;
    pose.joint_rotations[static_cast<std::size_t>(ac.value)] = r_ac;
    pose.joint_rotations[static_cast<std::size_t>(gh.value)] = r_gh;
    pose.joint_rotations[static_cast<std::size_t>(elbow.value)] =
        (Eigen::AngleAxisd(a.elbow_flexion, flex_axis) * Eigen::AngleAxisd(a.pronation, pro_axis)).normalized();
    pose.joint_rotations[static_cast<std::size_t>(wrist.value)] =
        (Eigen::AngleAxisd(a.wrist_flexion, wflex_axis) * Eigen::AngleAxisd(a.wrist_deviation, dev_axis)).normalized();
    model::forward_kinematics(s, pose, ws);

    // Markers: Sites, then soft-tissue artefact, then noise.
    const Eigen::Vector3d gh_w = ws.joint_position[static_cast<std::size_t>(gh.value)];
    const Eigen::Vector3d hum_axis = unit(gh_w - ws.joint_position[static_cast<std::size_t>(elbow.value)], "the humerus");
    const double slide = o.artefact.scale * o.artefact.acromion_slide_m *
                         smoothstep((dir.elevation - math::deg_to_rad(60.0)) / math::deg_to_rad(90.0));
    for (std::size_t m = 0; m < o.markers.size(); ++m) {
      Eigen::Vector3d p = ws.site_position[static_cast<std::size_t>(marker_sites[m].value)];
      if (twist_lag[m] != 0.0) p = gh_w + Eigen::AngleAxisd(-twist_lag[m] * a.twist, hum_axis) * (p - gh_w);
      if (acromion[m]) p += slide * (w_scap * s0 * slide_dir);
      if (o.noise_sd_m > 0.0)
        for (int k = 0; k < 3; ++k) p[k] += o.noise_sd_m * noise.normal();
      trial.at(f, m) = p;
    }

    // Truth.
    TruthFrame& tf = truth.frames[f];
    tf.root_translation = pose.root_translation;
    tf.root_rotation = pose.root_rotation;
    // Principal ISB angles: near the thorax's axis plane and axial rotation trade off (their sum
    // is what is defined), so no unwrapping could make both continuous there.
    tf.humerothoracic = anatomy::humerothoracic_angles(h_rel);
    tf.humerothoracic_rotation = quat(h_rel);
    tf.girdle = girdle;
    tf.joint_rotations = {r_sc, r_ac, r_gh};
    tf.points[static_cast<std::size_t>(TruthPoint::trigonum_spinae)] = ws.site_position[static_cast<std::size_t>(ts.value)];
    tf.points[static_cast<std::size_t>(TruthPoint::angulus_inferior)] = ws.site_position[static_cast<std::size_t>(ai.value)];
    tf.points[static_cast<std::size_t>(TruthPoint::angulus_acromialis)] = ws.site_position[static_cast<std::size_t>(aa.value)];
    tf.points[static_cast<std::size_t>(TruthPoint::glenohumeral)] = gh_w;
    tf.points[static_cast<std::size_t>(TruthPoint::acromioclavicular)] = ws.joint_position[static_cast<std::size_t>(ac.value)];
    tf.points[static_cast<std::size_t>(TruthPoint::sternoclavicular)] = ws.joint_position[static_cast<std::size_t>(sc.value)];
    for (std::size_t k = 0; k < moving.size(); ++k)
      rotations[f * moving.size() + k] = pose.joint_rotations[static_cast<std::size_t>(moving[k].value)];
  }

  // Gaps, from their own stream.
  if (o.gaps > 0) {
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
      for (std::size_t f = start; f < std::min(o.frames, start + length); ++f) trial.at(f, m) = MarkerTrial::gap();
    }
  }

  // DOF columns: the moving joints whose rotation ever leaves the identity, proximal first, each
  // joint's DOFs in x, y, z order (as angles.csv).
  std::vector<model::JointId> columns_of;
  for (std::size_t k = 0; k < moving.size(); ++k) {
    bool moves = false;
    for (std::size_t f = 0; f < o.frames && !moves; ++f)
      moves = math::rotation_angle(rotations[f * moving.size() + k]) > 1e-12;
    if (moves && dofs.joint(moving[k]).count > 0) columns_of.push_back(moving[k]);
  }
  struct Column {
    std::size_t joint_slot;   // index into `moving`
    std::size_t dof_in_joint; // DofModel order within the joint
  };
  std::vector<Column> columns;
  for (auto j : columns_of) {
    const auto& jd = dofs.joint(j);
    std::vector<std::size_t> order(static_cast<std::size_t>(jd.count));
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
      return dofs.dof(anatomy::DofIndex{jd.first + static_cast<std::int32_t>(x)}).name <
             dofs.dof(anatomy::DofIndex{jd.first + static_cast<std::int32_t>(y)}).name;
    });
    const std::size_t slot = static_cast<std::size_t>(std::find(moving.begin(), moving.end(), j) - moving.begin());
    for (auto k : order) {
      columns.push_back({slot, k});
      truth.dof_labels.push_back(dofs.label(s, anatomy::DofIndex{jd.first + static_cast<std::int32_t>(k)}));
    }
  }
  truth.dof_angles.assign(o.frames * columns.size(), 0.0);
  std::vector<std::vector<double>> previous(moving.size());
  for (std::size_t f = 0; f < o.frames; ++f) {
    std::vector<std::vector<double>> now(moving.size());
    for (auto j : columns_of) {
      const std::size_t slot = static_cast<std::size_t>(std::find(moving.begin(), moving.end(), j) - moving.begin());
      now[slot] = joint_dof_angles(dofs, j, rotations[f * moving.size() + slot], f > 0 ? &previous[slot] : nullptr);
    }
    for (std::size_t c = 0; c < columns.size(); ++c)
      truth.dof_angles[f * columns.size() + c] = now[columns[c].joint_slot][columns[c].dof_in_joint];
    previous = std::move(now);
  }
  return out;
}

}  // namespace rameno::mocap
