#pragma once
/// \file
/// The animation outputs of `rameno solve … --format csv,mot,x3d,wrl,bvh,json,sites` (SPEC §13,
/// docs/EXPORT.md): one call after the solve writes every chosen format into the output folder.
///
/// | format | file | contents |
/// |---|---|---|
/// | csv   | angles.csv, residuals.csv, summary.json | the solver's own record (report/solve_report.hpp; written by write_solve_outputs, not here) |
/// | mot   | motion.mot   | OpenSim coordinates, degrees (io/mot.hpp) |
/// | x3d   | motion.x3d   | X3D 4 humanoid + interpolators or HAnimMotion (io/motion_x3d.hpp) |
/// | wrl   | motion.wrl   | VRML97 H-Anim 1.1 humanoid + interpolators |
/// | bvh   | motion.bvh   | Biovision hierarchy and motion (io/bvh.hpp) |
/// | json  | motion.json  | what `rameno view` shows (report/motion_json.hpp) |
/// | sites | sites.csv    | every model Site per frame in the lab's axes, metres (io/sites_csv.hpp) |
///
/// Smoothing (smooth_hz) applies to every file written here — the animation and the .mot's DOF
/// angles (projected back from the smoothed rotations, anatomy::dof_angles_from_motion) alike — and
/// not to the solver's record (angles.csv stays what the solver found). Key reduction applies to
/// the interpolators of the X3D and VRML files only; BVH, HAnimMotion, .mot and JSON keep every
/// frame.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rameno/core/result.hpp"
#include "rameno/io/bvh.hpp"
#include "rameno/io/mot.hpp"
#include "rameno/io/motion_x3d.hpp"
#include "rameno/model/animation.hpp"
#include "rameno/report/motion_json.hpp"
#include "rameno/report/solve_report.hpp"

namespace rameno::report {

/// The motion of a solve (ik::motion_from_solution), with the measured markers the plan binds (names as in the trial, in the order of
/// plan.markers; positions of the same frames, world, NaN for gaps).
[[nodiscard]] model::Motion motion_from_solve(const SolveRecord& record);


/// motion.mot's names and extra columns for `names` (docs/EXPORT.md, "motion.mot"). For
/// io::MotNames::mobl_arms: elv_angle, shoulder_elv and shoulder_rot are angles-isb.csv's
/// humerothoracic plane of elevation, elevation and axial rotation (the same table,
/// isb_angle_table), and r_elbow.z (flexion, +z by docs/SHOULDER.md's default frames) is named
/// elbow_flexion (when the solve moves it); every other column keeps rameno's name. nullopt and
/// *why when the model lacks the ISB landmarks.
[[nodiscard]] std::optional<io::MotLayout> mot_layout(const SolveRecord& record, io::MotNames names, std::string* why = nullptr);

enum class ExportFormat { csv, mot, x3d, wrl, bvh, json, sites };

/// "csv" … "sites".
[[nodiscard]] std::string_view export_format_name(ExportFormat f);
/// The file a format writes (csv: "angles.csv", the first of its three).
[[nodiscard]] std::string_view export_file_name(ExportFormat f);

/// Parses a comma-separated list ("csv,x3d,bvh"; blanks around names allowed, case-insensitive,
/// "all" for every format). nullopt and *why for an unknown or empty name.
[[nodiscard]] std::optional<std::vector<ExportFormat>> parse_export_formats(std::string_view text, std::string* why = nullptr);

/// Which model Sites the X3D and VRML files draw as spheres (the scapula landmarks always stand
/// out in red when drawn).
enum class SiteSpheres {
  none,
  scapula,  ///< TS, AI, AA (io::scapula_sites)
  markers,  ///< the scapula landmarks and the Sites of the solve's markers (default)
  all,      ///< every Site
};
[[nodiscard]] std::optional<SiteSpheres> parse_site_spheres(std::string_view text);

/// `--smooth-max-change`'s default, degrees.
inline constexpr double kDefaultSmoothMaxChangeDeg = 10.0;

struct ExportOptions {
  std::vector<ExportFormat> formats;
  model::KeyReduction reduction;          ///< X3D / VRML interpolators
  std::optional<double> smooth_hz;        ///< zero-lag low-pass cut-off (io::smooth_motion)
  /// The most the smoothing may move any joint or root rotation (rad): beyond it write_exports
  /// refuses (an argument error naming the joint, the frame and the change) and writes nothing;
  /// such a change is a flip or a jump of the solve, not noise (`--smooth-max-change`).
  double smooth_max_change_rad = kDefaultSmoothMaxChangeDeg * 3.14159265358979323846 / 180.0;
  SiteSpheres site_spheres = SiteSpheres::markers;
  bool measured_markers = true;           ///< X3D / VRML: the measured markers, animated
  io::X3dAnimation x3d_animation = io::X3dAnimation::interpolators;
  io::BvhWriteOptions bvh;
  std::string title;                      ///< for the X3D/VRML title and the viewer
  /// The solve's settings that motion.json's summary names (the viewer's header).
  MotionJsonSettings viewer_settings;
  /// motion.mot's column names (io::MotNames): rameno's own, or an OpenSim model's coordinates.
  io::MotNames mot_names = io::MotNames::rameno;
};

struct ExportedFile {
  std::string path;
  std::uintmax_t bytes = 0;
};

struct ExportReport {
  std::vector<ExportedFile> files;
  std::optional<model::SmoothingReport> smoothing;
  std::optional<io::MotionSceneReport> scene;  ///< of the first X3D/VRML file written
  /// A few lines for people: what was written, its size, the key reduction, the smoothing.
  [[nodiscard]] std::string summary() const;
};

/// Writes every chosen format except csv into `outdir` (created when missing), atomically, never
/// over a path in `inputs`. Fails for a bad smoothing cut-off (an argument error) or a file that
/// cannot be written.
Result<void> write_exports(const std::string& outdir, const SolveRecord& record, const ExportOptions& options,
                           const std::vector<std::string>& inputs = {}, ExportReport* report = nullptr);

}  // namespace rameno::report
