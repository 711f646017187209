#pragma once
/// \file
/// Scapulohumeral rhythm: how the clavicle and the scapula move with the humerus (SPEC §14
/// "Beyond", docs/SIMULATOR.md). Published regressions of clavicle and scapula orientation on
/// humerothoracic elevation and plane of elevation, in ISB angles (Wu et al. 2005), and the
/// humerothoracic angles themselves. Used to synthesise realistic trials (sim/simulate.hpp) and
/// to judge the realism of solved postures.
///
/// Frames: every rotation here is the orientation of a segment's ISB frame relative to the ISB
/// thorax frame (anatomy/isb_frames.hpp), as a matrix whose columns are the segment axes in thorax
/// coordinates (X forward, Y up, Z right). Right side. Angles in radians; the regressions are
/// published in degrees and converted at their boundary.
///
/// Sign conventions — the clinical ones the literature reports (Ludewig et al. 2009), each a signed
/// ISB Euler angle:
///  - humerus, ISB Y–X–Y: R = R_Y(plane of elevation) · R_X(−elevation) · R_Y(axial rotation);
///    plane 0 = abduction in the frontal plane, +90° = forward flexion, −90° = extension;
///    elevation ≥ 0; axial rotation internal positive;
///  - clavicle, ISB Y–X–Z: (α, β, γ) = (−retraction, −elevation, +posterior axial rotation);
///  - scapula, ISB Y–X–Z: (α, β, γ) = (+internal rotation, −upward rotation, +posterior tilt).

#include <Eigen/Core>
#include <optional>
#include <string_view>

#include "rameno/math/angle.hpp"

