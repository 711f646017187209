#pragma once
/// \file
/// angles-isb.csv: the shoulder's joint angles as shoulder labs report them (Wu et al. 2005, the
/// ISB recommendation), per solved frame, in degrees, beside angles.csv's DOFs (which follow the
/// DOF model's own frames and sequences). Each segment's ISB frame is built in every frame from the
/// posed landmarks, as a lab builds it from markers (anatomy/isb_frames.hpp): the thorax from IJ,
/// PX, C7 and T8; the clavicle from SC and AC (the Sites r_sternoclavicular_site and
/// r_acromioclavicular_site, else the joint centres) and the thorax's Y axis; the scapula from AA,
/// TS and AI; the humerus from GH (r_glenohumeral_site, else the r_shoulder centre) and the
/// epicondyles. Right side. Columns (anatomy/rhythm.hpp's signs):
///
///  - `ht.plane_of_elevation`, `ht.elevation`, `ht.axial_rotation`: humerus in the thorax, Y–X–Y
///    (plane 0 = abduction in the frontal plane, +90 = flexion; axial rotation internal positive);
///  - `gh.plane_of_elevation`, `gh.elevation`, `gh.axial_rotation`: humerus in the scapula, Y–X–Y,
///    the same signs;
///  - `st.internal_rotation`, `st.upward_rotation`, `st.posterior_tilt`: scapula in the thorax,
///    Y–X–Z;
///  - `sc.retraction`, `sc.elevation`, `sc.posterior_rotation`: clavicle in the thorax, Y–X–Z
///    (the posterior rotation is 0 by construction: a clavicle frame from SC, AC and the thorax's
///    Y axis cannot see the bone's rotation about its own length, Wu et al. 2005 §2.3.2);
///  - `ac.y`, `ac.x`, `ac.z`: scapula in the clavicle, Y–X–Z, the Euler angles as they are.
///
/// A frame whose root was not placed has empty cells; a model without the landmarks has no file.

#include <optional>
#include <string>
#include <vector>

#include "rameno/report/solve_report.hpp"

namespace rameno::report {

struct IsbAngleTable {
  std::vector<std::string> columns;
  std::vector<double> values;  ///< frames × columns, radians; NaN where the frame was not placed
};

/// The table, or nullopt (and *why) when the model lacks a landmark it needs.
[[nodiscard]] std::optional<IsbAngleTable> isb_angle_table(const SolveRecord& r, std::string* why = nullptr);

/// frame, time, then the columns in degrees with `decimals` decimals.
[[nodiscard]] std::string format_isb_angles_csv(const SolveRecord& r, const IsbAngleTable& t, int decimals = 4);

}  // namespace rameno::report
