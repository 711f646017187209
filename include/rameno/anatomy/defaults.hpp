#pragma once
/// \file
/// Default joint models for the joints the shoulder model (anatomy/shoulder.hpp) or a joint
/// description (anatomy/joint_model.hpp) does not describe: elbow, wrist, hand, spine, hips, legs…
///
/// Frames follow the ISB recommendations (Wu et al. 2002 for the spine, hip and ankle, 2005 for
/// the elbow and wrist), taken at the rest pose of SPEC §2 where the segments' anatomical axes are
/// the model's: ISB X anterior = model +Z, ISB Y superior = model +Y, ISB Z to the subject's right =
/// model −X. So the right side and the midline use columns (+Z, +Y, −X) of model space. The left
/// side uses the mirror image −M B (M = diag(−1, 1, 1)), right-handed again, so that every angle
/// has the same anatomical meaning and sign on both sides (at rest its x points backward, y down,
/// z to the right). The sequence is the ISB joint coordinate system Z (flexion/extension, fixed
/// in the parent), X (floating axis: ab/adduction, lateral bending, carrying angle), Y (axial, in
/// the segment): in DofModel order (innermost first) "yxz", which is intrinsic Z–X–Y, axial
/// rotation applied first as the thesis requires (§8.1.1).
///
/// With the right-hand rule about these axes: elbow, wrist, hip and ankle (dorsi)flexion are
/// positive about z; knee flexion is negative (the shank swings backward); spine and neck extension
/// are positive; bending to the right is positive about x; axial rotation turning the front of the
/// segment towards its medial side (internal rotation of a limb; the trunk turning left) is
/// positive about y.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "rameno/anatomy/dof_model.hpp"
#include "rameno/model/skeleton.hpp"

namespace rameno::anatomy {

/// Static stiffness of each vertebral DOF. CCD visits the DOFs nearest the end effector first and
/// would put a whole spine bend into the top vertebra (§9.2.2); a factor well below 1 on every
/// vertebra makes each pass move each one a little, so the bend spreads over the column.
inline constexpr double kVertebraStaticStiffness = 0.1;

/// True for the H-Anim vertebral joints vl1–vl5, vt1–vt12, vc1–vc7.
bool is_vertebra(const std::string& joint_name);

/// Body side of a joint or Site by its H-Anim name prefix ("l_…", "r_…"; both H-Anim versions).
enum class Side : std::uint8_t { left, right, midline };
Side side_of(std::string_view name);

/// ISB axes at rest in model space (columns x, y, z; see the file comment): (+Z, +Y, −X) for the
/// right side and the midline, its mirror image (−Z, −Y, −X) for the left side.
Eigen::Matrix3d isb_rest_frame(Side side);

/// The ISB joint coordinate system order Z–X–Y in DofModel order (innermost first).
inline constexpr std::string_view kIsbSequence = "yxz";

/// Spec of one joint: three DOFs in `sequence`; when the model gives H-Anim llimit/ulimit, or a
/// limitOrientation other than the identity, the frame is the joint's limitOrientation (the frame
/// H-Anim interprets limits in; a calibrated hinge axis is written there) and the limits are its
/// box limits per axis, else the ISB frame of its side; the vertebral static stiffness.
JointDofSpec default_joint_spec(const model::Skeleton& s, model::JointId joint, std::string_view sequence = kIsbSequence);

/// default_joint_spec for every joint of the skeleton.
std::vector<JointDofSpec> default_joint_specs(const model::Skeleton& s, std::string_view sequence = kIsbSequence);

/// DofModelBuilder(s, default_joint_specs(s)).build().
DofModel default_dof_model(const model::Skeleton& s);

}  // namespace rameno::anatomy
