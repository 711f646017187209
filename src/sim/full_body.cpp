#include "rameno/sim/full_body.hpp"

#include <cmath>
#include <optional>
#include <stdexcept>

#include "random.hpp"
#include "rameno/model/pose.hpp"

namespace rameno::sim {

const std::vector<std::pair<std::string, std::string>>& cmu_joint_map() {
  static const std::vector<std::pair<std::string, std::string>> map = {
      {"HumanoidRoot", "root"},         {"vl5", "lowerback"},           {"vt12", "upperback"},
      {"vt6", "thorax"},                {"vc7", "lowerneck"},           {"vc4", "upperneck"},
      {"skullbase", "head"},            {"l_sternoclavicular", "lclavicle"}, {"l_shoulder", "lhumerus"},
      {"l_elbow", "lradius"},           {"l_wrist", "lwrist"},          {"r_sternoclavicular", "rclavicle"},
      {"r_shoulder", "rhumerus"},       {"r_elbow", "rradius"},         {"r_wrist", "rwrist"},
      {"l_hip", "lfemur"},              {"l_knee", "ltibia"},           {"l_ankle", "lfoot"},
      {"r_hip", "rfemur"},              {"r_knee", "rtibia"},           {"r_ankle", "rfoot"},
  };
  return map;
}

const std::vector<std::pair<std::string, std::string>>& plug_in_gait_full_body_sites() {
  static const std::vector<std::pair<std::string, std::string>> sites = {
      {"LFHD", "l_front_head"}, {"RFHD", "r_front_head"}, {"LBHD", "l_back_head"}, {"RBHD", "r_back_head"},
      {"C7", "c7_spinous"}, {"T10", "t10_spinous"}, {"CLAV", "incisura_jugularis"}, {"STRN", "processus_xiphoideus"},
      {"RBAK", "r_back_marker"},
      {"LSHO", "l_acromioclavicular_site"}, {"LUPA", "l_upper_arm_marker"}, {"LELB", "l_humerus_lateral_epicondyle"},
      {"LFRM", "l_forearm_marker"}, {"LWRA", "l_radial_styloid"}, {"LWRB", "l_ulnar_styloid"}, {"LFIN", "l_hand"},
      {"RSHO", "r_acromioclavicular_site"}, {"RUPA", "r_upper_arm_marker"}, {"RELB", "r_humerus_lateral_epicondyle"},
      {"RFRM", "r_forearm_marker"}, {"RWRA", "r_radial_styloid"}, {"RWRB", "r_ulnar_styloid"}, {"RFIN", "r_hand"},
      {"LASI", "l_pelvis"}, {"RASI", "r_pelvis"}, {"LPSI", "l_psis"}, {"RPSI", "r_psis"},
      {"LTHI", "l_thigh_marker"}, {"LKNE", "l_femur_lateral_epicondyle"}, {"LTIB", "l_tibia_marker"},
      {"LANK", "l_lateral_malleolus"}, {"LHEE", "l_calcaneus"}, {"LTOE", "l_second_metatarsal_head"},
      {"RTHI", "r_thigh_marker"}, {"RKNE", "r_femur_lateral_epicondyle"}, {"RTIB", "r_tibia_marker"},
      {"RANK", "r_lateral_malleolus"}, {"RHEE", "r_calcaneus"}, {"RTOE", "r_second_metatarsal_head"},
  };
  return sites;
}

namespace {

model::JointId need_joint(const model::Skeleton& s, const std::string& name, const char* what) {
  const auto j = s.find_joint(name);
  if (!j) throw std::invalid_argument(std::string(what) + ": the skeleton has no joint " + name);
  return *j;
}

Eigen::Vector3d need_site(const model::Skeleton& s, const std::string& name) {
  const auto id = s.find_site(name);
  if (!id) throw std::invalid_argument("with_full_body_sites: the humanoid has no Site " + name);
  return s.site(*id).position;
}

}  // namespace

model::Skeleton with_full_body_sites(const model::Skeleton& humanoid) {
  const model::Skeleton& h = humanoid;
  auto centre = [&](const std::string& j) { return h.joint(need_joint(h, j, "with_full_body_sites")).center; };
  struct NewSite {
    std::string name, joint;
    Eigen::Vector3d position;
  };
  std::vector<NewSite> add;
  // Model space at rest: +Y up, +Z forward, +X the subject's left; `side` is +1 left, −1 right.
  const Eigen::Vector3d head = centre("skullbase");
  add.push_back({"t10_spinous", "vt10", centre("vt10") + Eigen::Vector3d(0, 0, -0.07)});
  {
    const Eigen::Vector3d a = need_site(h, "r_trigonum_spinae"), b = need_site(h, "r_angulus_inferior");
    add.push_back({"r_back_marker", "r_acromioclavicular", 0.5 * (a + b) + Eigen::Vector3d(0, 0, -0.01)});
  }
  for (const char* p : {"l", "r"}) {
    const std::string s = p;
    const double side = s == "l" ? 1.0 : -1.0;
    add.push_back({s + "_front_head", "skullbase", head + Eigen::Vector3d(side * 0.055, 0.09, 0.09)});
    add.push_back({s + "_back_head", "skullbase", head + Eigen::Vector3d(side * 0.055, 0.08, -0.07)});
    const Eigen::Vector3d sh = centre(s + "_shoulder"), el = centre(s + "_elbow"), wr = centre(s + "_wrist");
    add.push_back({s + "_upper_arm_marker", s + "_shoulder", 0.5 * (sh + el) + Eigen::Vector3d(side * 0.05, 0, 0)});
    add.push_back({s + "_forearm_marker", s + "_elbow", 0.5 * (el + wr) + Eigen::Vector3d(0, 0, -0.035)});
    add.push_back({s + "_psis", "sacroiliac", need_site(h, "sacrum_cra") + Eigen::Vector3d(side * 0.045, -0.02, 0.01)});
    const Eigen::Vector3d hip = centre(s + "_hip"), knee = centre(s + "_knee"), ankle = centre(s + "_ankle");
    const Eigen::Vector3d toe = centre(s + "_metatarsal");
    add.push_back({s + "_thigh_marker", s + "_hip", 0.5 * (hip + knee) + Eigen::Vector3d(side * 0.08, 0, 0)});
    add.push_back({s + "_femur_lateral_epicondyle", s + "_hip", knee + Eigen::Vector3d(side * 0.05, 0, 0)});
    add.push_back({s + "_tibia_marker", s + "_knee", 0.5 * (knee + ankle) + Eigen::Vector3d(side * 0.05, 0, 0)});
    add.push_back({s + "_lateral_malleolus", s + "_knee", ankle + Eigen::Vector3d(side * 0.035, 0, 0)});
    add.push_back({s + "_calcaneus", s + "_ankle", ankle + Eigen::Vector3d(0, -0.03, -0.06)});
    add.push_back({s + "_second_metatarsal_head", s + "_ankle", toe + Eigen::Vector3d(side * -0.01, 0.02, 0)});
  }

  model::SkeletonBuilder b;
  b.info(h.info());
  for (const model::Joint& j : h.joints()) {
    model::Joint copy = j;
    copy.children.clear();  // the builder links them again
    b.add_joint(copy, j.parent ? std::optional<std::string_view>(h.joint(*j.parent).name) : std::nullopt);
  }
  for (const model::Segment& seg : h.segments()) b.add_segment(seg, h.joint(seg.joint).name);
  for (const model::Site& site : h.sites()) {
    b.add_site(site, h.joint(site.joint).name);
  }
  for (const NewSite& n : add) {
    if (h.find_site(n.name)) continue;  // the humanoid has it already (a calibrated subject)
    model::Site site;
    site.name = n.name;
    site.position = n.position;
    b.add_site(site, n.joint);
  }
  return std::move(b).build();
}

FullBodyTrial simulate_full_body(const model::Skeleton& humanoid, const model::Skeleton& source,
                                 const model::Motion& source_motion, const FullBodyOptions& options) {
  const model::Skeleton& h = humanoid;
  const std::size_t frames = source_motion.frame_count();
  if (frames < 2) throw std::invalid_argument("simulate_full_body: the motion needs at least two frames");
  if (!(options.noise_sd_m >= 0.0) || !std::isfinite(options.noise_sd_m))
    throw std::invalid_argument("simulate_full_body: the noise must be finite and not negative");
  if (source_motion.joint_count != source.joint_count())
    throw std::invalid_argument("simulate_full_body: the motion is not the source skeleton's");

  // Humanoid joint -> source joint (−1: none).
  std::vector<std::int32_t> source_of(h.joint_count(), -1);
  for (const auto& [hj, sj] : options.joint_map)
    source_of[static_cast<std::size_t>(need_joint(h, hj, "simulate_full_body").value)] =
        need_joint(source, sj, "simulate_full_body").value;
  if (source_of[0] != source.root().value)
    throw std::invalid_argument("simulate_full_body: the map must pair the humanoid's root with the source's");

  const auto& marker_sites = plug_in_gait_full_body_sites();
  std::vector<model::SiteId> sites;
  for (const auto& [marker, site] : marker_sites) {
    const auto id = h.find_site(site);
    if (!id) throw std::invalid_argument("simulate_full_body: the humanoid has no Site " + site + " (with_full_body_sites adds it)");
    sites.push_back(*id);
  }

  // Leg lengths (hip to knee to ankle, left side) give the scale of the root's displacement.
  auto leg = [&](const model::Skeleton& s, auto&& name_of) {
    const Eigen::Vector3d a = s.joint(need_joint(s, name_of("l_hip"), "simulate_full_body")).center;
    const Eigen::Vector3d b = s.joint(need_joint(s, name_of("l_knee"), "simulate_full_body")).center;
    const Eigen::Vector3d c = s.joint(need_joint(s, name_of("l_ankle"), "simulate_full_body")).center;
    return (b - a).norm() + (c - b).norm();
  };
  auto mapped = [&](const std::string& n) {
    for (const auto& [hj, sj] : options.joint_map)
      if (hj == n) return sj;
    throw std::invalid_argument("simulate_full_body: the map lacks " + n);
  };
  const double source_leg = leg(source, mapped);
  if (!(source_leg > 0.0)) throw std::invalid_argument("simulate_full_body: the source's legs have no length");
  const double scale = leg(h, [](const std::string& n) { return n; }) / source_leg;

  FullBodyTrial out;
  mocap::MarkerTrial& mt = out.markers;
  mt.format = "synthetic";
  mt.source_units = "m";
  for (const auto& [marker, site] : marker_sites) mt.marker_names.push_back(marker);
  const double duration = source_motion.times.back() - source_motion.times.front();
  mt.rate_hz = duration > 0.0 ? static_cast<double>(frames - 1) / duration : 0.0;
  mt.positions.reserve(frames * sites.size());
  out.truth = model::Motion(frames, h.joint_count());

  const std::size_t ns = source.joint_count();
  std::vector<Eigen::Quaterniond> source_world(ns), human_world(h.joint_count());
  model::Pose pose(h);
  model::KinematicsWorkspace fk(h);
  detail::Random noise(detail::mix_seed(options.seed, detail::name_hash("full-body")));
  const Eigen::Vector3d h0 = h.joint(h.root()).center, s0 = source.joint(source.root()).center;
  const Eigen::Vector3d p_start = source_motion.root_translation[0] + source_motion.root_rotation[0] * s0;
  for (std::size_t f = 0; f < frames; ++f) {
    // Source orientations relative to its root's placement (pre-order: parents first).
    for (std::size_t j = 0; j < ns; ++j) {
      const auto& sj = source.joints()[j];
      const Eigen::Quaterniond& r = source_motion.rotation(f, model::JointId{static_cast<std::int32_t>(j)});
      source_world[j] = sj.parent ? source_world[static_cast<std::size_t>(sj.parent->value)] * r : r;
    }
    for (std::size_t j = 0; j < h.joint_count(); ++j) {
      const auto& hj = h.joints()[j];
      const Eigen::Quaterniond parent = hj.parent ? human_world[static_cast<std::size_t>(hj.parent->value)]
                                                  : Eigen::Quaterniond::Identity();
      human_world[j] = source_of[j] >= 0 ? source_world[static_cast<std::size_t>(source_of[j])] : parent;
      pose.joint_rotations[j] = (parent.conjugate() * human_world[j]).normalized();
    }
    const Eigen::Vector3d p = source_motion.root_translation[f] + source_motion.root_rotation[f] * s0;
    pose.root_rotation = source_motion.root_rotation[f];
    pose.root_translation = h0 + scale * (p - p_start) - pose.root_rotation * h0;
    model::forward_kinematics(h, pose, fk);
    for (const model::SiteId s : sites) {
      Eigen::Vector3d x = fk.site_position[static_cast<std::size_t>(s.value)];
      for (int k = 0; k < 3; ++k) x[k] += options.noise_sd_m * noise.normal();
      mt.positions.push_back(x);
    }
    mt.frame_numbers.push_back(static_cast<std::int64_t>(f) + 1);
    mt.times.push_back(source_motion.times[f] - source_motion.times.front());
    out.truth.root_rotation[f] = pose.root_rotation;
    out.truth.root_translation[f] = pose.root_translation;
    for (std::size_t j = 0; j < h.joint_count(); ++j)
      out.truth.joint_rotations[f * h.joint_count() + j] = pose.joint_rotations[j];
    out.truth.times[f] = mt.times.back();
  }
  return out;
}

}  // namespace rameno::sim