namespace rameno::anatomy {

/// Humerus relative to the thorax, ISB Y–X–Y (radians).
struct HumerothoracicAngles {
  double plane_of_elevation = 0.0;  ///< 0 = frontal-plane abduction, +π/2 = flexion, −π/2 = extension
  double elevation = 0.0;           ///< angle of the humerus from the thorax's downward axis, in [0, π]
  double axial_rotation = 0.0;      ///< internal rotation positive
};

/// R_Y(plane) · R_X(−elevation) · R_Y(axial), thorax coordinates.
[[nodiscard]] Eigen::Matrix3d humerothoracic_rotation(const HumerothoracicAngles& angles);

/// ISB Y–X–Y angles of a humerus orientation relative to the thorax, elevation in [0, π]; plane and
/// axial rotation in (−π, π]. With the arm along the thorax's axis (elevation 0) only their sum is
/// defined: it all goes into the plane. Throws std::invalid_argument for a non-finite matrix.
[[nodiscard]] HumerothoracicAngles humerothoracic_angles(const Eigen::Matrix3d& rotation);

/// Elevation and plane of elevation of the humerus from the direction of its Y axis (elbow → GH,
/// thorax coordinates; any non-zero length); axial_rotation is 0. Defined for every direction, the
/// plane being 0 when the arm hangs exactly along the thorax (where it does not matter).
[[nodiscard]] HumerothoracicAngles humerus_direction_angles(const Eigen::Vector3d& humerus_y_in_thorax);

/// Clavicle relative to the thorax (radians, clinical signs; ISB Y–X–Z = (−retraction, −elevation,
/// posterior_rotation)).
struct ClavicleAngles {
  double retraction = 0.0;          ///< lateral end backwards, about the thorax's vertical axis
  double elevation = 0.0;           ///< lateral end upwards
  double posterior_rotation = 0.0;  ///< about the clavicle's own long axis, its upper surface turning back
};

/// Scapula relative to the thorax (radians, clinical signs; ISB Y–X–Z = (internal_rotation,
/// −upward_rotation, posterior_tilt)).
struct ScapulaAngles {
  double internal_rotation = 0.0;   ///< acromion forward of the medial border (protraction on the thorax)
  double upward_rotation = 0.0;     ///< glenoid turning up, inferior angle moving laterally
  double posterior_tilt = 0.0;      ///< upper border moving backwards (negative = anterior tilt)
};

/// The shoulder girdle: clavicle and scapula relative to the thorax.
struct GirdleAngles {
  ClavicleAngles clavicle;
  ScapulaAngles scapula;
};

[[nodiscard]] Eigen::Matrix3d clavicle_rotation(const ClavicleAngles& angles);
/// Principal ISB Y–X–Z decomposition (the middle angle in [−π/2, π/2]).
[[nodiscard]] ClavicleAngles clavicle_angles(const Eigen::Matrix3d& rotation);
[[nodiscard]] Eigen::Matrix3d scapula_rotation(const ScapulaAngles& angles);
[[nodiscard]] ScapulaAngles scapula_angles(const Eigen::Matrix3d& rotation);

// --- published regressions -------------------------------------------------------------------

/// The rest posture of the Delft shoulder model that de Groot & Brand's regression takes as its
/// reference (C0 = [−28.573, 11.680, 7.482]°, S0 = [32.047, 10.669, −10.320]°, Delft Y–Z–X angles),
/// in the conventions of this file.
[[nodiscard]] GirdleAngles de_groot_brand_mean_rest();

/// de Groot & Brand (2001, Clin Biomech 16:735–743), as the Delft shoulder model uses it: five
/// linear regressions of clavicle and scapula angles on humerothoracic plane of elevation Hy and
/// elevation Hz (degrees) and on the subject's rest posture, published in the Delft convention
/// (thorax X lateral, Y up, Z backwards; Y–Z–X Euler angles) and converted here exactly (an axis
/// permutation: Delft (y, z, x) = ISB (α, −β, γ)). In clinical terms (degrees):
///   retraction        =  4.983 − 0.120 Hy + 0.242 Hz + 0.851 retraction₀
///   clavicle elev.    =  3.917 − 0.046 Hy + 0.123 Hz + 0.493 elevation₀
///   internal rotation = −1.203 + 0.140 Hy − 0.049 Hz + 0.901 internal rotation₀
///   upward rotation   =  3.095 − 0.079 Hy + 0.396 Hz + 0.414 upward rotation₀
///   posterior tilt    =  0.659 − 0.028 Hy + 0.184 Hz + 0.886 posterior tilt₀
/// The regression has no equation for the clavicle's axial rotation; as in the Delft model it is
/// the one that keeps the acromioclavicular joint nearest to its rest relation
/// (clavicle_axial_rotation_min_ac). Angles in radians.
[[nodiscard]] GirdleAngles de_groot_brand_2001(double plane_of_elevation, double elevation,
                                               const GirdleAngles& rest = de_groot_brand_mean_rest());

/// The clavicle's posterior axial rotation that brings the scapula, relative to the clavicle, as
/// close as possible (smallest rotation angle) to the relation it has at `rest`, given the
/// clavicle's retraction and elevation and the scapula's orientation (van der Helm's method in the
/// Delft shoulder model, solved here in closed form: the angle maximising the trace of the residual
/// rotation). Radians.
[[nodiscard]] double clavicle_axial_rotation_min_ac(double retraction, double elevation, const ScapulaAngles& scapula,
                                                    const GirdleAngles& rest);

/// Ludewig et al. (2009, J Bone Joint Surg Am 91:378–389), bone pins, 12 shoulders, elevation in
/// the scapular plane, at 30/60/90/120° humerothoracic elevation (degrees):
///   scapular upward rotation 15.5 / 26.0 / 34.4 / 43.5; posterior tilt −11 → +3;
///   internal rotation ≈ 38.5 (38–39); clavicle elevation 11.5 → 16.9, retraction 24.6 → 36.3,
///   posterior rotation 1.9 → 24.3.
/// Where only the end values are given here, the quantity is linear between them (the paper's full
/// scapular-plane column, which ludewig_2009_planes uses, differs from that by up to 1.6° between
/// the ends). Piecewise linear in elevation, extended linearly beyond 30° and 120° by the end
/// segments. Radians.
[[nodiscard]] GirdleAngles ludewig_2009(double elevation);

/// Ludewig et al. 2009's tables for all three planes it measured: frontal-plane abduction (plane
/// 0°), scapular-plane abduction (40°) and forward flexion (90°), each at 30/60/90/120° of
/// humerothoracic elevation (degrees, the clinical terms of this file):
///
///   |                      | frontal                  | scapular                 | flexion                  |
///   | upward rotation      | 15.6 26.5 36.5 46.4      | 15.5 26.0 34.4 43.5      | 15.1 24.4 32.9 43.3      |
///   | internal rotation    | 31.2 30.5 30.8 30.6      | 38.5 38.8 39.0 37.2      | 44.3 46.7 47.8 43.5      |
///   | posterior tilt       | −10.2 −6.1 −2.1 3.8      | −11.2 −6.8 −2.8 2.7      | −10.4 −5.7 −1.4 5.4      |
///   | clavicle elevation   | 14.3 16.8 18.1 19.5      | 11.5 14.4 15.5 16.9      | 10.1 12.0 13.5 14.5      |
///   | clavicle retraction  | 31.3 37.3 40.6 44.0      | 24.6 29.0 32.0 36.3      | 20.4 22.7 24.8 31.7      |
///   | clavicle post. rot.  | 3.1 8.6 15.8 24.8        | 1.9 8.2 15.2 24.3        | 0.0 6.6 14.1 25.0        |
///
/// Piecewise linear in elevation (extended beyond 30° and 120° by the end segments) and in the
/// plane of elevation between the three planes; beyond them (extension, horizontal adduction) the
/// end segment goes on for 30°, and around the back, from 120° to 330° (= −30°), the two ends are
/// joined linearly, so that the girdle is continuous in the plane all the way round. Radians.
[[nodiscard]] GirdleAngles ludewig_2009_planes(double plane_of_elevation, double elevation);

/// The slopes of de Groot & Brand's regression on the plane of elevation (degrees per degree), in
/// the clinical terms of this file: retraction, clavicle elevation, internal rotation, upward
/// rotation, posterior tilt.
inline constexpr double kDeGrootBrandPlaneSlopes[5] = {-0.120, -0.046, 0.140, -0.079, -0.028};

/// The scapular plane of Ludewig et al. 2009: 40° in front of the frontal plane (radians).
inline constexpr double kScapularPlane = math::deg_to_rad(40.0);

enum class RhythmModel {
  /// Ludewig 2009's bone-pin table for the dependence on elevation, which it measured in the
  /// scapular plane, and de Groot & Brand's plane slopes for the change away from that plane:
  /// published magnitudes (bone pins) and a published plane dependence. The default.
  combined,
  de_groot_brand_2001,  ///< de Groot & Brand's regression alone (plane-dependent, Delft convention converted)
  ludewig_2009,         ///< Ludewig's scapular-plane table alone; the plane of elevation is ignored
  /// Ludewig 2009's tables of the three planes (ludewig_2009_planes), the plane's part weighted by
  /// plane_weight_planes(elevation): the measured plane dependence, which is already whole at 30°.
  ludewig_planes,
};

/// "combined", "de-groot-brand" (also "dgb", "degroot"), "ludewig", "ludewig-planes"; nullopt otherwise.
[[nodiscard]] std::optional<RhythmModel> parse_rhythm_model(std::string_view name);
[[nodiscard]] std::string_view rhythm_model_name(RhythmModel model);

/// A subject's rhythm: its own rest posture (arm hanging) plus the change a published model
/// predicts between the rest arm position and the current one. Working with the change keeps the
/// girdle continuous at rest for any subject (the regressions' intercepts do not reproduce any
/// particular rest posture) and lets the subject's model keep its anatomy. The rest arm position
/// need not be at elevation 0: a model's humerus hanging vertically is a few degrees off its
/// thorax's axis when the thorax leans.
///
/// The plane of elevation is undefined with the arm at the side, where the regressions' linear
/// plane terms would still move the girdle; rameno weights the plane term by
/// plane_weight(elevation) = sin²(min(elevation, 90°)), the square of the humerus's horizontal
/// reach, so that it fades in smoothly with elevation and is the published one from 90° on. (With
/// the arm near the thorax's axis its plane sweeps through every value as the arm passes; the
/// square keeps the girdle's change there below a tenth of a degree.) The combined model adds
/// kDeGrootBrandPlaneSlopes · (plane − kScapularPlane) · plane_weight to Ludewig's table, so that
/// it is Ludewig's in the scapular plane. The plane, an angle, enters these linear terms as its
/// representative within 180° of the scapular plane (the cut, 140° behind the frontal plane,
/// points behind the body to the other side). ludewig_planes weights its plane part by
/// plane_weight_planes instead, whole from 30° as Ludewig's three planes are; with the arm near the
/// thorax's axis the girdle then moves more as the plane sweeps (internal rotation by up to 0.4° at
/// 3° of elevation, 1.2° at 5°), and its table is continuous across the cut. The clavicle's axial
/// rotation is Ludewig's where his tables are used, else (de Groot & Brand alone) the one nearest
/// the rest AC relation. Immutable.
class ShoulderRhythm {
 public:
  /// `rest`: the girdle with the arm at rest, whose humerothoracic plane and elevation (radians)
  /// are `rest_plane`, `rest_elevation`.
  ShoulderRhythm(RhythmModel model, const GirdleAngles& rest, double rest_plane = 0.0, double rest_elevation = 0.0);

  /// Girdle for a humerothoracic plane of elevation and elevation (radians; elevation clamped to
  /// [0, π]).
  [[nodiscard]] GirdleAngles operator()(double plane_of_elevation, double elevation) const;

  [[nodiscard]] static double plane_weight(double elevation);
  /// The weight of ludewig_planes' plane part: sin²(3·min(elevation, 30°)), 0 with the arm at the
  /// side, whole from 30° on, where Ludewig's three planes already differ (internal rotation by 13°).
  [[nodiscard]] static double plane_weight_planes(double elevation);
  [[nodiscard]] RhythmModel model() const { return model_; }
  [[nodiscard]] const GirdleAngles& rest() const { return rest_; }

 private:
  [[nodiscard]] GirdleAngles published(double plane_of_elevation, double elevation) const;
  RhythmModel model_;
  GirdleAngles rest_;
  double rest_plane_, rest_elevation_;
  GirdleAngles zero_;  // published(rest_plane_, rest_elevation_), which every call subtracts
};

}  // namespace rameno::anatomy
