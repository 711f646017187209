#pragma once
/// \file
/// The solved model as a playable animation (thesis §2.2.5 "VRML", §7.2.3; SPEC §13): the H-Anim
/// humanoid with a stick figure to look at, and its motion as keyframe interpolators, written as
/// X3D 4.0 XML (.x3d) or VRML97 (.wrl, H-Anim 1.1 PROTOs declared in the file).
///
/// Animation with interpolators (both encodings): one TimeSensor whose cycleInterval is the
/// motion's duration (looping), one PositionInterpolator on the root joint's translation, one
/// OrientationInterpolator (axis–angle keyValues) per moving joint, keys in [0, 1] (the frame's time
/// fraction), and the ROUTEs clock → set_fraction → value_changed → joint. Keys are reduced by
/// Douglas–Peucker (model/animation.hpp) when thresholds are given; the browser's linear / spherical
/// interpolation then reproduces every solved frame within them. The placement of the figure is
/// folded into the root joint (Keyframes), so the Humanoid node itself stays at rest.
///
/// X3D 4 alternative (X3dAnimation::hanim_motion): one HAnimMotion in the humanoid's `motions`
/// field with BVH-style channels — the root "6 Xposition Yposition Zposition Zrotation Xrotation
/// Yrotation" (the root joint's translation in metres), every other moving joint "3 Zrotation
/// Xrotation Yrotation", angles in degrees, R = Rz·Rx·Ry (channel order) — one value row per frame,
/// frameDuration the mean time step (HAnimMotion assumes evenly spaced frames), loop on. It needs
/// the HAnim component at level 2 and joint names without white space, and since it finds joints
/// by name and browsers look the root up as `humanoid_root`, the joints of such a file carry their
/// ISO 19774 (H-Anim 2.0) names (model/names.hpp; io::read_hanim accepts either).
///
/// What is drawn: a stick figure (a sphere at each joint centre and a cylinder from each joint to
/// each child, carried by the parent's first Segment; a joint without a Segment gets an unnamed one
/// to hold it), optional spheres on chosen Sites (inside the HAnimSite, so they move with it) with
/// the highlighted ones — the scapula landmarks TS, AI, AA, which no marker tracks and which show
/// whether the scapula stays anatomical (thesis §9.3) — larger and red; optionally the measured
/// markers as yellow spheres moved by their own PositionInterpolators (gaps skipped). A light
/// Background; two Viewpoints look at the subject from the front and from its right, 3.6 m away.
///
/// Names: DEF names are `<def_prefix><name>` as io::format_hanim_x3d makes them, animation nodes
/// `rameno_…`. Joint centres, Site translations, limits and stiffness are written as the model
/// writer writes them, so io::read_hanim reads the skeleton back unchanged (plus the unnamed
/// geometry Segments, if any were added).

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "rameno/model/animation.hpp"
#include "rameno/model/motion.hpp"
#include "rameno/model/skeleton.hpp"

namespace rameno::io {

enum class X3dAnimation {
  interpolators,  ///< TimeSensor, PositionInterpolator, OrientationInterpolators, ROUTEs
  hanim_motion,   ///< one X3D 4 HAnimMotion with BVH-style channels (X3D only)
};

struct MotionSceneOptions {
  model::KeyReduction reduction;
  X3dAnimation animation = X3dAnimation::interpolators;
  /// Sites drawn as small blue spheres (names; unknown names are ignored).
  std::vector<std::string> site_spheres;
  /// Sites drawn larger and red (the scapula landmarks); also drawn when not in site_spheres.
  std::vector<std::string> highlighted_sites;
  bool measured_markers = true;  ///< the motion's markers, animated
  bool stick_figure = true;
  std::string title;             ///< X3D meta title / VRML WorldInfo
  std::string def_prefix = "hanim_";
  double joint_radius_m = 0.012, bone_radius_m = 0.007, site_radius_m = 0.010, highlight_radius_m = 0.016,
         marker_radius_m = 0.011;
};

struct MotionSceneReport {
  model::ReductionStats position, rotation;  ///< keys kept (interpolators; HAnimMotion keeps every frame)
  std::size_t interpolators = 0, routes = 0;
};

/// X3D 4.0 XML. Throws std::invalid_argument when the motion does not fit the skeleton, the
/// skeleton cannot be written (io::hanim_unwritable_reason), or hanim_motion is asked for with a
/// joint name holding white space.
[[nodiscard]] std::string format_motion_x3d(const model::Skeleton& skeleton, const model::Motion& motion,
                                            const MotionSceneOptions& options = {},
                                            MotionSceneReport* report = nullptr);

/// VRML97 (`#VRML V2.0 utf8`) with the H-Anim 1.1 PROTOs Humanoid, Joint, Segment, Site declared
/// in the file; always interpolators. Same exceptions.
[[nodiscard]] std::string format_motion_vrml(const model::Skeleton& skeleton, const model::Motion& motion,
                                             const MotionSceneOptions& options = {},
                                             MotionSceneReport* report = nullptr);

/// The scapular landmarks the skeleton has, of r_/l_ trigonum_spinae (TS), angulus_inferior (AI)
/// and angulus_acromialis (AA), in that order, right side first.
[[nodiscard]] std::vector<std::string> scapula_sites(const model::Skeleton& skeleton);

}  // namespace rameno::io
