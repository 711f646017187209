#pragma once
/// \file
/// H-Anim humanoid model files (SPEC §3, thesis §2.2.3, §5.9, §7.1): reading X3D XML and
/// VRML97 / ClassicVRML humanoids into a model::Skeleton, and writing a Skeleton as X3D 4.0 XML.
///
/// Accepted input, told apart by content (not by file name):
/// - X3D XML (`<?xml …>` / `<X3D …>`): HAnimHumanoid, HAnimJoint, HAnimSegment, HAnimSite
///   elements anywhere in the Scene; DEF/USE; containerField (a root joint in `skeleton`, the
///   same joints again in `joints` by USE, sites in `sites` and `viewpoints`).
/// - VRML97 (`#VRML V2.0 utf8`) with the H-Anim 1.1 `PROTO Humanoid / Joint / Segment / Site`
///   (the thesis's format, §5.9), and ClassicVRML (`#X3D V3.x` / `#X3D V4.x`) with the built-in
///   HAnim nodes. PROTO and EXTERNPROTO declarations are skipped (their bodies are not expanded:
///   an instance is recognised by its node name, `Joint` or `HAnimJoint`); comments, DEF/USE,
///   ROUTE, Script interfaces, PROFILE/COMPONENT/META/UNIT/IMPORT/EXPORT statements are accepted.
///   The Humanoid's skeleton is its `skeleton` field (H-Anim 200x, X3D) or `humanoidBody`
///   (H-Anim 1.1); without either, the Joints listed in `joints` give it. A field a node does
///   not give takes the H-Anim default (the defaults of a file's own PROTO interface are not
///   looked at: an absent Humanoid `version` reads as "").
/// - X3D XML ProtoInstances of those PROTOs (fieldValue elements) are read the same way.
/// Geometry and every other node inside the humanoid are skipped; node types that are neither
/// VRML97/X3D nor H-Anim are reported once each as a warning. Displacers are not read (SPEC §3).
///
/// Coordinate frames. A Joint behaves as a VRML Transform whose `center` is the pivot; a Site is
/// a Transform whose origin (`translation`) is the point; a Segment defines no transform
/// (ISO/IEC 19774-1 §6, X3D 19775-1 §26). Positions are therefore mapped into the humanoid's
/// frame through the translation/rotation/scale of every enclosing Joint (and of any Group or
/// Transform between them). H-Anim files normally leave those at rest (identity), so `center`
/// and Site `translation` are already humanoid coordinates: in the Web3D LOA 3 example the Site
/// r_acromion_pt has translation (−0.1905, 1.4791, −0.0431), 0.094 m lateral of the
/// r_acromioclavicular centre (−0.0962, 1.4269, −0.0424) — absolute, not relative, values.
/// A Joint's rest translation just moves its subtree. A rest rotation or scale is folded into
/// the rest pose (model space = the file's posture, every rameno joint rotation identity) with a
/// warning, because the file's joint angles and limits then no longer start from that joint's
/// zero; limitOrientation is turned with the enclosing joints' rest rotation.
/// Model space is the humanoid's own frame: the Humanoid's `translation`/`rotation` are kept in
/// HumanoidInfo (its `center` folded into the translation), not applied to the joints, and
/// Transforms around the Humanoid node are not applied either.
///
/// Fields read. Humanoid: name, version, info ("key=value" strings), translation, rotation,
/// loa (X3D 4); Joint: name, center, llimit, ulimit, limitOrientation, stiffness (H-Anim's
/// meaning, 0 = free, kept as written; see model::Joint), translation, rotation, scale,
/// scaleOrientation; Segment: name, mass (kg), centerOfMass; Site: name, translation.
/// Level of Articulation: the X3D `loa` field when ≥ 0, else an info entry `loa=N` (key case
/// ignored), else inferred from the joints present (either naming, model/names.hpp): 3 when all
/// 24 vertebrae vl5…vc1 and every LOA 2 joint are present, 2 when the LOA 2 set is (LOA 1 plus
/// vl3, vl1, vt10, vt6, vt1, vc4, vc2 and both sternoclavicular and acromioclavicular joints),
/// 1 when these 16 LOA 1 joints are: the root, sacroiliac, vl5, skullbase and both hips, knees,
/// ankles, shoulders, elbows and wrists (ISO 19774-1's LOA 1 also has two toe joints, not
/// required here), 0 when only the humanoid root is recognisable, else −1. The inferred value
/// is reported as a warning.
///
/// Order. Joints come in depth-first pre-order (model::Skeleton). Segments and sites are put in a
/// canonical order — by joint, then a joint's segments in file order with each one's sites, then
/// the sites attached to the joint directly — which is also the order the writer emits, so a
/// model read, written and read again compares equal with operator==. Sites of the Humanoid's
/// `viewpoints` field are carried by the root joint (they move with the humanoid, not with a
/// body segment); they are written back as children of the root joint.
///
/// Errors (ParseError with file, line, column and what was expected): a file that is neither
/// X3D XML nor VRML; XML that is not well formed (pugixml's message and place); VRML syntax
/// errors (an unclosed bracket or string, a bad number, an unexpected token), nesting deeper than
/// HanimReadOptions::max_depth, USE of a name never DEF'd, a USE inside its own DEF (a cycle),
/// a field value of the wrong shape (e.g. a `center` that is not three numbers), no Humanoid, a
/// humanoid without joints or with several root joints, a joint or segment that appears at two
/// places of the hierarchy, a joint without a name, a name used twice.
/// Warnings: skipped unknown node types, H-Anim nodes in places H-Anim does not put them (a
/// Joint inside a Segment is read as a child of the Segment's joint; Joints, Segments or Sites
/// inside a Site are not read), a second humanoid (not read), folded rest rotations, a Humanoid
/// center or scale, unnamed sites (skipped), listed joints, segments or sites not in the
/// hierarchy, stiffness not of length 3, info entries without '=' or given twice, an inferred
/// LOA. The reader allocates in proportion to the file's size (only the fields of H-Anim nodes
/// and Transforms are kept, so large meshes cost little) and recurses at most max_depth levels,
/// whatever the input.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rameno/io/result.hpp"
#include "rameno/model/skeleton.hpp"

