#include "export_options.hpp"

#include <algorithm>
#include <numbers>

#include "command.hpp"

namespace rameno::cli {

void add_export_options(CLI::App& sub, ExportArgs& a) {
  sub.add_option("--format", a.formats,
                 "Outputs, comma-separated: csv (angles, residuals, summary), mot (OpenSim), x3d, wrl (VRML97), bvh, "
                 "json (for rameno view), sites (model Sites in lab axes), or all")
      ->capture_default_str();
  sub.add_option("--reduce-position", a.reduce_position_m,
                 "X3D/VRML key reduction (Douglas-Peucker): root and marker paths within this distance, metres (default: off)")
      ->check(CLI::Range(0.0, 10.0));
  sub.add_option("--reduce-rotation", a.reduce_rotation_deg,
                 "X3D/VRML key reduction: every joint rotation within this angle of the original, degrees (default: off)")
      ->check(CLI::Range(0.0, 180.0));
  sub.add_flag("--smooth{6}", a.smooth_hz,
               "Zero-lag 4th-order Butterworth on the exported rotation curves; --smooth=HZ sets the cut-off "
               "(default 6 Hz), below half the frame rate; refused before solving otherwise. The quaternions are made "
               "hemisphere-continuous before filtering. The exported files then differ from angles.csv, which stays "
               "the solver's");
  sub.add_option("--smooth-max-change", a.smooth_max_change_deg,
                 "--smooth refuses (exit 2, nothing written) when it would move any joint or root rotation by more than "
                 "this, degrees: such a change is a jump or flip of the solve, not noise")
      ->check(CLI::Range(0.0, 180.0))
      ->capture_default_str();
  sub.add_option("--show-sites", a.show_sites, "X3D/VRML spheres on model Sites: none, scapula, markers, all")
      ->capture_default_str();
  sub.add_option("--x3d-motion", a.x3d_motion, "X3D animation: interpolators, or hanim (one X3D 4 HAnimMotion)")
      ->capture_default_str();
  sub.add_option("--bvh-order", a.bvh_order, "BVH rotation channel order of every joint (e.g. zxy), or auto")
      ->capture_default_str();
  sub.add_option("--mot-names", a.mot_names,
                 "motion.mot's column names: rameno (DOF labels), or mobl-arms (the coordinates of OpenSim's MoBL-ARMS "
                 "upper-limb model where an angle is one: elv_angle, shoulder_elv, shoulder_rot, elbow_flexion)")
      ->capture_default_str();
}

report::ExportOptions export_options(const ExportArgs& a, const std::string& title) {
  report::ExportOptions o;
  std::string why;
  auto formats = report::parse_export_formats(a.formats, &why);
  if (!formats) throw UsageError("--format: " + why);
  o.formats = *formats;
  if (a.reduce_position_m >= 0.0) o.reduction.position_m = a.reduce_position_m;
  if (a.reduce_rotation_deg >= 0.0) o.reduction.rotation_rad = a.reduce_rotation_deg * std::numbers::pi / 180.0;
  if (a.smooth_hz < 0.0) throw UsageError("--smooth: the cut-off must be a positive frequency in Hz");
  if (a.smooth_hz > 0.0) o.smooth_hz = a.smooth_hz;
  o.smooth_max_change_rad = a.smooth_max_change_deg * std::numbers::pi / 180.0;
  const auto spheres = report::parse_site_spheres(a.show_sites);
  if (!spheres) throw UsageError("--show-sites must be none, scapula, markers or all, not \"" + a.show_sites + "\"");
  o.site_spheres = *spheres;
  if (a.x3d_motion == "hanim")
    o.x3d_animation = io::X3dAnimation::hanim_motion;
  else if (a.x3d_motion != "interpolators")
    throw UsageError("--x3d-motion must be interpolators or hanim, not \"" + a.x3d_motion + "\"");
  if (a.bvh_order == "auto") {
    o.bvh.auto_order = true;
  } else {
    const auto seq = math::parse_euler_sequence(a.bvh_order, &why);
    if (!seq || seq->is_proper()) throw UsageError("--bvh-order must be three different axes such as zxy, or auto");
    o.bvh.order = *seq;
  }
  const auto mot_names = io::parse_mot_names(a.mot_names);
  if (!mot_names) throw UsageError("--mot-names must be rameno or mobl-arms, not \"" + a.mot_names + "\"");
  o.mot_names = *mot_names;
  // The humerothoracic coordinates are angles-isb.csv's, of the solved motion: beside smoothed DOF
  // columns they would not be of the same motion.
  if (o.mot_names != io::MotNames::rameno && o.smooth_hz &&
      std::find(o.formats.begin(), o.formats.end(), report::ExportFormat::mot) != o.formats.end())
    throw UsageError("--mot-names " + a.mot_names +
                     " cannot be used with --smooth: its shoulder coordinates are the ISB angles of the solved motion "
                     "(angles-isb.csv), which --smooth does not filter");
  o.title = title;
  return o;
}

}  // namespace rameno::cli
