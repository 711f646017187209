#pragma once
/// \file
/// Euler angles in all 12 axis sequences (thesis §3.2, SPEC §6), about the coordinate axes or about
/// the axes of an arbitrary right-handed orthonormal frame (an anatomical joint frame, SPEC §7).
///
/// Conventions (column vectors, radians; pinned by tests/math/euler_test.cpp):
///  - A sequence names three axes a1 a2 a3 (e.g. "xzy"); consecutive axes differ. Six are
///    Tait–Bryan (all three distinct: xyz xzy yxz yzx zxy zyx), six proper Euler (a1 = a3: xyx xzx
///    yxy yzy zxz zyz).
///  - Intrinsic (default): each rotation turns about the axes already rotated by the previous ones,
///        R = R_a1(θ1) · R_a2(θ2) · R_a3(θ3).
///    Read in the moving frame: θ1 first, then θ2 about the once-rotated a2, then θ3 about the
///    twice-rotated a3 — the joint model of SPEC §7 / thesis §8.1.1 (axial rotation, then the
///    first swing, then "the second swing rotates the already rotated segment").
///  - Extrinsic: each rotation turns about the fixed parent axes, θ1 first,
///        R = R_a3(θ3) · R_a2(θ2) · R_a1(θ1),
///    so extrinsic (a1 a2 a3; θ1 θ2 θ3) equals intrinsic (a3 a2 a1; θ3 θ2 θ1).
///  - About a frame B (columns = the frame's x, y, z axes in parent space), R = B · R_seq(θ) · Bᵀ:
///    the same rotations about B's axes instead of the parent's coordinate axes. R is the joint
///    rotation in parent space.
///  - The thesis prints the transposed, row-vector matrices; its eq. 3.17 ("xyz", yaw φ, pitch θ,
///    roll ψ) is the transpose of intrinsic zyx (φ, θ, ψ) here.
///
/// Decomposition returns the principal solution: θ1, θ3 in (−π, π]; θ2 in [−π/2, π/2] for
/// Tait–Bryan, in [0, π] for proper Euler. At gimbal lock (cos θ2 = 0 for Tait–Bryan, sin θ2 = 0 for
/// proper, within kGimbalLockThreshold) only θ1 ± θ3 is defined: θ3 is set to 0 and the whole
/// rotation about the locked axis goes into θ1. Every output is finite for a finite rotation
/// (atan2 throughout, no clamped asin/acos needed) and recomposes to the input: to rounding away
/// from lock, within about kGimbalLockThreshold at lock.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace rameno::math {

/// A coordinate axis of a frame.
enum class Axis : std::uint8_t { X = 0, Y = 1, Z = 2 };

/// 'x', 'y' or 'z'.
[[nodiscard]] constexpr char axis_letter(Axis a) noexcept { return static_cast<char>('x' + static_cast<int>(a)); }

/// 0, 1 or 2 for the axis letter 'x', 'y' or 'z'; -1 for any other character.
[[nodiscard]] constexpr int axis_index(char c) noexcept { return c == 'x' ? 0 : c == 'y' ? 1 : c == 'z' ? 2 : -1; }

/// An Euler axis sequence: three axes, consecutive ones different.
class EulerSequence {
 public:
  /// Throws std::invalid_argument when two consecutive axes are equal (in a constant expression
  /// this is a compile error).
  constexpr EulerSequence(Axis first, Axis second, Axis third) : axes_{first, second, third} {
    if (first == second || second == third) {
      throw std::invalid_argument("rameno::math::EulerSequence: consecutive axes must differ");
    }
  }

  /// Axis of rotation i (0, 1, 2 in order of the sequence).
  [[nodiscard]] constexpr Axis operator[](std::size_t i) const { return axes_.at(i); }
  /// Index 0, 1, 2 (x, y, z) of axis i.
  [[nodiscard]] constexpr int index(std::size_t i) const { return static_cast<int>(axes_.at(i)); }
  /// First and third axes equal (xyx, zxz, ...).
  [[nodiscard]] constexpr bool is_proper() const noexcept { return axes_[0] == axes_[2]; }
  /// All three axes distinct (xyz, xzy, ...).
  [[nodiscard]] constexpr bool is_tait_bryan() const noexcept { return !is_proper(); }
  /// The sequence read backwards (xzy -> yzx).
  [[nodiscard]] constexpr EulerSequence reversed() const { return {axes_[2], axes_[1], axes_[0]}; }
  /// Lower-case name, e.g. "xzy".
  [[nodiscard]] std::string name() const {
    return {axis_letter(axes_[0]), axis_letter(axes_[1]), axis_letter(axes_[2])};
  }