namespace rameno::io {

/// The syntaxes read_hanim() tells apart.
enum class HanimSyntax {
  x3d_xml,        ///< X3D XML encoding (.x3d)
  vrml97,         ///< `#VRML V2.0 utf8` (.wrl), H-Anim 1.1 PROTO style
  x3d_classic,    ///< `#X3D V3.x utf8` / `#X3D V4.x utf8` ClassicVRML (.x3dv)
};

/// The syntax of `text` from its first bytes (after an optional UTF-8 byte-order mark and, for
/// XML, leading white space), or nullopt when it is none of the three.
std::optional<HanimSyntax> detect_hanim_syntax(std::string_view text);

struct HanimReadOptions {
  /// Deepest nesting of nodes (VRML) or elements (XML) accepted; deeper input is an error, so a
  /// malicious file cannot exhaust the stack.
  std::size_t max_depth = 256;
  /// Read the Sites of the Humanoid's `viewpoints` field (camera mounts such as "front_view"),
  /// carried by the root joint. The Web3D LOA 3 example has 14 of its 109 sites there.
  bool viewpoint_sites = true;
};

/// Reads an H-Anim humanoid from `path` (any of the three syntaxes). Warnings are appended to
/// *warnings when it is given.
Result<model::Skeleton> read_hanim(const std::string& path, const HanimReadOptions& options = {},
                                   std::vector<Warning>* warnings = nullptr);

/// The same from a buffer already in memory; `file` names it in errors and warnings.
Result<model::Skeleton> parse_hanim(std::string_view text, const std::string& file,
                                    const HanimReadOptions& options = {},
                                    std::vector<Warning>* warnings = nullptr);

struct HanimWriteOptions {
  /// Prefix of the DEF names (`hanim_l_knee`), as the H-Anim examples use.
  std::string def_prefix = "hanim_";
  /// Emit the Humanoid's `joints`, `segments` and `sites` reference lists (USE), which X3D
  /// browsers and IK tools use to find the nodes. Reading ignores them for the hierarchy.
  bool reference_lists = true;
};

/// Why `skeleton` cannot be written as X3D (a site attached to a segment of another joint, a
/// name holding a character XML cannot carry, a non-finite number), or nullopt when it can.
std::optional<std::string> hanim_unwritable_reason(const model::Skeleton& skeleton);

/// The X3D 4.0 XML text of `skeleton`: profile Immersive plus component HAnim level 1 (X3D 4's
/// Immersive profile does not include HAnim), one HAnimHumanoid whose root HAnimJoint is in
/// `skeleton`, joints nested as the tree with their segments and sites inside, the reference
/// lists, DEF names `<def_prefix><name>` (made unique and ID-safe). Joint centres and site
/// positions are written in the humanoid frame with no joint translation/rotation, numbers in
/// the shortest form that reads back to the same double, rotations as an axis–angle that
/// reproduces the stored quaternion bit for bit (for every quaternion rameno's readers produce,
/// up to a work bound of some 40,000 rotations per file; others within a few units in the last
/// place). HumanoidInfo::version is written as stored.
/// Throws std::invalid_argument with hanim_unwritable_reason() when the skeleton cannot be
/// written.
std::string format_hanim_x3d(const model::Skeleton& skeleton, const HanimWriteOptions& options = {});

/// Writes format_hanim_x3d() to `path` atomically, refusing to overwrite any of `inputs`.
/// Returns the error, if any.
Result<void> write_hanim_x3d(const std::string& path, const model::Skeleton& skeleton,
                                           const HanimWriteOptions& options = {},
                                           const std::vector<std::string>& inputs = {});

}  // namespace rameno::io
