#include "rameno/eval/validation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <unordered_map>

#include "rameno/anatomy/isb_frames.hpp"
#include "rameno/ik/motion.hpp"
#include "rameno/mocap/placement.hpp"
#include "rameno/model/pose.hpp"

namespace rameno::eval {

ValidationStats validation_stats(std::vector<double> v) {
  std::erase_if(v, [](double x) { return !std::isfinite(x); });
  ValidationStats s;
  s.frames = v.size();
  if (v.empty()) return s;
  double sq = 0.0, sum = 0.0;
  for (const double x : v) {
    sq += x * x;
    sum += x;
    s.max = std::max(s.max, std::abs(x));
  }
  s.rms = std::sqrt(sq / static_cast<double>(v.size()));
  s.mean = sum / static_cast<double>(v.size());
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  s.median = *mid;
  if (v.size() % 2 == 0) s.median = (s.median + *std::max_element(v.begin(), mid)) / 2.0;
  return s;
}

namespace {

constexpr double kBin = std::numbers::pi / 6.0;  // 30°

// The held-out marker bound to `site`, as an index into plan.markers.
std::optional<std::size_t> held_out_at(const ik::SolveProblem& p, const std::vector<std::size_t>& excluded,
                                       const char* site) {
  const auto id = p.skeleton.find_site(site);
  if (!id) return std::nullopt;
  for (const std::size_t b : excluded)
    if (p.plan.markers[b].site == *id) return b;
  return std::nullopt;
}

// The rigid floor of each group of three or more held-out markers whose Sites one joint carries:
// the Sites at the zero pose (a segment's Sites keep their geometry in any pose) registered to the
// group's measured markers in every solved frame; each marker's distance from its registered Site.
// Returns, per held-out marker, its floor in every solved frame (NaN where there is none).
std::vector<std::vector<double>> rigid_floors(const ik::SolveProblem& p, const ik::TrialSolution& sol,
                                              const std::vector<std::size_t>& excluded,
                                              const std::unordered_map<std::int64_t, std::size_t>& row, ValidationReport& r) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::vector<double>> per_frame(excluded.size(), std::vector<double>(sol.frames.size(), kNaN));
  const model::Skeleton& skel = p.skeleton;
  model::Pose rest(skel);
  model::KinematicsWorkspace ws(skel);
  model::forward_kinematics(skel, rest, ws);
  std::vector<std::int32_t> joint(excluded.size());
  for (std::size_t k = 0; k < excluded.size(); ++k) joint[k] = skel.site(p.plan.markers[excluded[k]].site).joint.value;
  std::vector<bool> done(excluded.size(), false);
  for (std::size_t k = 0; k < excluded.size(); ++k) {
    if (done[k]) continue;
    std::vector<std::size_t> group;  // indices into excluded (and r.held_out)
    for (std::size_t l = k; l < excluded.size(); ++l)
      if (joint[l] == joint[k]) group.push_back(l);
    for (const std::size_t g : group) done[g] = true;
    if (group.size() < 3) continue;
    std::vector<Eigen::Vector3d> model_points, measured(group.size());
    for (const std::size_t g : group)
      model_points.push_back(ws.site_position[static_cast<std::size_t>(p.plan.markers[excluded[g]].site.value)]);
    for (std::size_t f = 0; f < sol.frames.size(); ++f) {
      const auto& fr = sol.frames[f];
      const auto it = row.find(fr.frame);
      if (!fr.placed || it == row.end()) continue;  // the frames the held-out errors count
      for (std::size_t g = 0; g < group.size(); ++g) {
        const std::size_t m = p.plan.markers[excluded[group[g]]].marker;
        measured[g] = p.trial.is_gap(it->second, m) ? Eigen::Vector3d::Constant(kNaN) : p.trial.at(it->second, m);
      }
      const auto fit = mocap::register_rigid(model_points, measured);
      if (!fit) continue;  // fewer than three measured, or on a line
      for (std::size_t g = 0; g < group.size(); ++g)
        if (measured[g].allFinite()) per_frame[group[g]][f] = (fit->transform.apply(model_points[g]) - measured[g]).norm();
    }
    for (const std::size_t g : group)
      if (ValidationStats st = validation_stats(per_frame[g]); st.frames > 0) r.held_out[g].rigid_floor_m = st;
  }
  return per_frame;
}

}  // namespace