  friend constexpr bool operator==(const EulerSequence&, const EulerSequence&) = default;

 private:
  std::array<Axis, 3> axes_;
};

inline constexpr EulerSequence kXYZ{Axis::X, Axis::Y, Axis::Z};
inline constexpr EulerSequence kXZY{Axis::X, Axis::Z, Axis::Y};
inline constexpr EulerSequence kYXZ{Axis::Y, Axis::X, Axis::Z};
inline constexpr EulerSequence kYZX{Axis::Y, Axis::Z, Axis::X};
inline constexpr EulerSequence kZXY{Axis::Z, Axis::X, Axis::Y};
inline constexpr EulerSequence kZYX{Axis::Z, Axis::Y, Axis::X};
inline constexpr EulerSequence kXYX{Axis::X, Axis::Y, Axis::X};
inline constexpr EulerSequence kXZX{Axis::X, Axis::Z, Axis::X};
inline constexpr EulerSequence kYXY{Axis::Y, Axis::X, Axis::Y};
inline constexpr EulerSequence kYZY{Axis::Y, Axis::Z, Axis::Y};
inline constexpr EulerSequence kZXZ{Axis::Z, Axis::X, Axis::Z};
inline constexpr EulerSequence kZYZ{Axis::Z, Axis::Y, Axis::Z};

/// The 12 sequences: 6 Tait–Bryan, then 6 proper Euler.
inline constexpr std::array<EulerSequence, 12> kAllEulerSequences{kXYZ, kXZY, kYXZ, kYZX, kZXY, kZYX,
                                                                  kXYX, kXZX, kYXY, kYZY, kZXZ, kZYZ};

/// Parses a sequence name: three letters from x, y, z, case-insensitive ("xzy", "ZYX"), surrounding
/// whitespace ignored. Anything else ("xxy", "xy", "abc") gives std::nullopt and, where given,
/// *why says what is wrong and *offset is the 0-based byte offset of the offending character in
/// `text` (for a ParseError built by the reader that knows the file and line).
[[nodiscard]] std::optional<EulerSequence> parse_euler_sequence(std::string_view text, std::string* why = nullptr,
                                                                std::size_t* offset = nullptr);

/// Whether each rotation turns about the moving (already rotated) axes or the fixed parent axes.
enum class EulerConvention : std::uint8_t { Intrinsic, Extrinsic };

/// Gimbal lock is declared when |cos θ2| (Tait–Bryan) or |sin θ2| (proper) of the rotation is
/// below this; setting θ3 = 0 then changes the recomposed matrix by at most about this much.
inline constexpr double kGimbalLockThreshold = 1e-12;

/// Rotation matrix (parent space) of Euler angles θ (rad, in sequence order) about the coordinate
/// axes.
[[nodiscard]] Eigen::Matrix3d euler_compose(EulerSequence sequence, const Eigen::Vector3d& angles,
                                            EulerConvention convention = EulerConvention::Intrinsic);

/// The same rotation as a unit quaternion (product of the three axis quaternions).
[[nodiscard]] Eigen::Quaterniond euler_compose_quat(EulerSequence sequence, const Eigen::Vector3d& angles,
                                                    EulerConvention convention = EulerConvention::Intrinsic);

/// Principal Euler angles (rad) of a rotation matrix about the coordinate axes (see the file
/// comment for ranges and gimbal lock). Throws std::invalid_argument if `rotation` is not finite.
[[nodiscard]] Eigen::Vector3d euler_decompose(EulerSequence sequence, const Eigen::Matrix3d& rotation,
                                              EulerConvention convention = EulerConvention::Intrinsic);

/// Rotation (parent space) of Euler angles about the axes of `basis`: B · R_seq(θ) · Bᵀ. `basis`
/// must be right-handed orthonormal within 1e-9 (see EulerFrame), else std::invalid_argument.
[[nodiscard]] Eigen::Matrix3d euler_compose(EulerSequence sequence, const Eigen::Vector3d& angles,
                                            const Eigen::Matrix3d& basis,
                                            EulerConvention convention = EulerConvention::Intrinsic);

