#include "rameno/report/info.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "json_blocks.hpp"

namespace rameno::report {
namespace {

void tree_lines(const model::Skeleton& s, model::JointId j, int depth, std::string& out) {
  const auto& joint = s.joint(j);
  const auto sites = s.sites_of(j);
  out += fmt::format("{:{}}{}  ({:.3f}, {:.3f}, {:.3f}) m", "", 2 * depth, joint.name, joint.center.x(),
                     joint.center.y(), joint.center.z());
  if (!sites.empty()) {
    out += "  sites:";
    for (auto st : sites) out += " " + s.site(st).name;
  }
  out += "\n";
  for (auto c : joint.children) tree_lines(s, c, depth + 1, out);
}

// The height of the model from its lowest to its highest joint centre or Site (y, +Y up).
double extent_m(const model::Skeleton& s) {
  double top = -1e9, bottom = 1e9;
  for (const auto& st : s.sites()) {
    top = std::max(top, st.position.y());
    bottom = std::min(bottom, st.position.y());
  }
  for (const auto& jt : s.joints()) {
    top = std::max(top, jt.center.y());
    bottom = std::min(bottom, jt.center.y());
  }
  return top - bottom;
}

// The segment carrying a Site: the one the file attaches it to, else the first its joint moves.
const model::Segment* segment_of(const model::Skeleton& s, const model::Site& site) {
  if (site.segment) return &s.segment(*site.segment);
  for (const auto& seg : s.segments())
    if (seg.joint == site.joint) return &seg;
  return nullptr;
}

// A Site's position in its segment's frame: from its joint's centre, the model's axes (rest pose).
Eigen::Vector3d local_position(const model::Skeleton& s, const model::Site& site) {
  return site.position - s.joint(site.joint).center;
}

}  // namespace

std::string format_model_info(const model::Skeleton& s, const std::string& path, bool tree, bool sites) {
  const auto& info = s.info();
  std::string t = fmt::format("model     {}\n", path);
  t += fmt::format("humanoid  {} (H-Anim version {}, level of articulation {})\n",
                   info.name.empty() ? "(unnamed)" : info.name, info.version.empty() ? "?" : info.version,
                   info.loa >= 0 ? std::to_string(info.loa) : std::string("unknown"));
  t += fmt::format("joints    {}\nsegments  {}\nsites     {}\n", s.joint_count(), s.segments().size(), s.site_count());
  if (s.joint_count())
    t += fmt::format("extent    {:.3f} m from the lowest to the highest point (y, +Y up)\n", extent_m(s));
  if (tree) {
    std::string out;
    tree_lines(s, s.root(), 0, out);
    t += "\njoint tree (centres in model space, metres):\n" + out;
  }
  if (sites) {
    std::size_t wn = 4, ws = 7, wj = 5;
    for (const auto& st : s.sites()) {
      const auto* seg = segment_of(s, st);
      wn = std::max(wn, st.name.size());
      ws = std::max(ws, seg ? seg->name.size() : 1);
      wj = std::max(wj, s.joint(st.joint).name.size());
    }
    t += fmt::format("\nsites (position in the segment's frame: from its joint's centre, model axes +X left, +Y up, +Z "
                     "forward, metres):\n  {:<{}}  {:<{}}  {:<{}}  {:>8} {:>8} {:>8}\n",
                     "site", wn, "segment", ws, "joint", wj, "x", "y", "z");
    for (const auto& st : s.sites()) {
      const auto* seg = segment_of(s, st);
      const Eigen::Vector3d p = local_position(s, st);
      t += fmt::format("  {:<{}}  {:<{}}  {:<{}}  {:>8.4f} {:>8.4f} {:>8.4f}\n", st.name, wn, seg ? seg->name : "-", ws,
                       s.joint(st.joint).name, wj, p.x(), p.y(), p.z());
    }
  }
  return t;
}

std::string format_model_info_json(const model::Skeleton& s, const std::string& path, bool tree, bool with_sites) {
  const auto& info = s.info();
  nlohmann::json j;
  j["kind"] = "model";
  j["file"] = path;
  j["name"] = info.name;
  j["version"] = info.version;
  j["loa"] = info.loa;
  j["joints"] = s.joint_count();
  j["sites"] = s.site_count();
  j["segments"] = s.segments().size();
  j["root"] = s.joint(s.root()).name;
  if (tree) {
    nlohmann::json joints = nlohmann::json::array();
    for (const auto& jt : s.joints())
      joints.push_back({{"name", jt.name},
                        {"parent", jt.parent ? nlohmann::json(s.joint(*jt.parent).name) : nlohmann::json(nullptr)},
                        {"center_m", vec3_json(jt.center)}});
    j["tree"] = joints;
  }
  if (tree || with_sites) {
    nlohmann::json sites = nlohmann::json::array();
    for (const auto& st : s.sites()) {
      const auto* seg = segment_of(s, st);
      sites.push_back({{"name", st.name},
                       {"segment", seg ? nlohmann::json(seg->name) : nlohmann::json(nullptr)},
                       {"joint", s.joint(st.joint).name},
                       {"position_m", vec3_json(st.position)},
                       {"position_segment_m", vec3_json(local_position(s, st))}});
    }
    j["site_list"] = sites;
  }
  return j.dump(2) + "\n";
}

std::string format_trial_info(const mocap::MarkerTrial& t, const std::string& path, const mocap::OutlierReport* suspects) {
  std::string out = fmt::format("trial     {}\nformat    {}\n", path, t.format);
  out += fmt::format("frames    {} ({} to {}) at {:.6g} Hz, {:.3f} s\n", t.frame_count(),
                     t.frame_count() ? t.frame_numbers.front() : 0, t.frame_count() ? t.frame_numbers.back() : 0,
                     t.rate_hz, t.duration_s());
  out += fmt::format("units     {} in the file (metres inside); lab axes {} -> model (x, y, z), +Y up\n",
                     t.source_units.empty() ? "?" : t.source_units, t.lab_axes.to_string());
  out += fmt::format("markers   {}\n", t.marker_count());
  std::size_t width = 6;
  for (const auto& n : t.marker_names) width = std::max(width, n.size());
  out += fmt::format("  {:<{}}  {:>6}  {:>5}  {:>7}  {:>8}\n", "marker", width, "gaps", "runs", "longest", "missing");
  for (std::size_t m = 0; m < t.marker_count(); ++m) {
    const auto g = mocap::gap_stats(t, m);
    out += fmt::format("  {:<{}}  {:>6}  {:>5}  {:>7}  {:>7.1f}%\n", t.marker_names[m], width, g.gap_frames, g.gap_runs,
                       g.longest_gap, g.percent_missing(t.frame_count()));
  }
  if (suspects) {
    std::string line = mocap::format_outlier_summary(*suspects);
    if (line.rfind("outliers: ", 0) == 0) line.erase(0, 10);
    out += "outliers  " + line;
    if (!suspects->empty())
      out += mocap::format_outlier_runs(*suspects, t, 10) +
             "  (coordinates and motion checked; rameno clean IN OUT --markers SET also checks each segment's "
             "rigidity and swapped labels, and writes the trial without them)\n";
  }
  return out;
}

std::string format_trial_info_json(const mocap::MarkerTrial& t, const std::string& path,
                                   const mocap::OutlierReport* suspects) {
  nlohmann::json j;
  j["kind"] = "trial";
  j["file"] = path;
  j["format"] = t.format;
  j["frames"] = t.frame_count();
  j["rate_hz"] = t.rate_hz;
  j["duration_s"] = t.duration_s();
  j["first_frame"] = t.frame_count() ? t.frame_numbers.front() : 0;
  j["last_frame"] = t.frame_count() ? t.frame_numbers.back() : 0;
  j["units_in_file"] = t.source_units;
  j["lab_axes"] = t.lab_axes.to_string();
  nlohmann::json markers = nlohmann::json::array();
  for (std::size_t m = 0; m < t.marker_count(); ++m) {
    const auto g = mocap::gap_stats(t, m);
    markers.push_back({{"name", t.marker_names[m]}, {"gap_frames", g.gap_frames}, {"gaps", g.gap_runs},
                       {"longest_gap", g.longest_gap}, {"percent_missing", g.percent_missing(t.frame_count())}});
  }
  j["markers"] = markers;
  if (suspects) j["suspects"] = outliers_json(*suspects, t);
  return j.dump(2) + "\n";
}

}  // namespace rameno::report
