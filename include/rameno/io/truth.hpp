#pragma once
/// \file
/// Ground-truth files of synthetic trials, TRIAL.truth.csv next to TRIAL.tsv (`rameno simulate`,
/// docs/SIMULATOR.md), and the truth block `rameno solve` adds to summary.json when it finds one.
///
/// Layout (UTF-8 text, LF line ends):
///
///     # rameno ground truth 1
///     # units=positions mm in lab axes; angles deg; quaternions w x y z
///     # lab_axes=x,z,-y
///     # rate_hz=200
///     # motion=ABD                     (further "# key=value" lines: provenance, kept verbatim)
///     frame,time_s,root_x_mm,…,<DOF labels>
///     1,0.000000,…
///
/// Columns, in this order: frame, time_s; root_x_mm root_y_mm root_z_mm (the subject's root in lab
/// axes) and root_qw root_qx root_qy root_qz (rotation from the humanoid's own axes to the lab's);
/// ht_plane_deg ht_elevation_deg ht_axial_deg (ISB humerothoracic Y–X–Y); clavicle_retraction_deg
/// clavicle_elevation_deg clavicle_posterior_rotation_deg scapula_internal_rotation_deg
/// scapula_upward_rotation_deg scapula_posterior_tilt_deg (ISB, relative to the thorax; signs of
/// anatomy/rhythm.hpp); sc_q* ac_q* gh_q* (w x y z: the r_sternoclavicular, r_acromioclavicular and
/// r_shoulder joint rotations in their parents' frames); TS_* AI_* AA_* GH_* AC_* SC_* x/y/z_mm (true
/// positions in lab axes); then one column per moving DOF, named as in angles.csv, in degrees
/// (every other DOF of the model is 0).
///
/// The reader checks the format line, every key=value line (keys [A-Za-z0-9_.-]+, as the writer
/// needs), the fixed columns, the DOF labels (no quote), that every row has
/// every field as a finite number, that frame numbers increase and quaternions are unit (within
/// 1e-3; they are normalised). Errors are ParseErrors with file, line and column.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rameno/io/result.hpp"
#include "rameno/sim/ground_truth.hpp"

namespace rameno::io {

/// The truth file that belongs to a trial: its path with the extension replaced by ".truth.csv"
/// (data/ABD.tsv -> data/ABD.truth.csv).
[[nodiscard]] std::string truth_path_for(const std::string& trial_path);
/// The subject model that belongs to a trial: extension replaced by ".subject.x3d".
[[nodiscard]] std::string subject_path_for(const std::string& trial_path);

/// The text of a truth file. Throws std::invalid_argument when the truth is inconsistent
/// (sim::GroundTruth::inconsistency) or a metadata key or value cannot be written (a key that is
/// not [A-Za-z0-9_.-]+, a value with a line break).
[[nodiscard]] std::string format_truth_csv(const sim::GroundTruth& truth);

/// Writes format_truth_csv() atomically, refusing to overwrite any of `inputs`. Returns an error
/// message, or nullopt.
Result<void> write_truth_csv(const std::string& path, const sim::GroundTruth& truth,
                                           const std::vector<std::string>& inputs = {});

/// Reads a truth file; positions come out in model space through its lab_axes, as in MarkerTrial.
Result<sim::GroundTruth> parse_truth_csv(std::string_view text, const std::string& file);
Result<sim::GroundTruth> read_truth_csv(const std::string& path);

}  // namespace rameno::io
