#include "rameno/sim/subject.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "random.hpp"
#include "rameno/model/geometry.hpp"

namespace rameno::sim {
namespace {

// Stream id of the subject's draws (random.hpp: independent of the noise and gap streams).
constexpr std::uint64_t kSubjectStream = 1;

std::string shortest(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// The subject's geometry being edited, indexed as in the base skeleton `s`.
struct Geometry : model::SkeletonGeometry {
  const model::Skeleton& s;

  explicit Geometry(const model::Skeleton& sk) : model::SkeletonGeometry(model::geometry_of(sk)), s(sk) {}

  void scale(double k) {
    for (auto& c : centers) c *= k;
    for (auto& p : site_positions) p *= k;
    for (auto& p : centers_of_mass) p *= k;
    for (auto& m : masses) m *= k * k * k;
  }

  // Points carried by joint j (its sites and segments' centres of mass).
  template <class F>
  void for_points_of(model::JointId j, F&& f) {
    for (std::size_t i = 0; i < site_positions.size(); ++i)
      if (s.sites()[i].joint == j) f(site_positions[i]);
    for (std::size_t i = 0; i < centers_of_mass.size(); ++i)
      if (s.segments()[i].joint == j) f(centers_of_mass[i]);
  }

  // Shift the subtree of joint `from` (its centre and everything it and its descendants carry).
  void shift_subtree(model::JointId from, const Eigen::Vector3d& d) {
    const auto end = s.subtree_end(from).value;
    for (auto j = from.value; j < end; ++j) {
      centers[static_cast<std::size_t>(j)] += d;
      for_points_of(model::JointId{j}, [&](Eigen::Vector3d& p) { p += d; });
    }
  }

  // Stretch the segment of `joint` towards `child` by `factor` along their axis.
  void stretch(model::JointId joint, model::JointId child, double factor) {
    const Eigen::Vector3d c = centers[static_cast<std::size_t>(joint.value)];
    const Eigen::Vector3d axis = centers[static_cast<std::size_t>(child.value)] - c;
    const double length = axis.norm();
    if (!(length > 0.0)) return;
    const Eigen::Vector3d u = axis / length;
    for_points_of(joint, [&](Eigen::Vector3d& p) { p += (factor - 1.0) * (p - c).dot(u) * u; });
    shift_subtree(child, (factor - 1.0) * length * u);
  }
};

}  // namespace

double skeleton_stature(const model::Skeleton& s) {
  const auto it = s.info().info.find("height");
  if (it != s.info().info.end()) {
    double h = 0.0;
    const char* b = it->second.data();
    const auto r = std::from_chars(b, b + it->second.size(), h);
    if (r.ec == std::errc() && r.ptr == b + it->second.size() && h > 0.0 && std::isfinite(h)) return h;
  }
  if (const auto tip = s.find_site("skull_tip")) return s.site(*tip).position.y();
  double top = -std::numeric_limits<double>::infinity();
  for (const auto& j : s.joints()) top = std::max(top, j.center.y());
  for (const auto& x : s.sites()) top = std::max(top, x.position.y());
  return top;
}

model::Skeleton make_subject(const model::Skeleton& base, const SubjectOptions& o, SubjectReport* report) {
  if (!(o.height_m > 0.0) || !std::isfinite(o.height_m))
    throw std::invalid_argument("make_subject: the height must be a positive number of metres");
  if (!(o.length_sd >= 0.0) || !(o.sc_sd_m >= 0.0) || !(o.ac_sd_m >= 0.0) || !(o.gh_sd_m >= 0.0) ||
      !(o.truncation_sd > 0.0))
    throw std::invalid_argument("make_subject: standard deviations must not be negative, the truncation must be positive");
  const double stature = skeleton_stature(base);
  if (!(stature > 0.0) || !std::isfinite(stature))
    throw std::invalid_argument("make_subject: the base model's stature is not positive");

  SubjectReport rep;
  rep.scale = o.height_m / stature;
  Geometry g(base);
  g.scale(rep.scale);

  detail::Random rng(detail::mix_seed(o.seed, kSubjectStream));
  for (int side = 0; side < 2; ++side) {
    const std::string p = side == 0 ? "r_" : "l_";
    // Draw everything first, in a fixed order, so the stream does not depend on the model's joints.
    auto factor = [&] { return 1.0 + rng.truncated_normal(o.length_sd, o.truncation_sd); };
    auto shift = [&](double sd) {
      Eigen::Vector3d v;
      for (int k = 0; k < 3; ++k) v[k] = rng.truncated_normal(sd, o.truncation_sd);
      return v;
    };
    const std::size_t si = static_cast<std::size_t>(side);
    rep.clavicle_factor[si] = factor();
    rep.upper_arm_factor[si] = factor();
    rep.forearm_factor[si] = factor();
    rep.sc_shift[si] = shift(o.sc_sd_m);
    rep.ac_shift[si] = shift(o.ac_sd_m);
    rep.gh_shift[si] = shift(o.gh_sd_m);
    if (!o.perturb) {
      rep.clavicle_factor[si] = rep.upper_arm_factor[si] = rep.forearm_factor[si] = 1.0;
      rep.sc_shift[si] = rep.ac_shift[si] = rep.gh_shift[si] = Eigen::Vector3d::Zero();
      continue;
    }
    const auto sc = base.find_joint(p + "sternoclavicular"), ac = base.find_joint(p + "acromioclavicular"),
               gh = base.find_joint(p + "shoulder"), el = base.find_joint(p + "elbow"), wr = base.find_joint(p + "wrist");
    auto child_of = [&](std::optional<model::JointId> parent, std::optional<model::JointId> child) {
      return parent && child && base.joint(*child).parent == parent;
    };
    if (child_of(sc, ac)) g.stretch(*sc, *ac, rep.clavicle_factor[si]);
    if (child_of(gh, el)) g.stretch(*gh, *el, rep.upper_arm_factor[si]);
    if (child_of(el, wr)) g.stretch(*el, *wr, rep.forearm_factor[si]);
    if (sc) g.centers[static_cast<std::size_t>(sc->value)] += rep.sc_shift[si];
    if (ac) g.centers[static_cast<std::size_t>(ac->value)] += rep.ac_shift[si];
    if (gh) {
      g.centers[static_cast<std::size_t>(gh->value)] += rep.gh_shift[si];
      if (const auto site = base.find_site(p + "glenohumeral_site"))
        g.site_positions[static_cast<std::size_t>(site->value)] += rep.gh_shift[si];
    }
  }

  model::HumanoidInfo info = base.info();
  info.name = "rameno_subject_" + std::to_string(o.seed);
  info.info["height"] = shortest(o.height_m);
  if (const auto w = info.info.find("weight"); w != info.info.end()) {
    double kg = 0.0;
    const char* b = w->second.data();
    const auto r = std::from_chars(b, b + w->second.size(), kg);
    if (r.ec == std::errc() && r.ptr == b + w->second.size() && kg > 0.0)
      w->second = shortest(kg * rep.scale * rep.scale * rep.scale);  // masses scale with the volume
  }
  info.info["description"] = "rameno simulate subject: seed " + std::to_string(o.seed) + ", height " + shortest(o.height_m) +
                             " m" + (o.perturb ? ", proportions and joint centres perturbed" : "") +
                             (base.info().info.count("description") ? "; base model: " + base.info().info.at("description") : "");
  info.translation *= rep.scale;
  if (report) *report = rep;
  return model::with_geometry(base, g, std::move(info));
}

}  // namespace rameno::sim
