#pragma once
/// \file
/// The thesis's anatomical model of the shoulder complex (§8.1–§8.3, SPEC §7–§8) as joint
/// descriptions: sternoclavicular (SC), acromioclavicular (AC) and glenohumeral (GH) joints of the
/// right side, mirrored for the left (JointModelSet::mirror). docs/SHOULDER.md tells the frames,
/// signs, limits and tables, and the decisions taken where the thesis is ambiguous.
///
/// Frames (rest pose, H-Anim 1.1 names of the default humanoid; see docs/SHOULDER.md for why each
/// axis points the way it does — the thesis's recipes and sign statements cannot all hold in
/// right-handed frames):
///  - SC, sequence x z y: x = AC→SC along the clavicle (axial), z = x × vertical
///    (depression + / elevation −), y = z × x (protraction + / retraction −). Axial x: the
///    rotation of arm elevation, clinically posterior rotation of the clavicle, is negative.
///  - AC, sequence x z y: x = AC→TS (anterior tilt + / posterior tilt −, "treated as axial"),
///    z = (AI − AC) × (TS − AC), the normal of the scapular plane pointing forward-medially
///    (upward rotation of the scapula − / downward +), y = z × x (opening of the clavicle–scapula
///    angle +, §6.5.2).
///  - GH, sequence y z x: y = elbow→GH along the humerus (axial: internal rotation +, external −),
///    z = (EM − GH) × (EL − GH) ⟂ the plane GH–EM–EL (abduction + / adduction −), x = y × z
///    (flexion + / extension −).
/// Ranges (§8.2, degrees): SC x −30…0, y −15…45, z −45…15; AC x −15…15, y 0…15, z −30…0; GH x
/// −45…90, z −60…120, y −90…95 (95° internal, 90° external rotation: the thesis's −95…90 with
/// internal rotation negative, in this frame's sign).

#include <optional>
#include <string_view>
#include <vector>

#include "rameno/core/result.hpp"

#include "rameno/anatomy/joint_model.hpp"

namespace rameno::anatomy {

/// The shoulder models the thesis evaluates (§8.3.8, §9.3).
enum class ShoulderModel {
  none,    ///< frames, sequences and ranges only; no dynamic stiffness; limits off by default
  model1,  ///< the ranges as box limits plus every dependency of tables 8.1–8.11
  model2,  ///< no limits; only the GH-controlled dependencies 8.3, 8.4, 8.10, 8.11
};

[[nodiscard]] std::string_view to_string(ShoulderModel m);
[[nodiscard]] std::optional<ShoulderModel> parse_shoulder_model(std::string_view name);

/// The right shoulder's joint descriptions for model `m`, with JointModelSet::mirror set so that
/// the left shoulder is its mirror image. The shipped files data/joints/shoulder-model1.xml and
/// shoulder-model2.xml hold the same models.
[[nodiscard]] JointModelSet thesis_shoulder(ShoulderModel m);

/// rameno's default joint model (what `rameno solve` and `rameno calibrate` use without
/// --stiffness): the thesis's shoulder frames, sequences and ranges without dynamic stiffness
/// (ShoulderModel::none, limits off), both sides, for every shoulder joint of `skeleton` whose
/// frame it has the points of. A joint whose frame needs points the model lacks (a model without a
/// shoulder complex or without the scapular Sites) keeps its default frame of anatomy/defaults.hpp,
/// with a warning naming the missing point. Joints the skeleton lacks are left out silently.
[[nodiscard]] JointModelSet default_joint_model_set(const model::Skeleton& skeleton,
                                                    std::vector<Warning>* warnings = nullptr);

}  // namespace rameno::anatomy
