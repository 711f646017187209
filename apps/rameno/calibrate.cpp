// rameno calibrate STATIC --model MODEL --markers SET [--functional TRIAL[:joint]] -o SUBJECT.x3d:
// the model scaled to the subject, its markers placed, joint centres fitted (docs/CALIBRATION.md).
#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <numbers>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "common.hpp"
#include "rameno/ik/calibrate.hpp"
#include "rameno/io/hanim.hpp"
#include "rameno/io/marker_set.hpp"
#include "rameno/io/result.hpp"

namespace rameno::cli {
namespace {

struct CalibrateArgs {
  std::string trial, model = "default", markers = "thesis", output, frames, axes;
  std::vector<std::string> functional, probing;
  bool no_scale = false, no_place = false, quiet = false;
};

// SPEC = PATH[:NAME[:NAME]]: up to `max` names split off from the right, only where they look like
// names (no '/', no '.'), so that a path may itself contain ':'.
std::vector<std::string> split_names(const std::string& spec, int max, std::string& path) {
  std::vector<std::string> names;
  path = spec;
  for (int k = 0; k < max; ++k) {
    const std::size_t c = path.rfind(':');
    if (c == std::string::npos) break;
    const std::string tail = path.substr(c + 1);
    if (tail.empty() || tail.find('/') != std::string::npos || tail.find('.') != std::string::npos) break;
    names.insert(names.begin(), tail);
    path.resize(c);
  }
  return names;
}

// TRIAL[:JOINT[:FRAME_JOINT]].
ik::FunctionalTrial parse_functional(const std::string& spec, std::string& path) {
  ik::FunctionalTrial f;
  const std::vector<std::string> names = split_names(spec, 2, path);
  if (path.empty()) throw UsageError("--functional \"" + spec + "\": expected TRIAL[:JOINT[:FRAME_JOINT]]");
  if (!names.empty()) f.joint = names[0];
  if (names.size() > 1) f.frame_joint = names[1];
  return f;
}

// One landmark reconstructed from a probing trial and added to the static trial.
struct Probed {
  std::string landmark, trial, probe;
  std::vector<std::string> cluster;
  mocap::ProbedLandmark fit;
  std::size_t static_frames = 0;  // static-trial frames in which the virtual marker was reconstructed
  std::size_t static_total = 0;
};

// TRIAL:LANDMARK[:PROBE].
void parse_probing(const std::string& spec, std::string& path, std::string& landmark, std::string& probe) {
  const std::vector<std::string> names = split_names(spec, 2, path);
  if (path.empty() || names.empty())
    throw UsageError("--probing \"" + spec + "\": expected TRIAL:LANDMARK[:PROBE], e.g. probing_acromion.c3d:AcromionR");
  landmark = names[0];
  probe = names.size() > 1 ? names[1] : "";
}

// Reconstructs each probed landmark in its cluster's frame and adds it to `stat` as a virtual
// marker (mocap/probe.hpp); the calibration then treats it as any measured landmark.
std::vector<Probed> add_probed_landmarks(const std::vector<std::string>& specs, const mocap::MarkerSet& set,
                                         mocap::MarkerTrial& stat, const io::MarkerFileOptions& fopt, bool quiet,
                                         std::vector<std::string>& inputs) {
  std::vector<Probed> out;
  std::vector<std::size_t> all(stat.frame_count());
  for (std::size_t f = 0; f < all.size(); ++f) all[f] = f;
  for (const auto& spec : specs) {
    Probed p;
    std::string probe_name;
    parse_probing(spec, p.trial, p.landmark, probe_name);
    const auto entry = set.find(p.landmark);
    if (!entry) throw UsageError("--probing " + spec + ": \"" + p.landmark + "\" is not a marker of " + set.source_path);
    const mocap::MarkerSpec& ms = set.markers[*entry];
    p.landmark = ms.name;
    if (ms.cluster.empty())
      throw UsageError("--probing " + spec + ": marker \"" + ms.name + "\" of " + set.source_path +
                       " has no \"cluster\" to express the probed point in (docs/MARKERSETS.md)");
    const mocap::ProbeDefinition* probe = nullptr;
    std::string known;
    for (const auto& d : set.probes) {
      known += (known.empty() ? "" : ", ") + d.name;
      if (d.name == probe_name || (probe_name.empty() && set.probes.size() == 1)) probe = &d;
    }
    if (!probe)
      throw UsageError("--probing " + spec + ": " +
                       (set.probes.empty() ? set.source_path + " defines no probe (\"probes\", docs/MARKERSETS.md)"
                        : probe_name.empty() ? "name the probe, TRIAL:LANDMARK:PROBE (" + set.source_path + " defines " + known + ")"
                                             : "no probe \"" + probe_name + "\" in " + set.source_path + " (it defines " + known + ")"));
    p.probe = probe->name;
    p.cluster = ms.cluster;
    for (const auto& q : out)
      if (q.landmark == ms.name) throw UsageError("--probing " + spec + ": " + ms.name + " is probed twice");
    if (stat.find_marker(ms.name))
      throw UsageError("--probing " + spec + ": the static trial already has a marker \"" + ms.name +
                       "\"; a probed landmark is reconstructed, not measured");
    const mocap::MarkerTrial probing = load_trial(p.trial, fopt, quiet);
    inputs.push_back(p.trial);
    auto columns = [&](const mocap::MarkerTrial& t, const std::vector<std::string>& names, const char* what) {
      std::vector<std::size_t> cols;
      for (const auto& n : names) {
        std::optional<std::size_t> c;
        if (const auto e = set.find_by_marker(n)) c = set.column_in(*e, t.marker_names);
        else c = t.find_marker(n);
        if (!c) throw Failure("--probing " + spec + ": " + t.source_path + " has no marker \"" + n + "\" (" + what + ")");
        cols.push_back(*c);
      }
      return cols;
    };
    const auto static_cols = columns(stat, ms.cluster, "cluster of the probed landmark");
    std::string why;
    const auto shape = mocap::cluster_shape(stat, static_cols, all, &why);
    if (!shape) throw Failure(stat.source_path + ": " + why);
    const auto fit = mocap::probe_landmark(*probe, probing, columns(probing, probe->markers, "probe marker"),
                                           columns(probing, ms.cluster, "cluster of the probed landmark"), *shape, &why);
    if (!fit) throw Failure("--probing " + spec + ": " + why);
    p.fit = *fit;
    p.static_frames = mocap::add_virtual_marker(stat, ms.name, *shape, fit->in_cluster);
    p.static_total = stat.frame_count();
    out.push_back(std::move(p));
  }
  return out;
}

std::string vec_mm(const Eigen::Vector3d& v) { return fmt::format("({:.1f}, {:.1f}, {:.1f})", v.x() * 1e3, v.y() * 1e3, v.z() * 1e3); }
nlohmann::json vec_json(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json report_json(const ik::CalibrationResult& r, const std::vector<Probed>& probed, const nlohmann::json& settings) {
  nlohmann::json j;
  j["format"] = "rameno-calibration";
  j["version"] = 1;
  j["settings"] = settings;
  j["probed"] = nlohmann::json::array();
  for (const auto& p : probed)
    j["probed"].push_back({{"landmark", p.landmark}, {"trial", p.trial}, {"probe", p.probe}, {"cluster", p.cluster},
                           {"position_m", vec_json(p.fit.in_cluster)},
                           {"frames", p.fit.frames}, {"spread_m", p.fit.spread_m}, {"probe_fit_rms_m", p.fit.probe_rms_m},
                           {"cluster_fit_rms_m", p.fit.cluster_rms_m}, {"static_frames", p.static_frames}});
  j["static_frames"] = r.static_frames;
  j["scaling_iterations"] = r.scaling_iterations;
  j["marker_error_m"] = {{"before", {{"rms", r.before_rms_m}, {"max", r.before_max_m}}},
                         {"after", {{"rms", r.after_rms_m}, {"max", r.after_max_m}}},
                         {"after_all_markers", {{"rms", r.after_all_rms_m}, {"max", r.after_all_max_m}}}};
  j["scale_factors"] = nlohmann::json::array();
  for (const auto& s : r.scales) {
    nlohmann::json e{{"rule", s.rule}, {"joints", s.joints}, {"joints_scaled", s.covers}, {"measured", !s.pairs.empty()},
                     {"factor", s.pairs.empty() ? nlohmann::json() : nlohmann::json(s.factor)}};
    e["pairs"] = nlohmann::json::array();
    for (const auto& p : s.pairs)
      e["pairs"].push_back({{"a", p.a}, {"b", p.b}, {"frames", p.frames}, {"model_m", p.model_m},
                            {"measured_m", std::isfinite(p.measured_m) ? nlohmann::json(p.measured_m) : nlohmann::json()}});
    j["scale_factors"].push_back(e);
  }
  j["markers"] = nlohmann::json::array();
  for (const auto& m : r.residuals) {
    nlohmann::json e{{"marker", m.marker}, {"site", m.site}, {"frames", m.frames},
                     {"after_rms_m", m.after_rms_m}, {"after_max_m", m.after_max_m}};
    if (m.before_known) {
      e["before_rms_m"] = m.before_rms_m;
      e["before_max_m"] = m.before_max_m;
    }
    j["markers"].push_back(e);
  }
  j["joints_moved"] = nlohmann::json::array();
  for (const auto& m : r.joints)
    j["joints_moved"].push_back({{"joint", m.joint}, {"how", m.how}, {"before_m", vec_json(m.before)},
                                 {"after_m", vec_json(m.after)}, {"distance_m", m.distance_m()}});
  j["sites_placed"] = nlohmann::json::array();
  for (const auto& s : r.sites)
    j["sites_placed"].push_back({{"site", s.site}, {"marker", s.marker}, {"segment_joint", s.joint}, {"created", s.created},
                                 {"position_m", vec_json(s.placed)}, {"moved_from_scaled_m", (s.placed - s.scaled).norm()},
                                 {"spread_m", s.spread_m}});
  j["functional"] = nlohmann::json::array();
  for (const auto& f : r.functional) {
    nlohmann::json radii = nlohmann::json::object();
    for (const auto& [m, rad] : f.radii) radii[m] = rad;
    j["functional"].push_back({{"trial", f.trial}, {"joint", f.joint}, {"frame_joint", f.frame_joint}, {"frame_method", f.frame_method}, {"frames", f.frames},
                               {"points", f.points}, {"fit_rms_m", f.fit_rms_m}, {"center_m", vec_json(f.center)},
                               {"scaled_center_m", vec_json(f.scaled_center)},
                               {"moved_m", (f.center - f.scaled_center).norm()}, {"radii_m", radii}, {"fit", f.fit}});
    if (f.fit == "axis") {
      j["functional"].back()["axis"] = vec_json(f.axis);
      j["functional"].back()["dof_axis"] = std::string(1, f.dof_axis);
      j["functional"].back()["dof_axis_turned_deg"] = f.axis_turned_rad * 180.0 / std::numbers::pi;
      j["functional"].back()["swept_deg"] = f.swept_rad * 180.0 / std::numbers::pi;
    }
  }
  j["warnings"] = r.warnings;
  return j;
}

std::string report_text(const ik::CalibrationResult& r, const std::vector<Probed>& probed, const std::string& subject_path,
                        bool scaled, bool with_warnings = true) {
  std::string t = fmt::format("rameno calibrate: {} static frames, {} scaling iteration(s); subject model {}\n\n",
                              r.static_frames, r.scaling_iterations, subject_path);
  if (!probed.empty()) {
    t += "probed landmarks (virtual markers of the static trial; position: where its cluster's mean static pose puts "
         "the tip, static-trial coordinates, mm):\n";
    for (const auto& p : probed) {
      std::string cluster;
      for (const auto& c : p.cluster) cluster += (cluster.empty() ? "" : ", ") + c;
      t += fmt::format("  {:<20} {} in the cluster {}; from {} ({} frames): tip spread {:.1f} mm, probe fit RMS {:.1f} mm, "
                       "cluster fit RMS {:.1f} mm; reconstructed in {} of {} static-trial frames\n",
                       p.landmark, vec_mm(p.fit.in_cluster), cluster, p.trial, p.fit.frames, p.fit.spread_m * 1e3,
                       p.fit.probe_rms_m * 1e3, p.fit.cluster_rms_m * 1e3, p.static_frames, p.static_total);
    }
    t += "\n";
  }
  t += "scale factors:\n";
  if (!scaled) t += "  none: --no-scale keeps the model's size\n";
  for (const auto& s : r.scales) {
    if (!scaled) break;
    if (s.pairs.empty()) {
      t += fmt::format("  {:<18} not measured (the static trial lacks its markers; see the warnings)\n", s.rule);
      continue;
    }
    t += fmt::format("  {:<18} {:.4f}  ({} joint(s))\n", s.rule, s.factor, s.covers);
    for (const auto& p : s.pairs)
      t += fmt::format("      {} - {}: model {:.1f} mm, measured {:.1f} mm\n", p.a, p.b, p.model_m * 1e3, p.measured_m * 1e3);
  }
  if (scaled && r.scales.empty()) t += "  (none: the marker set has no scaling rules)\n";
  t += fmt::format("\nmarker error on the static frames (markers the model had Sites for): before RMS {:.1f} mm, max {:.1f} mm; "
                   "after RMS {:.1f} mm, max {:.1f} mm\nevery marker after calibration: RMS {:.1f} mm, max {:.1f} mm\n",
                   r.before_rms_m * 1e3, r.before_max_m * 1e3, r.after_rms_m * 1e3, r.after_max_m * 1e3,
                   r.after_all_rms_m * 1e3, r.after_all_max_m * 1e3);
  t += "  marker                 before rms/max (mm)   after rms/max (mm)\n";
  for (const auto& m : r.residuals)
    t += fmt::format("  {:<22} {:>19}   {}\n", m.marker,
                     m.before_known ? fmt::format("{:.1f} / {:.1f}", m.before_rms_m * 1e3, m.before_max_m * 1e3) : "(no Site)",
                     m.frames == 0 ? std::string("(not seen)") : fmt::format("{:>8.1f} / {:<6.1f}", m.after_rms_m * 1e3, m.after_max_m * 1e3));
  if (!r.sites.empty()) {
    t += "\nSites placed from the static trial (model space at rest, mm):\n";
    for (const auto& s : r.sites)
      t += fmt::format("  {:<28} on {:<20} {} {}{}\n", s.site, s.joint, vec_mm(s.placed),
                       s.created ? "created" : fmt::format("moved {:.1f} mm", (s.placed - s.scaled).norm() * 1e3),
                       fmt::format(", spread {:.1f} mm", s.spread_m * 1e3));
  }
  for (const auto& f : r.functional) {
    if (f.fit == "axis")
      t += fmt::format("\nfunctional {} axis from {} ({} frames, in the {} frame posed by {}): direction ({:.3f}, {:.3f}, "
                       "{:.3f}), swept {:.0f} deg; centre moved onto it {} mm, {:.1f} mm from the scaled estimate, circle fit "
                       "RMS {:.2f} mm; the joint's DOF axis {} turned {:.1f} deg onto it (the joint's limitOrientation)\n",
                       f.joint, f.trial, f.frames, f.frame_joint, f.frame_method == "cluster" ? "its markers" : "IK",
                       f.axis.x(), f.axis.y(), f.axis.z(), f.swept_rad * 180.0 / std::numbers::pi, vec_mm(f.center),
                       (f.center - f.scaled_center).norm() * 1e3, f.fit_rms_m * 1e3, f.dof_axis,
                       f.axis_turned_rad * 180.0 / std::numbers::pi);
    else
      t += fmt::format("\nfunctional {} from {} ({} frames, in the {} frame posed by {}): centre {} mm, {:.1f} mm from the "
                       "scaled estimate, fit RMS {:.2f} mm\n",
                       f.joint, f.trial, f.frames, f.frame_joint, f.frame_method == "cluster" ? "its markers" : "IK",
                       vec_mm(f.center), (f.center - f.scaled_center).norm() * 1e3, f.fit_rms_m * 1e3);
  }
  // The shoulder complex and arms joint by joint (the point of rameno); the rest as a count (the
  // JSON report lists every joint).
  t += "\njoint centres moved (mm; model space at rest):\n";
  std::size_t others = 0;
  for (const auto& m : r.joints) {
    const bool arm = m.joint.find("sternoclavicular") != std::string::npos ||
                     m.joint.find("acromioclavicular") != std::string::npos || m.joint.ends_with("_shoulder") ||
                     m.joint.ends_with("_elbow") || m.joint.ends_with("_wrist") || m.how != "scaled";
    if (!arm) {
      ++others;
      continue;
    }
    t += fmt::format("  {:<22} {:>6.1f}  {} -> {}  {}\n", m.joint, m.distance_m() * 1e3, vec_mm(m.before), vec_mm(m.after), m.how);
  }
  if (others > 0) t += fmt::format("  and {} other joint(s) moved by the scaling (listed in the JSON report)\n", others);
  if (r.joints.empty()) t += "  none\n";
  if (with_warnings)
    for (const auto& w : r.warnings) t += "warning: " + w + "\n";
  return t;
}

void run(const CalibrateArgs& a) {
  namespace fs = std::filesystem;
  if (fs::path(a.output).extension() != ".x3d") throw UsageError("-o must name an H-Anim X3D file, e.g. subject.x3d");
  const io::MarkerFileOptions fopt = marker_file_options(false, false, a.axes);
  ik::CalibrationOptions opt;
  if (!a.frames.empty()) {
    std::string why;
    opt.frames = ik::FrameSelection::parse(a.frames, &why);
    if (!opt.frames) throw UsageError("--frames: " + why);
  }
  opt.scale = !a.no_scale;
  opt.place_markers = !a.no_place;

  const std::string model_path = resolve_model_path(a.model);
  const std::string set_path = resolve_markerset_path(a.markers);
  const model::Skeleton base = load_model(model_path, a.quiet);
  std::vector<Warning> warnings;
  auto set = io::load_marker_set(set_path, &warnings);
  if (!set.ok()) throw Failure(set.error().to_string());
  if (!a.quiet) print_warnings(warnings);
  mocap::MarkerTrial trial = load_trial(a.trial, fopt, a.quiet);
  std::vector<std::string> inputs{a.trial, model_path, set_path};
  const std::vector<Probed> probed = add_probed_landmarks(a.probing, *set, trial, fopt, a.quiet, inputs);

  std::vector<mocap::MarkerTrial> ftrials;
  std::vector<ik::FunctionalTrial> functional;
  ftrials.reserve(a.functional.size());
  for (const auto& spec : a.functional) {
    std::string path;
    ik::FunctionalTrial f = parse_functional(spec, path);
    ftrials.push_back(load_trial(path, fopt, a.quiet));
    inputs.push_back(path);
    functional.push_back(f);
  }
  for (std::size_t i = 0; i < functional.size(); ++i) functional[i].trial = &ftrials[i];

  ik::CalibrationResult res;
  try {
    res = ik::calibrate(base, *set, trial, functional, opt);
  } catch (const std::invalid_argument& e) {
    throw Failure(e.what());
  }
  // A probed landmark far from its Site even after calibration was most likely probed in another
  // trial than the one named (the pointer touched a different landmark).
  for (const auto& p : probed)
    for (const auto& m : res.residuals)
      if (m.marker == p.landmark && m.frames > 0 && m.after_rms_m > 0.05)
        res.warnings.push_back(fmt::format("probed landmark {} is {:.0f} mm from its Site {} after calibration: check that {} "
                                           "probes {}",
                                           p.landmark, m.after_rms_m * 1e3, m.site, p.trial, p.landmark));
  if (a.no_scale && a.no_place && functional.empty())
    res.warnings.push_back("--no-scale --no-place and no functional trial: the subject model is the input model; the "
                           "report evaluates how it fits the static trial");
  const std::string stem = (fs::path(a.output).parent_path() / fs::path(a.output).stem()).string();
  const std::string json_path = stem + ".calibration.json", text_path = stem + ".calibration.txt";
  std::error_code ec;
  if (const fs::path dir = fs::path(a.output).parent_path(); !dir.empty()) fs::create_directories(dir, ec);
  if (auto e = io::write_hanim_x3d(a.output, res.subject, {}, inputs); !e) throw_error(e.error());
  const nlohmann::json settings = {{"static_trial", a.trial}, {"model", model_path}, {"markers", set_path},
                                   {"functional", a.functional}, {"probing", a.probing}, {"frames", a.frames.empty() ? ":" : a.frames},
                                   {"scale", opt.scale}, {"place_markers", opt.place_markers}};
  if (auto e = io::write_file_atomic(json_path, report_json(res, probed, settings).dump(2) + "\n", inputs); !e) throw_error(e.error());
  const std::string text = report_text(res, probed, a.output, opt.scale);
  if (auto e = io::write_file_atomic(text_path, text, inputs); !e) throw_error(e.error());
  if (!a.quiet) {
    std::cout << report_text(res, probed, a.output, opt.scale, /*with_warnings=*/false)
              << fmt::format("wrote {}, {}, {}\n", a.output, json_path, text_path);
    for (const auto& w : res.warnings) std::cerr << "rameno: warning: " << w << "\n";
  }
}

const bool registered = register_command(Command{
    "calibrate", "Scale the humanoid to a subject from a static trial, place its markers, fit joint centres",
    [](CLI::App& sub) -> std::function<void()> {
      auto a = std::make_shared<CalibrateArgs>();
      sub.add_option("STATIC_TRIAL", a->trial, "Static trial (the subject standing or sitting still): .tsv, .trc or .c3d")
          ->required();
      sub.add_option("--model", a->model, "H-Anim model to calibrate, or \"default\"")->capture_default_str();
      sub.add_option("--markers", a->markers,
                     "Marker set with \"scaling\" rules and technical markers' \"segment\" (docs/MARKERSETS.md), or a "
                     "bundled set: thesis, isb, thesis-scapula, ktk-wheelchair")
          ->capture_default_str();
      sub.add_option("--functional", a->functional,
                     "Functional trial TRIAL[:JOINT[:FRAME_JOINT]] (default joint r_shoulder, frame its parent): the "
                     "joint centre by a sphere fit, or for an elbow (TRIAL:r_elbow, a flexion trial) the flexion axis "
                     "by an axis fit and the centre moved onto it; may be repeated");
      sub.add_option("--probing", a->probing,
                     "Probing trial TRIAL:LANDMARK[:PROBE]: a pointer (the set's \"probes\") touches LANDMARK, a marker "
                     "of the set with a \"cluster\"; the tip, expressed in the cluster, becomes a virtual marker of the "
                     "static trial (scaling, posture); may be repeated");
      sub.add_option("--frames", a->frames, "Static frames start:stop[:step], inclusive, numbered as the file numbers them (TSV/TRC frame column; C3D from its first frame, usually 1); default all; at most 60 of them, evenly spaced, are used");
      sub.add_option("--axes", a->axes, "Lab axes as model x,y,z, e.g. x,z,-y (default: the format's)");
      sub.add_flag("--no-scale", a->no_scale, "Keep the model's size; only place markers (and fit joint centres)");
      sub.add_flag("--no-place", a->no_place, "Keep every Site where the (scaled) model has it");
      sub.add_flag("--quiet", a->quiet, "Print nothing but errors");
      sub.add_option("-o,--output", a->output,
                     "Subject model to write, SUBJECT.x3d; SUBJECT.calibration.json and .txt go next to it")
          ->required();
      return [a] { run(*a); };
    }});

}  // namespace
}  // namespace rameno::cli
