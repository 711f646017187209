#include "rameno/report/motion_json.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <numbers>
#include <stdexcept>

#include "rameno/math/slerp.hpp"
#include "rameno/mocap/name_match.hpp"
#include "rameno/report/isb_angles.hpp"

namespace rameno::report {

namespace {

double round6(double v) { return std::round(v * 1e6) / 1e6; }

nlohmann::json vec(const Eigen::Vector3d& v) { return {round6(v.x()), round6(v.y()), round6(v.z())}; }

nlohmann::json motion_json(const SolveRecord& r, const model::Motion& m, std::span<const double> q,
                           const MotionJsonOptions& o) {
  m.validate();
  const auto& s = r.skeleton;
  const auto& sol = r.solution;
  const std::size_t nf = m.frame_count(), nd = r.dofs.size();
  if (m.joint_count != s.joint_count() || nf != sol.frames.size())
    throw std::invalid_argument("motion_json: the motion is not the solve's");
  if (q.size() != nf * nd) throw std::invalid_argument("motion_json: q must hold frames × DOFs angles");
  if (m.marker_count() != r.plan.markers.size())
    throw std::invalid_argument("motion_json: the motion's markers are not the plan's (use motion_from_solve)");
  constexpr double kDeg = 180.0 / std::numbers::pi;
  using nlohmann::json;

  json j;
  j["format"] = "rameno-motion";
  j["version"] = 1;
  j["title"] = o.title;
  j["source"] = r.trial.source_path;
  j["rate_hz"] = r.trial.rate_hz;
  j["smoothing_hz"] = o.smoothing_hz ? json(*o.smoothing_hz) : json(nullptr);
  j["frames"] = m.frame_numbers;
  json times = json::array();
  for (const double t : m.times) times.push_back(round6(t));
  j["times"] = times;

  json joints = json::array();
  for (const auto& jt : s.joints())
    joints.push_back({{"name", jt.name}, {"parent", jt.parent ? jt.parent->value : -1}, {"center", vec(jt.center)}});
  std::vector<bool> is_marker_site(s.site_count(), false);
  for (const auto& b : r.plan.markers) is_marker_site[static_cast<std::size_t>(b.site.value)] = true;
  json sites = json::array();
  for (std::size_t i = 0; i < s.site_count(); ++i) {
    const auto& site = s.sites()[i];
    const bool scap = std::find(o.scapula.begin(), o.scapula.end(), site.name) != o.scapula.end();
    sites.push_back({{"name", site.name},
                     {"joint", site.joint.value},
                     {"position", vec(site.position)},
                     {"kind", scap ? "scapula" : is_marker_site[i] ? "marker" : "site"}});
  }
  j["skeleton"] = {{"name", s.info().name}, {"joints", joints}, {"sites", sites}};

  const model::JointId root = s.root();
  const Eigen::Vector3d c = s.joint(root).center;
  json root_t = json::array(), root_r = json::array();
  std::vector<Eigen::Quaterniond> orientation(nf);
  for (std::size_t f = 0; f < nf; ++f) orientation[f] = (m.root_rotation[f] * m.rotation(f, root)).normalized();
  math::make_sign_continuous(orientation);
  for (std::size_t f = 0; f < nf; ++f) {
    const Eigen::Vector3d p = m.root_translation[f] + m.root_rotation[f] * c;
    root_t.insert(root_t.end(), {round6(p.x()), round6(p.y()), round6(p.z())});
    const auto& o4 = orientation[f];
    root_r.insert(root_r.end(), {round6(o4.w()), round6(o4.x()), round6(o4.y()), round6(o4.z())});
  }
  j["root"] = {{"translation", root_t}, {"rotation", root_r}};

  std::vector<std::int32_t> moving;
  for (std::size_t k = 1; k < s.joint_count(); ++k)
    if (m.joint_moves(model::JointId{static_cast<std::int32_t>(k)}, 1e-9)) moving.push_back(static_cast<std::int32_t>(k));
  json values = json::array();
  for (std::size_t f = 0; f < nf; ++f)
    for (const auto k : moving) {
      const auto& qq = m.rotation(f, model::JointId{k});
      values.insert(values.end(), {round6(qq.w()), round6(qq.x()), round6(qq.y()), round6(qq.z())});
    }
  j["rotations"] = {{"joints", moving}, {"values", values}};

  json mk_sites = json::array(), positions = json::array();
  for (const auto& b : r.plan.markers) mk_sites.push_back(b.site.value);
  for (std::size_t f = 0; f < nf; ++f)
    for (std::size_t k = 0; k < m.marker_count(); ++k) {
      const Eigen::Vector3d& p = m.marker(f, k);
      if (p.allFinite())
        positions.insert(positions.end(), {round6(p.x()), round6(p.y()), round6(p.z())});
      else
        positions.insert(positions.end(), {nullptr, nullptr, nullptr});
    }
  std::vector<std::string> labels;
  for (const auto& b : r.plan.markers) labels.push_back(b.label);
  j["markers"] = {{"names", m.marker_names}, {"labels", labels}, {"sites", mk_sites}, {"positions", positions},
                  {"excluded", r.excluded}};

  json rms = json::array(), mx = json::array(), per = json::array(), iters = json::array(), conv = json::array();
  const std::size_t nm = sol.marker_count;
  for (std::size_t f = 0; f < nf; ++f) {
    double sq = 0.0, worst = 0.0;
    std::size_t n = 0;
    for (std::size_t k = 0; k < nm; ++k) {
      const double e = sol.marker_error_m[f * nm + k];
      const bool excluded = std::find(r.excluded.begin(), r.excluded.end(), k) != r.excluded.end();
      if (std::isfinite(e)) {
        per.push_back(std::round(e * 1e6) / 1e3);  // mm, to the µm
        if (!excluded) {
          sq += e * e;
          worst = std::max(worst, e);
          ++n;
        }
      } else {
        per.push_back(nullptr);
      }
    }
    rms.push_back(n ? json(std::round(std::sqrt(sq / static_cast<double>(n)) * 1e6) / 1e3) : json(nullptr));
    mx.push_back(n ? json(std::round(worst * 1e6) / 1e3) : json(nullptr));
    iters.push_back(sol.frames[f].iterations);
    conv.push_back(sol.frames[f].converged);
  }
  j["errors"] = {{"rms_mm", rms}, {"max_mm", mx}, {"per_marker_mm", per}};
  j["iterations"] = iters;
  j["converged"] = conv;

  json alabels = json::array(), curves = json::array();
  for (const auto d : solved_dofs(r)) {
    alabels.push_back(r.dofs.label(s, d));
    json curve = json::array();
    for (std::size_t f = 0; f < nf; ++f) curve.push_back(std::round(q[f * nd + static_cast<std::size_t>(d.value)] * kDeg * 1e4) / 1e4);
    curves.push_back(curve);
  }
  j["angles"] = {{"labels", alabels}, {"degrees", curves}};

  // angles.csv's flags, frame by frame: the timeline marks failed and gap-filled frames from them.
  const AngleQuality quality = angle_quality(r, o.settings.max_angular_velocity_deg_s);
  j["quality"] = quality.flags;

  // angles-isb.csv's columns, from the same table.
  if (const auto isb = isb_angle_table(r)) {
    json icurves = json::array();
    const std::size_t nc = isb->columns.size();
    for (std::size_t col = 0; col < nc; ++col) {
      json curve = json::array();
      for (std::size_t f = 0; f < nf; ++f) {
        const double v = isb->values[f * nc + col];
        curve.push_back(std::isfinite(v) ? json(std::round(v * kDeg * 1e4) / 1e4) : json(nullptr));
      }
      icurves.push_back(curve);
    }
    j["isb"] = {{"labels", isb->columns}, {"degrees", icurves}};
  }

  // The trial's markers the solve did not use, with the model Site of the same name if any.
  std::vector<bool> used(r.trial.marker_count(), false);
  for (const auto& b : r.plan.markers) used[b.marker] = true;
  json un_names = json::array(), un_sites = json::array(), un_pos = json::array();
  std::vector<std::size_t> untracked;
  for (std::size_t k = 0; k < r.trial.marker_count(); ++k) {
    if (used[k]) continue;
    untracked.push_back(k);
    const std::string& name = r.trial.marker_names[k];
    auto site = s.find_site(name);
    if (!site) site = s.find_site(std::string(mocap::without_subject_prefix(name)));
    un_names.push_back(name);
    un_sites.push_back(site ? site->value : -1);
  }
  const std::vector<std::size_t> rows = trial_rows(r);
  for (std::size_t f = 0; f < nf; ++f)
    for (const auto k : untracked) {
      const Eigen::Vector3d p = rows[f] < r.trial.frame_count() ? r.trial.at(rows[f], k) : mocap::MarkerTrial::gap();
      if (p.allFinite())
        un_pos.insert(un_pos.end(), {round6(p.x()), round6(p.y()), round6(p.z())});
      else
        un_pos.insert(un_pos.end(), {nullptr, nullptr, nullptr});
    }
  j["untracked"] = {{"names", un_names}, {"sites", un_sites}, {"positions", un_pos}};

  // The summary header.
  const SolveStats st = solve_stats(r);
  const std::string stem = std::filesystem::path(r.trial.source_path).stem().string();
  j["summary"] = {{"trial", stem},
                  {"solver", o.settings.solver},
                  {"protocol", o.settings.protocol},
                  {"model", o.settings.model.empty() ? s.info().name : o.settings.model},
                  {"marker_set", o.settings.marker_set},
                  {"frames", st.frames},
                  {"converged", st.converged},
                  {"failed", st.failed},
                  {"marker_rms_mm", std::round(st.marker_rms_m * 1e6) / 1e3},
                  {"marker_max_mm", std::round(st.marker_max_m * 1e6) / 1e3},
                  {"worst_marker", st.worst_marker},
                  {"worst_marker_rms_mm", std::round(st.worst_marker_rms_m * 1e6) / 1e3},
                  {"filled_frames", quality.filled}};
  return j;
}

}  // namespace

std::string format_motion_json(const SolveRecord& r, const model::Motion& m, std::span<const double> q,
                               const MotionJsonOptions& o) {
  return motion_json(r, m, q, o).dump();
}

}  // namespace rameno::report
