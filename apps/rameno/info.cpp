// rameno info FILE [--json] [--tree]: what a model or a trial file holds.
#include <fmt/format.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "common.hpp"

namespace rameno::cli {
namespace {

void tree(const model::Skeleton& s, model::JointId j, int depth, std::string& out) {
  const auto& joint = s.joint(j);
  const auto sites = s.sites_of(j);
  out += fmt::format("{:{}}{}  ({:.3f}, {:.3f}, {:.3f}) m", "", 2 * depth, joint.name, joint.center.x(), joint.center.y(),
                     joint.center.z());
  if (!sites.empty()) {
    out += "  sites:";
    for (auto st : sites) out += " " + s.site(st).name;
  }
  out += "\n";
  for (auto c : joint.children) tree(s, c, depth + 1, out);
}

void model_info(const std::string& path, bool json, bool show_tree) {
  const model::Skeleton s = load_model(path);
  const auto& info = s.info();
  if (json) {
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
    if (show_tree) {
      nlohmann::json joints = nlohmann::json::array();
      for (const auto& jt : s.joints())
        joints.push_back({{"name", jt.name},
                          {"parent", jt.parent ? nlohmann::json(s.joint(*jt.parent).name) : nlohmann::json(nullptr)},
                          {"center_m", {jt.center.x(), jt.center.y(), jt.center.z()}}});
      j["tree"] = joints;
      nlohmann::json sites = nlohmann::json::array();
      for (const auto& st : s.sites())
        sites.push_back({{"name", st.name}, {"joint", s.joint(st.joint).name},
                         {"position_m", {st.position.x(), st.position.y(), st.position.z()}}});
      j["site_list"] = sites;
    }
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::cout << fmt::format("model     {}\n", path);
  std::cout << fmt::format("humanoid  {} (H-Anim version {}, level of articulation {})\n",
                           info.name.empty() ? "(unnamed)" : info.name, info.version.empty() ? "?" : info.version,
                           info.loa >= 0 ? std::to_string(info.loa) : std::string("unknown"));
  double top = -1e9, bottom = 1e9;
  for (const auto& st : s.sites()) {
    top = std::max(top, st.position.y());
    bottom = std::min(bottom, st.position.y());
  }
  for (const auto& jt : s.joints()) {
    top = std::max(top, jt.center.y());
    bottom = std::min(bottom, jt.center.y());
  }
  std::cout << fmt::format("joints    {}\nsegments  {}\nsites     {}\n", s.joint_count(), s.segments().size(), s.site_count());
  if (s.joint_count()) std::cout << fmt::format("extent    {:.3f} m from the lowest to the highest point (y, +Y up)\n", top - bottom);
  if (show_tree) {
    std::string out;
    tree(s, s.root(), 0, out);
    std::cout << "\njoint tree (centres in model space, metres):\n" << out;
  }
}

void trial_info(const std::string& path, bool json, const io::MarkerFileOptions& opt) {
  const mocap::MarkerTrial t = load_trial(path, opt);
  if (json) {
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
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::cout << fmt::format("trial     {}\nformat    {}\n", path, t.format);
  std::cout << fmt::format("frames    {} ({} to {}) at {:.6g} Hz, {:.3f} s\n", t.frame_count(),
                           t.frame_count() ? t.frame_numbers.front() : 0, t.frame_count() ? t.frame_numbers.back() : 0,
                           t.rate_hz, t.duration_s());
  std::cout << fmt::format("units     {} in the file (metres inside); lab axes {} -> model (x, y, z), +Y up\n",
                           t.source_units.empty() ? "?" : t.source_units, t.lab_axes.to_string());
  std::cout << fmt::format("markers   {}\n", t.marker_count());
  std::size_t width = 6;
  for (const auto& n : t.marker_names) width = std::max(width, n.size());
  std::cout << fmt::format("  {:<{}}  {:>6}  {:>5}  {:>7}  {:>8}\n", "marker", width, "gaps", "runs", "longest", "missing");
  for (std::size_t m = 0; m < t.marker_count(); ++m) {
    const auto g = mocap::gap_stats(t, m);
    std::cout << fmt::format("  {:<{}}  {:>6}  {:>5}  {:>7}  {:>7.1f}%\n", t.marker_names[m], width, g.gap_frames, g.gap_runs,
                             g.longest_gap, g.percent_missing(t.frame_count()));
  }
}

const bool registered = register_command(Command{
    "info", "Describe a model (H-Anim X3D/VRML) or a marker trial (Qualisys TSV, TRC, C3D)",
    [](CLI::App& sub) -> std::function<void()> {
      auto file = std::make_shared<std::string>();
      auto json = std::make_shared<bool>(false);
      auto show_tree = std::make_shared<bool>(false);
      auto axes = std::make_shared<std::string>();
      auto keep_zero = std::make_shared<bool>(false);
      sub.add_option("FILE", *file, "Model (.x3d, .wrl, .x3dv) or trial (.tsv, .trc, .c3d)")->required();
      sub.add_flag("--json", *json, "Print one JSON object (kind, joints and sites, or frames, markers, rate_hz)");
      sub.add_flag("--tree", *show_tree, "Models: print the joint tree with centres and sites");
      sub.add_option("--axes", *axes, "Trials: lab axes as model x,y,z, e.g. x,z,-y (default: the format's)");
      sub.add_flag("--keep-zero", *keep_zero, "Trials: a marker at exactly 0 0 0 is a real point, not a gap");
      return [=] {
        if (is_model_file(*file)) {
          model_info(*file, *json, *show_tree);
          return;
        }
        trial_info(*file, *json, marker_file_options(false, *keep_zero, *axes));
      };
    }});

}  // namespace
}  // namespace rameno::cli
