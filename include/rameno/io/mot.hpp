#pragma once
/// \file
/// OpenSim motion files (.mot, "Storage" text format version 1), as OpenSim's inverse kinematics
/// writes them: a header of `name`, `version=1`, `nRows=`, `nColumns=` (time included),
/// `inDegrees=yes`, OpenSim's two lines on units, `endheader`, then a tab-separated table with a
/// `time` column. Angles in degrees (the file says so), lengths in metres, time in seconds.
///
/// Columns: time; the root's placement as root_tx, root_ty, root_tz (world position of the root
/// joint's centre, metres) and root_rz, root_rx, root_ry (its orientation P · R_root as intrinsic
/// Z-X-Y angles, the order OpenSim's pelvis tilt, list and rotation use, continuous from frame to
/// frame); then one column per DOF in `columns`, labelled as angles.csv labels it
/// (DofModel::label, e.g. "r_shoulder.z"). World is the trial's lab in model axes (+Y up, as
/// OpenSim's ground).
///
/// Named columns (`rameno solve --mot-names`, docs/EXPORT.md): a DOF column may carry another name
/// (`dof_names`), and columns that are not DOFs (the ISB angles) may follow the root's; the root
/// and the DOFs without a counterpart keep rameno's names.

#include <optional>
#include <span>
#include <string_view>
#include <string>
#include <vector>

#include "rameno/anatomy/dof_model.hpp"
#include "rameno/model/motion.hpp"
#include "rameno/model/skeleton.hpp"

namespace rameno::io {

/// Whose names the columns carry: rameno's (DofModel::label), or the coordinates of the OpenSim
/// upper-limb model MoBL-ARMS (Holzbaur et al. 2005) where an angle truly is one
/// of them (report::mot_layout).
enum class MotNames { rameno, mobl_arms };
/// "rameno", "mobl-arms"; parse returns nullopt otherwise.
[[nodiscard]] std::string_view mot_names_name(MotNames names);
[[nodiscard]] std::optional<MotNames> parse_mot_names(std::string_view text);

/// A column that is not one of the DOFs: its name and one angle a frame (radians; NaN: none).
struct MotColumn {
  std::string name;
  std::vector<double> radians;
};

/// The names and extra columns of a .mot: `dof_names` parallel to the DOF columns (empty entries,
/// or an empty vector: DofModel::label), `extra` written after the root's columns.
struct MotLayout {
  std::vector<std::string> dof_names;
  std::vector<MotColumn> extra;
};

/// The .mot text. `q` holds frames × dofs.size() angles in radians (TrialSolution::q layout) of
/// the motion's frames. Throws std::invalid_argument for mismatched sizes. A missing value (NaN)
/// is written as NaN, as OpenSim writes it.
[[nodiscard]] std::string format_mot(const model::Skeleton& skeleton, const anatomy::DofModel& dofs,
                                     const std::vector<anatomy::DofIndex>& columns, const model::Motion& motion,
                                     std::span<const double> q, const MotLayout& layout = {},
                                     const std::string& name = "Coordinates");

}  // namespace rameno::io
