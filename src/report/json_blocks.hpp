#pragma once
/// \file
/// The JSON blocks of the report module's files (private to src/report: no public header sees JSON).
///
/// The "realism" block of summary.json and results.json, and the per-frame realism columns
/// (eval/realism.hpp; docs/EXPERIMENTS.md). Degrees and millimetres, keys ending _deg / _mm.
///
/// Block: frames, rhythm (the reference model), and for each measure {mean, rms, max} (mean signed,
/// max the largest magnitude): scapula_protraction_err_deg, scapula_upward_rotation_err_deg,
/// scapula_tilt_err_deg, clavicle_elevation_err_deg, clavicle_retraction_err_deg (solved minus the
/// rhythm at the same humerothoracic elevation and plane), ts_from_rhythm_mm, ai_from_rhythm_mm
/// (distance from where the rhythm puts TS and AI), ts_off_thorax_mm, ai_off_thorax_mm (signed
/// distance from the thorax ellipsoid, positive off it; null without one), ai_spine_mm {mean, min,
/// max} with ai_spine_out_of_range_frames and ai_spine_tolerance_mm; "thorax_ellipsoid" {centre_mm,
/// radii_mm, fit_rms_mm, points}; and, with a truth, "truth": {frames, the same five angle errors
/// against the truth, ts_error_mm, ai_error_mm}.

#include <Eigen/Core>
#include <string>

#include <nlohmann/json.hpp>

#include "rameno/eval/realism.hpp"
#include "rameno/eval/truth_errors.hpp"
#include "rameno/mocap/cleaning.hpp"
#include "rameno/report/solve_report.hpp"

namespace rameno::report {

/// A point or direction as [x, y, z], unrounded (the calibration report, `rameno info --json`).
[[nodiscard]] nlohmann::json vec3_json(const Eigen::Vector3d& v);

[[nodiscard]] nlohmann::json realism_json(const eval::RealismReport& report, double slide_tolerance_m);

/// The per-frame columns, without a line end: realism_csv_header() names them,
/// realism_csv_fields() gives one frame's values (degrees, millimetres; empty where undefined).
[[nodiscard]] std::string realism_csv_header();
[[nodiscard]] std::string realism_csv_fields(const eval::FrameRealism& frame);

/// summary.json's "truth" block (degrees and millimetres, keys ending _deg / _mm): frames,
/// humerothoracic_rms_deg and _max_deg, gh/sc/ac_angle_rms_deg and _max_deg, ts/ai_error_mm
/// (RMS) and _max_mm, gh_centre_error_mm, scapula/clavicle_orientation_rms_deg,
/// root_position_rms_mm, root_rotation_rms_deg, and "dofs_rms_deg": {label: RMS}, plus "file". A value the
/// solving model cannot provide (no ISB landmarks, no TS Site) is null.
[[nodiscard]] nlohmann::json truth_errors_json(const eval::TruthErrors& errors, const std::string& truth_file);

/// settings.fill: {"method", "max_gap_frames", "spline_window" (spline), "rigid_groups" (rigid),
///  "gaps_filled", "frames_filled", "gaps_too_long", "gaps_at_ends", "gaps_unsupported",
///  "per_marker": {name: {...}}}.
[[nodiscard]] nlohmann::json fill_json(const mocap::CleaningReport& r, const mocap::MarkerTrial& trial);
/// settings.lowpass: {"cutoff_hz" (null when off), and when applied "order", "zero_lag",
///  "segments_filtered", "segments_too_short", "frames_unfiltered"}.
[[nodiscard]] nlohmann::json lowpass_json(const mocap::CleaningReport& r);
/// The outlier checks' findings (settings.outliers of summary.json, "suspects" of `rameno info
/// --json`): samples_checked, samples_removed, samples_swapped, removed_by_reason {reason: n},
/// groups_checked, runs [{marker, partner (swaps), first_frame, last_frame, frames, reason,
/// repaired, detail}] with the file's frame numbers, and the options (metres, seconds, m/s, m/s²).
[[nodiscard]] nlohmann::json outliers_json(const mocap::OutlierReport& r, const mocap::MarkerTrial& trial);
/// settings.smoothing (ik/smoothing.hpp): {"method": "rts", "model" (auto, cv or ca, as asked),
///  "noise": "maximum-likelihood", "limits", "root" (the root placement smoothed too),
///  "sample_interval_s", "series_smoothed", "series_left" (too few measured frames),
///  "series_constant" (did not move in the solve: no noise to estimate), "joint_noise_sd_deg" and
///  "joint_smoothed_sd_deg" {median, max} over the joints' other series (a DOF's angle, a
///  three-DOF joint's rotation per axis), "bridged_frames" (the most of any series),
///  "clamped_frames" (summed over the DOFs), "seconds", "series": {label: {"kind" (angle,
///  rotation, position), "smoothed", "measured_frames", "bridged_frames", "at_bound",
///  "noise_sd_deg" (_mm for a position), "smoothed_sd_deg", "change_rms_deg", "components": [{"model",
///  "sd" (√r: degrees, millimetres, or none for a quaternion component), "q_per_s3" (cv) or
///  "q_per_s5" (ca), in sd's unit squared}]}}, "dofs": {label: {"smoothed", "series" (the label of
///  what smoothed it), "change_rms_deg", "clamped_frames"}}}.
[[nodiscard]] nlohmann::json smoothing_json(const ik::TrialSmoothingReport& r);
/// summary.json's "settings" block.
[[nodiscard]] nlohmann::json settings_json(const SolveSettings& s, const mocap::MarkerTrial& trial);

}  // namespace rameno::report
