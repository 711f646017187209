#pragma once
/// \file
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

#include <string>

#include <nlohmann/json.hpp>

#include "rameno/eval/realism.hpp"

namespace rameno::io {

[[nodiscard]] nlohmann::json realism_json(const eval::RealismReport& report, double slide_tolerance_m);

/// The per-frame columns, without a line end: realism_csv_header() names them,
/// realism_csv_fields() gives one frame's values (degrees, millimetres; empty where undefined).
[[nodiscard]] std::string realism_csv_header();
[[nodiscard]] std::string realism_csv_fields(const eval::FrameRealism& frame);

}  // namespace rameno::io
