#pragma once
/// \file
/// Rotation representations of thesis §3 (matrix §3.1, axis–angle §3.3, unit quaternion §3.4) as
/// thin helpers over Eigen's own types — Eigen::Matrix3d, Eigen::AngleAxisd, Eigen::Quaterniond —
/// which rameno uses directly and does not wrap.
///
/// Conventions (pinned by tests/math/rotation_test.cpp):
///  - Column vectors: a rotation R maps a vector v (in the rotated frame's parent space) to R·v.
///    The thesis writes the transposed, row-vector matrices (eqs. 3.10–3.16).
///  - Quaternion product and conjugate are Eigen's `operator*` and `conjugate()`, i.e. Hamilton's
///    product (eq. 3.24); a point p is rotated as q p q̄ (eq. 3.30), which is Eigen's `q * p`;
///    q2·q1 applies q1 first (eq. 3.31).
///  - Eigen stores quaternion coefficients as (x, y, z, w) in `coeffs()` but its 4-argument
///    constructor takes (w, x, y, z); use `quat_from_wxyz` / `quat_to_wxyz` at file boundaries.
///  - Angles in radians; axes are unit vectors expressed in the frame the rotation acts in.
///  - Functions taking a quaternion accept any non-zero quaternion and normalise it; q and −q are
///    the same rotation.
///
/// Preconditions (zero or non-finite axes, non-finite matrices) are programming errors at the API
/// boundary and throw std::invalid_argument. Text parsing (SFRotation) never throws: it returns
/// std::nullopt with a reason and a byte offset, which a reader turns into a ParseError with
/// its file, line and column (math sits below io and does not link it).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace rameno::math {

// --- axis–angle, quaternion, matrix ------------------------------------------------------------

/// Rotation by `angle` (rad) about `axis` (any non-zero length; normalised here), eq. 3.29.
/// Throws std::invalid_argument if the axis is zero or not finite, or the angle is not finite.
[[nodiscard]] Eigen::Quaterniond quat_from_axis_angle(const Eigen::Vector3d& axis, double angle);
[[nodiscard]] Eigen::Quaterniond quat_from_axis_angle(const Eigen::AngleAxisd& axis_angle);

/// Axis–angle of q with the angle in [0, π] and a unit axis; the identity gives axis (0, 0, 1) and
/// angle 0 (X3D's default SFRotation). Accurate for tiny and near-π angles (atan2 form).
[[nodiscard]] Eigen::AngleAxisd axis_angle_from_quat(const Eigen::Quaterniond& q);

/// Rotation matrix of an axis–angle (axis normalised here; same preconditions as above), eq. 3.4.
[[nodiscard]] Eigen::Matrix3d matrix_from_axis_angle(const Eigen::AngleAxisd& axis_angle);

/// Axis–angle of a rotation matrix, angle in [0, π] (as axis_angle_from_quat).
[[nodiscard]] Eigen::AngleAxisd axis_angle_from_matrix(const Eigen::Matrix3d& rotation);

/// Rotation matrix of a (normalised) quaternion.
[[nodiscard]] Eigen::Matrix3d matrix_from_quat(const Eigen::Quaterniond& q);

/// Unit quaternion of a rotation matrix, in canonical form (see `canonical`). The matrix should be
/// a rotation; a slightly non-orthonormal one gives the quaternion of a nearby rotation.
/// Throws std::invalid_argument if the matrix is not finite.
[[nodiscard]] Eigen::Quaterniond quat_from_matrix(const Eigen::Matrix3d& rotation);

/// Rotation vector (axis · angle, |v| ≤ π) of q: the logarithm map at the identity. Exact for
/// tiny angles (no 0/0).
[[nodiscard]] Eigen::Vector3d rotation_vector_from_quat(const Eigen::Quaterniond& q);

/// Unit quaternion of a rotation vector (axis · angle): the exponential map. Any finite vector;
/// the zero vector gives the identity. Throws std::invalid_argument if not finite.
[[nodiscard]] Eigen::Quaterniond quat_from_rotation_vector(const Eigen::Vector3d& rotation_vector);

/// Quaternion from scalar-first coefficients (w, x, y, z), normalised. Throws
/// std::invalid_argument if all four are zero or any is not finite.
[[nodiscard]] Eigen::Quaterniond quat_from_wxyz(const Eigen::Vector4d& wxyz);

/// Scalar-first coefficients (w, x, y, z) of q as stored (not normalised, sign kept).
[[nodiscard]] Eigen::Vector4d quat_to_wxyz(const Eigen::Quaterniond& q);