ValidationReport validate_held_out(const ik::SolveProblem& p, const ik::TrialSolution& sol) {
  const std::vector<std::size_t> excluded = p.excluded();
  if (excluded.empty()) throw std::invalid_argument("validate_held_out: no marker was held out of the solve");
  ValidationReport r;
  const std::size_t nf = sol.frames.size(), nb = sol.marker_count;
  auto error_at = [&](std::size_t f, std::size_t b) {
    return sol.frames[f].placed ? sol.marker_error_m[f * nb + b] : std::numeric_limits<double>::quiet_NaN();
  };
  for (const std::size_t b : excluded) {
    HeldOutMarker h;
    h.name = p.trial.marker_names[p.plan.markers[b].marker];
    h.site = p.skeleton.site(p.plan.markers[b].site).name;
    std::vector<double> e(nf);
    for (std::size_t f = 0; f < nf; ++f) e[f] = error_at(f, b);
    h.error_m = validation_stats(std::move(e));
    r.held_out.push_back(std::move(h));
  }

  std::unordered_map<std::int64_t, std::size_t> row;
  for (std::size_t i = 0; i < p.trial.frame_numbers.size(); ++i) row.emplace(p.trial.frame_numbers[i], i);
  const std::vector<std::vector<double>> floor = rigid_floors(p, sol, excluded, row, r);

  // The solved thorax, humerus and scapula per frame; the measured scapula from its markers.
  std::string why;
  const auto isb = anatomy::isb_shoulder_frames(p.skeleton, &why);
  std::vector<double> elevation(nf, std::numeric_limits<double>::quiet_NaN());
  std::vector<double> plane(nf, std::numeric_limits<double>::quiet_NaN());
  const auto aa = held_out_at(p, excluded, "r_angulus_acromialis"), ts = held_out_at(p, excluded, "r_trigonum_spinae"),
             ai = held_out_at(p, excluded, "r_angulus_inferior");
  if (!isb) {
    r.no_elevation = why;
  } else {
    const model::Skeleton& skel = p.skeleton;
    const model::Motion motion = ik::motion_from_solution(skel, p.dofs(), sol);
    const model::SiteId s_aa = skel.site_id("r_angulus_acromialis"), s_ts = skel.site_id("r_trigonum_spinae"),
                        s_ai = skel.site_id("r_angulus_inferior");
    if (aa && ts && ai) {
      r.scapula.emplace();
      r.scapula->aa = p.trial.marker_names[p.plan.markers[*aa].marker];
      r.scapula->ts = p.trial.marker_names[p.plan.markers[*ts].marker];
      r.scapula->ai = p.trial.marker_names[p.plan.markers[*ai].marker];
    }
    model::Pose pose(skel);
    model::KinematicsWorkspace ws(skel);
    for (std::size_t f = 0; f < nf && f < motion.frame_count(); ++f) {
      if (!sol.frames[f].placed) continue;
      motion.pose(f, pose);
      model::forward_kinematics(skel, pose, ws);
      const Eigen::Matrix3d thorax = ws.joint_rotation[isb->thorax.value] * isb->thorax_rest;
      const Eigen::Matrix3d humerus = ws.joint_rotation[isb->humerus.value] * isb->humerus_rest;
      const anatomy::HumerothoracicAngles ht = anatomy::humerothoracic_angles(thorax.transpose() * humerus);
      elevation[f] = ht.elevation;
      plane[f] = ht.plane_of_elevation;
      if (!r.scapula) continue;
      const auto it = row.find(sol.frames[f].frame);
      if (it == row.end()) continue;
      const std::size_t i = it->second;
      const std::size_t m_aa = p.plan.markers[*aa].marker, m_ts = p.plan.markers[*ts].marker,
                        m_ai = p.plan.markers[*ai].marker;
      if (p.trial.is_gap(i, m_aa) || p.trial.is_gap(i, m_ts) || p.trial.is_gap(i, m_ai)) continue;
      try {
        const Eigen::Matrix3d measured = anatomy::isb_scapula_frame(p.trial.at(i, m_aa), p.trial.at(i, m_ts), p.trial.at(i, m_ai));
        const Eigen::Matrix3d solved =
            anatomy::isb_scapula_frame(ws.site_position[s_aa.value], ws.site_position[s_ts.value], ws.site_position[s_ai.value]);
        r.scapula->frames.push_back({sol.frames[f].frame, elevation[f], plane[f], anatomy::scapula_angles(thorax.transpose() * measured),
                                     anatomy::scapula_angles(thorax.transpose() * solved)});
      } catch (const std::invalid_argument&) {
        // Three measured points on a line (a marker swapped onto another): no scapula this frame.
      }
    }
    if (r.scapula) {
      std::vector<double> ir, ur, pt;
      for (const auto& s : r.scapula->frames) {
        ir.push_back(s.solved.internal_rotation - s.measured.internal_rotation);
        ur.push_back(s.solved.upward_rotation - s.measured.upward_rotation);
        pt.push_back(s.solved.posterior_tilt - s.measured.posterior_tilt);
      }
      r.scapula->internal_rotation = validation_stats(ir);
      r.scapula->upward_rotation = validation_stats(ur);
      r.scapula->posterior_tilt = validation_stats(pt);
    }
  }

  // 30° bins of humerothoracic elevation, from 0 to the largest solved.
  double top = 0.0;
  for (const double e : elevation)
    if (std::isfinite(e)) top = std::max(top, e);
  if (isb) {
    const int bins = std::max(1, static_cast<int>(std::floor(top / kBin)) + 1);
    for (int k = 0; k < bins; ++k) {
      ElevationBin bin;
      bin.from = k * kBin;
      bin.to = (k + 1) * kBin;
      auto in_bin = [&](double e) { return std::isfinite(e) && e >= bin.from && e < bin.to; };
      for (std::size_t f = 0; f < nf; ++f) bin.frames += in_bin(elevation[f]) ? 1 : 0;
      if (bin.frames == 0) continue;
      for (std::size_t m = 0; m < excluded.size(); ++m) {
        std::vector<double> e, fl;
        for (std::size_t f = 0; f < nf; ++f)
          if (in_bin(elevation[f])) {
            e.push_back(error_at(f, excluded[m]));
            fl.push_back(floor[m][f]);
          }
        bin.held_out.push_back(validation_stats(std::move(e)));
        std::optional<ValidationStats> bin_floor;
        if (r.held_out[m].rigid_floor_m)
          if (ValidationStats st = validation_stats(std::move(fl)); st.frames > 0) bin_floor = st;
        bin.rigid_floor.push_back(bin_floor);
      }
      if (r.scapula) {
        std::vector<double> ir, ur, pt;
        for (const auto& s : r.scapula->frames)
          if (in_bin(s.elevation)) {
            ir.push_back(s.solved.internal_rotation - s.measured.internal_rotation);
            ur.push_back(s.solved.upward_rotation - s.measured.upward_rotation);
            pt.push_back(s.solved.posterior_tilt - s.measured.posterior_tilt);
          }
        bin.internal_rotation = validation_stats(ir);
        bin.upward_rotation = validation_stats(ur);
        bin.posterior_tilt = validation_stats(pt);
      }
      r.bins.push_back(std::move(bin));
    }
  }
  return r;
}

}  // namespace rameno::eval
