#include "rameno/report/export.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <numbers>
#include <stdexcept>
#include <unordered_map>

#include "rameno/anatomy/dof_angles.hpp"
#include "rameno/ik/motion.hpp"
#include "rameno/io/bvh.hpp"
#include "rameno/io/mot.hpp"
#include "rameno/io/motion_x3d.hpp"
#include "rameno/io/result.hpp"
#include "rameno/io/sites_csv.hpp"
#include "rameno/math/angle.hpp"
#include "rameno/report/isb_angles.hpp"
#include "rameno/report/motion_json.hpp"

namespace rameno::report {

using namespace io;  // the file formats written here

namespace {

constexpr ExportFormat kAll[] = {ExportFormat::csv, ExportFormat::mot, ExportFormat::x3d, ExportFormat::wrl,
                                 ExportFormat::bvh, ExportFormat::json, ExportFormat::sites};

std::string lower(std::string_view s) {
  std::string out;
  for (const char c : s) out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

std::string size_text(std::uintmax_t bytes) {
  if (bytes >= 1024 * 1024) return fmt::format("{:.1f} MiB", static_cast<double>(bytes) / (1024.0 * 1024.0));
  if (bytes >= 1024) return fmt::format("{:.0f} KiB", static_cast<double>(bytes) / 1024.0);
  return fmt::format("{} B", bytes);
}

}  // namespace

model::Motion motion_from_solve(const SolveRecord& r) {
  model::Motion m = ik::motion_from_solution(r.skeleton, r.dofs, r.solution);
  std::unordered_map<std::int64_t, std::size_t> index;
  for (std::size_t i = 0; i < r.trial.frame_numbers.size(); ++i) index.emplace(r.trial.frame_numbers[i], i);
  for (const auto& b : r.plan.markers) m.marker_names.push_back(r.trial.marker_names.at(b.marker));
  const std::size_t nm = m.marker_names.size();
  m.markers.assign(m.frame_count() * nm, mocap::MarkerTrial::gap());
  for (std::size_t f = 0; f < m.frame_count(); ++f) {
    const auto it = index.find(m.frame_numbers[f]);
    if (it == index.end()) continue;
    for (std::size_t k = 0; k < nm; ++k) m.markers[f * nm + k] = r.trial.at(it->second, r.plan.markers[k].marker);
  }
  return m;
}

std::optional<io::MotLayout> mot_layout(const SolveRecord& r, io::MotNames names, std::string* why) {
  io::MotLayout layout;
  if (names == io::MotNames::rameno) return layout;
  const std::vector<anatomy::DofIndex> columns = solved_dofs(r);
  layout.dof_names.assign(columns.size(), {});
  for (std::size_t k = 0; k < columns.size(); ++k)
    if (r.dofs.label(r.skeleton, columns[k]) == "r_elbow.z") layout.dof_names[k] = "elbow_flexion";
  const auto isb = isb_angle_table(r, why);
  if (!isb) {
    if (why) *why = "the humerothoracic coordinates need the ISB shoulder landmarks, and " + *why;
    return std::nullopt;
  }
  const std::pair<const char*, const char*> coordinates[] = {
      {"elv_angle", "ht.plane_of_elevation"}, {"shoulder_elv", "ht.elevation"}, {"shoulder_rot", "ht.axial_rotation"}};
  const std::size_t nc = isb->columns.size(), nf = r.solution.frames.size();
  for (const auto& [name, column] : coordinates) {
    const auto c = static_cast<std::size_t>(std::find(isb->columns.begin(), isb->columns.end(), column) - isb->columns.begin());
    io::MotColumn col{name, std::vector<double>(nf)};
    for (std::size_t f = 0; f < nf; ++f) col.radians[f] = isb->values[f * nc + c];
    layout.extra.push_back(std::move(col));
  }
  return layout;
}

std::string_view export_format_name(ExportFormat f) {
  switch (f) {
    case ExportFormat::csv: return "csv";
    case ExportFormat::mot: return "mot";
    case ExportFormat::x3d: return "x3d";
    case ExportFormat::wrl: return "wrl";
    case ExportFormat::bvh: return "bvh";
    case ExportFormat::json: return "json";
    case ExportFormat::sites: return "sites";
  }
  return "?";
}

std::string_view export_file_name(ExportFormat f) {
  switch (f) {
    case ExportFormat::csv: return "angles.csv";
    case ExportFormat::mot: return "motion.mot";
    case ExportFormat::x3d: return "motion.x3d";
    case ExportFormat::wrl: return "motion.wrl";
    case ExportFormat::bvh: return "motion.bvh";
    case ExportFormat::json: return "motion.json";
    case ExportFormat::sites: return "sites.csv";
  }
  return "?";
}

std::optional<std::vector<ExportFormat>> parse_export_formats(std::string_view text, std::string* why) {
  std::vector<ExportFormat> out;
  const auto add = [&](ExportFormat f) {
    if (std::find(out.begin(), out.end(), f) == out.end()) out.push_back(f);
  };
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = text.find(',', start);
    const std::string name = lower(trim(text.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (name == "all") {
      for (const auto f : kAll) add(f);
    } else {
      const auto it = std::find_if(std::begin(kAll), std::end(kAll), [&](ExportFormat f) { return export_format_name(f) == name; });
      if (it == std::end(kAll)) {
        if (why)
          *why = name.empty() ? "an empty format name in the list"
                              : "unknown format \"" + name + "\" (csv, mot, x3d, wrl, bvh, json, sites, all)";
        return std::nullopt;
      }
      add(*it);
    }
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

std::optional<SiteSpheres> parse_site_spheres(std::string_view text) {
  const std::string t = lower(trim(text));
  if (t == "none") return SiteSpheres::none;
  if (t == "scapula") return SiteSpheres::scapula;
  if (t == "markers") return SiteSpheres::markers;
  if (t == "all") return SiteSpheres::all;
  return std::nullopt;
}

std::string ExportReport::summary() const {
  std::string out;
  if (smoothing && smoothing->applied)
    out += fmt::format("smoothing: {:g} Hz zero-lag Butterworth at {:g} Hz frames; rotations changed by at most {:.2f} deg, "
                       "the root by at most {:.1f} mm\n",
                       smoothing->cutoff_hz, smoothing->rate_hz, smoothing->max_rotation_change_rad * 180.0 / std::numbers::pi,
                       smoothing->max_translation_change_m * 1000.0);
  if (scene && scene->rotation.keys == scene->rotation.samples && scene->position.keys == scene->position.samples)
    out += "key reduction: off, every frame is a key (--reduce-rotation DEG, --reduce-position M)\n";
  else if (scene)
    out += fmt::format("key reduction: rotations {} of {} keys kept ({:.1f} %), positions {} of {} ({:.1f} %)\n",
                       scene->rotation.keys, scene->rotation.samples, 100.0 * scene->rotation.kept_fraction(),
                       scene->position.keys, scene->position.samples, 100.0 * scene->position.kept_fraction());
  for (const auto& f : files) out += fmt::format("wrote {} ({})\n", f.path, size_text(f.bytes));
  return out;
}

Result<void> write_exports(const std::string& outdir, const SolveRecord& r, const ExportOptions& o,
                           const std::vector<std::string>& inputs, ExportReport* report_out) {
  namespace fs = std::filesystem;
  ExportReport report;
  const auto wants = [&](ExportFormat f) { return std::find(o.formats.begin(), o.formats.end(), f) != o.formats.end(); };
  if (auto e = create_output_folder(outdir); !e) return e;

  model::Motion motion = motion_from_solve(r);
  std::vector<double> q = r.solution.q;
  if (o.smooth_hz) {
    try {
      report.smoothing = model::smooth_motion(motion, *o.smooth_hz);
    } catch (const std::invalid_argument& e) {
      return ParseError{{}, 0, 0, {}, std::string("--smooth: ") + e.what()};
    }
    const model::SmoothingReport& sm = *report.smoothing;
    if (sm.applied && sm.max_rotation_change_rad > o.smooth_max_change_rad) {
      const std::string what = sm.max_rotation_joint ? r.skeleton.joint(*sm.max_rotation_joint).name : "the root";
      ParseError e{{}, 0, 0, {},
                   fmt::format("--smooth={:g}: the filter would move the rotation of {} by {:.1f} deg at frame {}, more "
                               "than the bound of {:g} deg (--smooth-max-change): the solved motion jumps or flips "
                               "there (see the quality column of angles.csv), which a low-pass filter would smear over "
                               "the neighbouring frames. Nothing was written. Fix the jump (--rts, the marker set, "
                               "the tracking), raise the cut-off, or raise --smooth-max-change",
                               sm.cutoff_hz, what, math::rad_to_deg(sm.max_rotation_change_rad),
                               motion.frame_numbers[sm.max_rotation_frame], math::rad_to_deg(o.smooth_max_change_rad))};
      e.argument = true;
      return e;
    }
    if (sm.applied) {
      q = anatomy::dof_angles_from_motion(r.skeleton, r.dofs, motion, r.solution.q);
      if (r.ranges) anatomy::wrap_angles_to_ranges(r.dofs, *r.ranges, q);
    }
  }

  const auto write = [&](ExportFormat f, const std::string& text) -> Result<void> {
    const std::string path = (fs::path(outdir) / std::string(export_file_name(f))).string();
    if (auto e = write_file_atomic(path, text, inputs); !e) return e;
    report.files.push_back({path, static_cast<std::uintmax_t>(text.size())});
    return {};
  };

  MotionSceneOptions scene;
  scene.reduction = o.reduction;
  scene.animation = o.x3d_animation;
  scene.measured_markers = o.measured_markers;
  scene.title = o.title;
  const std::vector<std::string> scapula = scapula_sites(r.skeleton);
  if (o.site_spheres != SiteSpheres::none) scene.highlighted_sites = scapula;
  if (o.site_spheres == SiteSpheres::markers)
    for (const auto& b : r.plan.markers) scene.site_spheres.push_back(r.skeleton.site(b.site).name);
  if (o.site_spheres == SiteSpheres::all)
    for (const auto& site : r.skeleton.sites()) scene.site_spheres.push_back(site.name);

  try {
    if (wants(ExportFormat::mot)) {
      std::string why;
      const auto layout = mot_layout(r, o.mot_names, &why);
      if (!layout) return ParseError{{}, 0, 0, {}, "--mot-names " + std::string(io::mot_names_name(o.mot_names)) + ": " + why};
      if (auto e = write(ExportFormat::mot, format_mot(r.skeleton, r.dofs, solved_dofs(r), motion, q, *layout)); !e) return e;
    }
    if (wants(ExportFormat::x3d)) {
      MotionSceneReport sr;
      if (auto e = write(ExportFormat::x3d, format_motion_x3d(r.skeleton, motion, scene, &sr)); !e) return e;
      if (!report.scene) report.scene = sr;
    }
    if (wants(ExportFormat::wrl)) {
      MotionSceneReport sr;
      if (auto e = write(ExportFormat::wrl, format_motion_vrml(r.skeleton, motion, scene, &sr)); !e) return e;
      if (!report.scene || o.x3d_animation == X3dAnimation::hanim_motion) report.scene = sr;
    }
    if (wants(ExportFormat::bvh))
      if (auto e = write(ExportFormat::bvh, format_bvh(bvh_from_motion(r.skeleton, motion, o.bvh))); !e) return e;
    if (wants(ExportFormat::json)) {
      MotionJsonOptions jo;
      jo.title = o.title;
      jo.settings = o.viewer_settings;
      if (report.smoothing && report.smoothing->applied) jo.smoothing_hz = report.smoothing->cutoff_hz;
      jo.scapula = scapula;
      if (auto e = write(ExportFormat::json, format_motion_json(r, motion, q, jo)); !e) return e;
    }
    if (wants(ExportFormat::sites))
      if (auto e = write(ExportFormat::sites, format_sites_csv(r.skeleton, motion, r.trial.lab_axes)); !e) return e;
  } catch (const std::invalid_argument& e) {
    return ParseError{{}, 0, 0, {}, e.what()};
  }
  if (report_out) *report_out = std::move(report);
  return {};
}

}  // namespace rameno::report