// --- quaternion helpers ------------------------------------------------------------------------

/// The representative of q's rotation with w ≥ 0, normalised. Ties at w = 0 are broken so that the
/// first non-zero of (x, y, z) is positive, making the result unique for every rotation.
[[nodiscard]] Eigen::Quaterniond canonical(const Eigen::Quaterniond& q);

/// Rotation angle of q in [0, π] (the geodesic distance from the identity on SO(3)).
[[nodiscard]] double rotation_angle(const Eigen::Quaterniond& q);

/// Angle in [0, π] of the relative rotation a⁻¹·b: the geodesic distance between two rotations on
/// SO(3). Invariant to the signs of a and b; accurate for nearly equal rotations.
[[nodiscard]] double angle_between(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);
[[nodiscard]] double angle_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

/// The minimal rotation (axis ⟂ both vectors, angle in [0, π]) that turns the direction of `from`
/// into the direction of `to`. Robust for (anti)parallel vectors: when they are antiparallel within
/// 1e-12 rad the result is the 180° rotation about a deterministic axis ⟂ `from` (the coordinate
/// axis least aligned with `from`, made orthogonal). Throws std::invalid_argument for a zero or
/// non-finite vector.
[[nodiscard]] Eigen::Quaterniond quat_from_two_vectors(const Eigen::Vector3d& from, const Eigen::Vector3d& to);

/// As above, but in the antiparallel case the 180° rotation is about `preferred_axis` made
/// orthogonal to `from` (e.g. a segment's twist-free reference direction). Falls back to the
/// deterministic axis when `preferred_axis` is (nearly) parallel to `from` or zero.
[[nodiscard]] Eigen::Quaterniond quat_from_two_vectors(const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                                                       const Eigen::Vector3d& preferred_axis);

// --- matrices ----------------------------------------------------------------------------------

/// The cross-product matrix [v]× with [v]× w = v × w.
[[nodiscard]] Eigen::Matrix3d skew(const Eigen::Vector3d& v);

/// True when RᵀR = I and det R = +1 within `tolerance` (max-abs entry of RᵀR − I; |det − 1|).
[[nodiscard]] bool is_rotation_matrix(const Eigen::Matrix3d& m, double tolerance = 1e-9);

/// The rotation nearest to `m` in the Frobenius norm (det +1, never a reflection), by SVD:
/// U·diag(1, 1, det(U Vᵀ))·Vᵀ (Kabsch/Umeyama). For m = R·S with S symmetric positive definite this
/// is exactly R (polar decomposition). Rank-deficient input gives one of several nearest rotations.
/// Throws std::invalid_argument if `m` is not finite.
[[nodiscard]] Eigen::Matrix3d orthonormalize(const Eigen::Matrix3d& m);

// --- VRML / X3D SFRotation ---------------------------------------------------------------------

/// Parses an X3D/VRML SFRotation "x y z angle" (ISO/IEC 19775-1 field type SFRotation: a
/// normalised axis, then a right-handed angle in radians): four numbers separated by whitespace;
/// commas are accepted as separators too, as VRML97 and lenient X3D readers do. The axis is
/// normalised. The angle is kept as written (it may be negative or exceed 2π). A zero axis is
/// accepted only with angle 0 (written by some exporters for the identity) and then becomes
/// (0, 0, 1). Rejected: fewer or more than four numbers, a token that is not a number, a non-finite
/// or out-of-range number, a zero axis with a non-zero angle. On rejection returns std::nullopt and,
/// where given, sets *why to a message naming the offending value and *offset to the 0-based byte
/// offset of the problem in `text` (text.size() when numbers are missing).
[[nodiscard]] std::optional<Eigen::AngleAxisd> parse_sfrotation(std::string_view text, std::string* why = nullptr,
                                                                std::size_t* offset = nullptr);

/// Formats an axis–angle as SFRotation "x y z angle" with the axis normalised and the angle in
/// radians as given. The identity (angle exactly 0, or zero axis) is written "0 0 1 0".
/// `significant_digits` 0 writes the shortest text that parses back to the same doubles; 1–17
/// rounds to that many significant digits. Throws std::invalid_argument for non-finite values or
/// significant_digits outside 0–17.
[[nodiscard]] std::string format_sfrotation(const Eigen::AngleAxisd& axis_angle, int significant_digits = 0);

/// Formats a quaternion's rotation as SFRotation (axis–angle with the angle in [0, π]).
[[nodiscard]] std::string format_sfrotation(const Eigen::Quaterniond& q, int significant_digits = 0);

}  // namespace rameno::math
