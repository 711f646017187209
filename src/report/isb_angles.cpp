#include "rameno/report/isb_angles.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "rameno/anatomy/isb_frames.hpp"
#include "rameno/anatomy/rhythm.hpp"
#include "rameno/model/pose.hpp"

namespace rameno::report {

namespace {

// A Site's index, or the joint whose centre stands in for it (the first that exists); nullopt when neither.
struct Point {
  std::optional<model::SiteId> site;
  std::optional<model::JointId> joint;
};
std::optional<Point> point(const model::Skeleton& s, const char* site, const char* joint) {
  if (auto id = s.find_site(site)) return Point{id, std::nullopt};
  if (joint)
    if (auto j = s.find_joint(joint)) return Point{std::nullopt, j};
  return std::nullopt;
}
Eigen::Vector3d at(const Point& p, const model::KinematicsWorkspace& ws) {
  return p.site ? ws.site_position[static_cast<std::size_t>(p.site->value)]
                : ws.joint_position[static_cast<std::size_t>(p.joint->value)];
}

}  // namespace

std::optional<IsbAngleTable> isb_angle_table(const SolveRecord& r, std::string* why) {
  const model::Skeleton& s = r.skeleton;
  struct Need {
    const char* site;
    const char* joint;
  };
  const Need needs[] = {{"incisura_jugularis", nullptr}, {"processus_xiphoideus", nullptr}, {"c7_spinous", nullptr},
                        {"t8_spinous", nullptr}, {"r_sternoclavicular_site", "r_sternoclavicular"},
                        {"r_acromioclavicular_site", "r_acromioclavicular"}, {"r_angulus_acromialis", nullptr},
                        {"r_trigonum_spinae", nullptr}, {"r_angulus_inferior", nullptr},
                        {"r_glenohumeral_site", "r_shoulder"}, {"r_humerus_lateral_epicondyle", nullptr},
                        {"r_humerus_medial_epicondyle", nullptr}};
  std::vector<Point> p;
  for (const auto& n : needs) {
    auto q = point(s, n.site, n.joint);
    if (!q) {
      if (why) *why = std::string("the model has no Site ") + n.site;
      return std::nullopt;
    }
    p.push_back(*q);
  }
  IsbAngleTable t;
  t.columns = {"ht.plane_of_elevation", "ht.elevation", "ht.axial_rotation", "gh.plane_of_elevation", "gh.elevation",
               "gh.axial_rotation", "st.internal_rotation", "st.upward_rotation", "st.posterior_tilt", "sc.retraction",
               "sc.elevation", "sc.posterior_rotation", "ac.y", "ac.x", "ac.z"};
  const std::size_t nc = t.columns.size(), nf = r.solution.frames.size();
  t.values.assign(nf * nc, std::numeric_limits<double>::quiet_NaN());
  const model::Motion motion = motion_from_solve(r);
  model::Pose pose(s);
  model::KinematicsWorkspace ws(s);
  for (std::size_t f = 0; f < nf && f < motion.frame_count(); ++f) {
    if (!r.solution.frames[f].placed) continue;
    motion.pose(f, pose);
    model::forward_kinematics(s, pose, ws);
    try {
      const Eigen::Matrix3d thorax = anatomy::isb_thorax_frame(at(p[0], ws), at(p[1], ws), at(p[2], ws), at(p[3], ws));
      const Eigen::Matrix3d clavicle = anatomy::isb_clavicle_frame(at(p[4], ws), at(p[5], ws), thorax.col(1));
      const Eigen::Matrix3d scapula = anatomy::isb_scapula_frame(at(p[6], ws), at(p[7], ws), at(p[8], ws));
      const Eigen::Matrix3d humerus = anatomy::isb_humerus_frame(at(p[9], ws), at(p[10], ws), at(p[11], ws));
      const auto ht = anatomy::humerothoracic_angles(thorax.transpose() * humerus);
      const auto gh = anatomy::humerothoracic_angles(scapula.transpose() * humerus);
      const auto st = anatomy::scapula_angles(thorax.transpose() * scapula);
      const auto sc = anatomy::clavicle_angles(thorax.transpose() * clavicle);
      const auto ac = anatomy::scapula_angles(clavicle.transpose() * scapula);
      const double row[] = {ht.plane_of_elevation, ht.elevation, ht.axial_rotation, gh.plane_of_elevation, gh.elevation,
                            gh.axial_rotation, st.internal_rotation, st.upward_rotation, st.posterior_tilt,
                            sc.retraction, sc.elevation, sc.posterior_rotation,
                            ac.internal_rotation, -ac.upward_rotation, ac.posterior_tilt};
      std::copy(std::begin(row), std::end(row), t.values.begin() + static_cast<std::ptrdiff_t>(f * nc));
    } catch (const std::invalid_argument&) {
      // Degenerate landmarks in this posture (coincident points): its cells stay empty.
    }
  }
  return t;
}

std::string format_isb_angles_csv(const SolveRecord& r, const IsbAngleTable& t, int decimals) {
  constexpr double kDeg = 180.0 / std::numbers::pi;
  std::string out = "frame,time";
  for (const auto& c : t.columns) out += "," + c;
  out += "\n";
  const std::size_t nc = t.columns.size();
  for (std::size_t f = 0; f < r.solution.frames.size(); ++f) {
    out += fmt::format("{},{:.6f}", r.solution.frames[f].frame, r.solution.frames[f].time);
    for (std::size_t c = 0; c < nc; ++c) {
      const double v = t.values[f * nc + c];
      out += std::isfinite(v) ? fmt::format(",{:.{}f}", v * kDeg + 0.0, decimals) : std::string(",");
    }
    out += "\n";
  }
  return out;
}

}  // namespace rameno::report
