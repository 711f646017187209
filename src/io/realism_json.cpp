#include "rameno/io/realism_json.hpp"

#include <fmt/format.h>

#include <cmath>

#include "rameno/math/angle.hpp"

namespace rameno::io {
namespace {

nlohmann::json stats(const eval::Summary& s, double scale) {
  return {{"mean", s.mean * scale}, {"rms", s.rms * scale}, {"max", s.max * scale}};
}
nlohmann::json stats(const std::optional<eval::Summary>& s, double scale) {
  if (!s) return nullptr;
  return stats(*s, scale);
}
constexpr double kDeg = 180.0 / math::kPi;
constexpr double kMm = 1000.0;

std::string num(double v, double scale) {
  if (!std::isfinite(v)) return "";
  return fmt::format("{:.3f}", v * scale);
}

}  // namespace

nlohmann::json realism_json(const eval::RealismReport& r, double slide_tolerance_m) {
  const eval::RealismSummary& s = r.summary;
  nlohmann::json j;
  j["frames"] = s.frames;
  j["rhythm"] = std::string(anatomy::rhythm_model_name(s.rhythm));
  j["scapula_protraction_err_deg"] = stats(s.scapula_protraction, kDeg);
  j["scapula_upward_rotation_err_deg"] = stats(s.scapula_upward_rotation, kDeg);
  j["scapula_tilt_err_deg"] = stats(s.scapula_posterior_tilt, kDeg);
  j["clavicle_elevation_err_deg"] = stats(s.clavicle_elevation, kDeg);
  j["clavicle_retraction_err_deg"] = stats(s.clavicle_retraction, kDeg);
  j["ts_from_rhythm_mm"] = stats(s.ts_from_rhythm, kMm);
  j["ai_from_rhythm_mm"] = stats(s.ai_from_rhythm, kMm);
  j["ts_off_thorax_mm"] = stats(s.ts_off_thorax, kMm);
  j["ai_off_thorax_mm"] = stats(s.ai_off_thorax, kMm);
  j["ai_spine_mm"] = {{"mean", s.ai_spine.mean * kMm}, {"min", s.ai_spine_min * kMm}, {"max", s.ai_spine.max * kMm}};
  j["ai_spine_out_of_range_frames"] = s.ai_spine_out_of_range;
  j["ai_spine_tolerance_mm"] = slide_tolerance_m * kMm;
  if (r.ellipsoid) {
    const auto& e = *r.ellipsoid;
    j["thorax_ellipsoid"] = {{"centre_mm", {e.centre.x() * kMm, e.centre.y() * kMm, e.centre.z() * kMm}},
                             {"radii_mm", {e.radii.x() * kMm, e.radii.y() * kMm, e.radii.z() * kMm}},
                             {"fit_rms_mm", e.fit_rms_m * kMm},
                             {"points", e.points},
                             {"frame", "ISB thorax at rest, origin IJ (X forward, Y up, Z right)"}};
  } else {
    j["thorax_ellipsoid"] = nullptr;
  }
  if (s.truth_frames > 0) {
    j["truth"] = {{"frames", s.truth_frames},
                  {"scapula_protraction_err_deg", stats(s.truth_scapula_protraction, kDeg)},
                  {"scapula_upward_rotation_err_deg", stats(s.truth_scapula_upward_rotation, kDeg)},
                  {"scapula_tilt_err_deg", stats(s.truth_scapula_posterior_tilt, kDeg)},
                  {"clavicle_elevation_err_deg", stats(s.truth_clavicle_elevation, kDeg)},
                  {"clavicle_retraction_err_deg", stats(s.truth_clavicle_retraction, kDeg)},
                  {"ts_error_mm", stats(s.truth_ts, kMm)},
                  {"ai_error_mm", stats(s.truth_ai, kMm)}};
  } else {
    j["truth"] = nullptr;
  }
  return j;
}

std::string realism_csv_header() {
  return "ht_plane_deg,ht_elevation_deg,scapula_protraction_err_deg,scapula_upward_rotation_err_deg,"
         "scapula_tilt_err_deg,clavicle_elevation_err_deg,clavicle_retraction_err_deg,ts_from_rhythm_mm,"
         "ai_from_rhythm_mm,ts_off_thorax_mm,ai_off_thorax_mm,ai_spine_mm,ai_spine_reference_mm,ai_spine_in_range,"
         "truth_scapula_protraction_err_deg,truth_scapula_upward_rotation_err_deg,truth_scapula_tilt_err_deg,"
         "truth_ts_error_mm,truth_ai_error_mm";
}

std::string realism_csv_fields(const eval::FrameRealism& f) {
  const auto& e = f.rhythm_error;
  std::string out = fmt::format(
      "{},{},{},{},{},{},{},{},{},{},{},{},{},{}", num(f.humerothoracic.plane_of_elevation, kDeg),
      num(f.humerothoracic.elevation, kDeg), num(e.scapula_protraction, kDeg), num(e.scapula_upward_rotation, kDeg),
      num(e.scapula_posterior_tilt, kDeg), num(e.clavicle_elevation, kDeg), num(e.clavicle_retraction, kDeg),
      num(f.ts_from_rhythm_m, kMm), num(f.ai_from_rhythm_m, kMm), num(f.ts_off_thorax_m, kMm),
      num(f.ai_off_thorax_m, kMm), num(f.ai_spine_m, kMm), num(f.ai_spine_reference_m, kMm), f.ai_spine_in_range ? 1 : 0);
  if (f.truth_error) {
    out += fmt::format(",{},{},{},{},{}", num(f.truth_error->scapula_protraction, kDeg),
                       num(f.truth_error->scapula_upward_rotation, kDeg), num(f.truth_error->scapula_posterior_tilt, kDeg),
                       num(f.ts_truth_m, kMm), num(f.ai_truth_m, kMm));
  } else {
    out += ",,,,,";
  }
  return out;
}

}  // namespace rameno::io