/// Principal Euler angles about the axes of `basis` of a rotation R given in parent space, i.e. of
/// Bᵀ · R · B. Same requirements as above.
[[nodiscard]] Eigen::Vector3d euler_decompose(EulerSequence sequence, const Eigen::Matrix3d& rotation,
                                              const Eigen::Matrix3d& basis,
                                              EulerConvention convention = EulerConvention::Intrinsic);

/// The second solution of the same rotation: (θ1 + π, π − θ2, θ3 + π) for Tait–Bryan,
/// (θ1 + π, −θ2, θ3 + π) for proper Euler, each wrapped into (−π, π]. Valid for both conventions
/// and any basis. From a principal solution it gives the one with θ2 outside the principal range
/// (needed when a limit range is shifted by 180°, the second-swing flip of SPEC §7).
[[nodiscard]] Eigen::Vector3d euler_alternative(EulerSequence sequence, const Eigen::Vector3d& angles);

/// Of the two solutions equivalent to `angles` (itself and euler_alternative), each angle shifted by
/// a multiple of 2π, the one nearest to `reference` (Euclidean in angle space): continuous Euler
/// curves for animation and warm-started solvers. Not defined more finely at gimbal lock, where a
/// continuum of solutions exists.
[[nodiscard]] Eigen::Vector3d euler_closest(EulerSequence sequence, const Eigen::Vector3d& angles,
                                            const Eigen::Vector3d& reference);

/// Angular distance (rad, in [0, π/2]) of a middle angle θ2 from the gimbal-lock configurations of
/// the sequence (θ2 = ±π/2 for Tait–Bryan, 0 or π for proper Euler).
[[nodiscard]] double gimbal_lock_margin(EulerSequence sequence, double middle_angle);

/// True when `basis` is a right-handed orthonormal matrix within `tolerance` (max-abs entry of
/// BᵀB − I, and det B > 0).
[[nodiscard]] bool is_right_handed_orthonormal(const Eigen::Matrix3d& basis, double tolerance = 1e-9);

/// Euler angles about the axes of one frame: an anatomical joint frame (SPEC §7) is an EulerFrame
/// with the joint's axis basis and sequence (e.g. xzy for SC and AC, yzx for GH, intrinsic).
/// Immutable; cheap to copy.
class EulerFrame {
 public:
  /// `basis` columns are the frame's x, y, z axes in parent space; it must be right-handed and
  /// orthonormal within 1e-9, else std::invalid_argument (run `orthonormalize` on a frame
  /// estimated from noisy points first).
  explicit EulerFrame(EulerSequence sequence, const Eigen::Matrix3d& basis = Eigen::Matrix3d::Identity(),
                      EulerConvention convention = EulerConvention::Intrinsic);

  [[nodiscard]] EulerSequence sequence() const noexcept { return sequence_; }
  [[nodiscard]] EulerConvention convention() const noexcept { return convention_; }
  /// Columns: the frame's x, y, z axes in parent space.
  [[nodiscard]] const Eigen::Matrix3d& basis() const noexcept { return basis_; }

  /// Joint rotation in parent space for angles θ (rad, in sequence order).
  [[nodiscard]] Eigen::Matrix3d compose(const Eigen::Vector3d& angles) const;
  [[nodiscard]] Eigen::Quaterniond compose_quat(const Eigen::Vector3d& angles) const;

  /// Principal angles of a joint rotation given in parent space.
  [[nodiscard]] Eigen::Vector3d decompose(const Eigen::Matrix3d& rotation) const;
  [[nodiscard]] Eigen::Vector3d decompose(const Eigen::Quaterniond& rotation) const;

  /// Unit axis (parent space) of DOF i at the rest pose: the basis column of the i-th sequence axis.
  [[nodiscard]] Eigen::Vector3d rest_axis(std::size_t i) const;

  /// Unit axes (parent space) of the three DOFs at angles θ, as columns: the angular velocity of the
  /// joint in parent space is dof_axes(θ) · dθ/dt (thesis §4.3.1, Jacobian columns of a 3-DOF
  /// joint). Intrinsic: b1, R1·b2, R1·R2·b3; extrinsic: R3·R2·b1, R3·b2, b3 (R_i the i-th factor).
  [[nodiscard]] Eigen::Matrix3d dof_axes(const Eigen::Vector3d& angles) const;

 private:
  EulerSequence sequence_;
  Eigen::Matrix3d basis_;
  EulerConvention convention_;
  bool identity_basis_;
};

}  // namespace rameno::math
