#include "json_blocks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "rameno/anatomy/rhythm.hpp"
#include "rameno/ik/dls.hpp"
#include "rameno/math/angle.hpp"

namespace rameno::report {
namespace {

nlohmann::json stats(const eval::Summary& s, double scale) {
  return {{"mean", s.mean * scale}, {"rms", s.rms * scale}, {"max", s.max * scale}};
}
nlohmann::json stats(const std::optional<eval::Summary>& s, double scale) {
  if (!s) return nullptr;
  return stats(*s, scale);
}
using math::kDegPerRad;
constexpr double kMm = 1000.0;

// One statistic of an optional summary in the unit of its key; null where the model cannot give it.
template <class S>
nlohmann::json scaled(const std::optional<S>& s, double S::*field, double scale) {
  return s ? nlohmann::json((*s).*field * scale) : nlohmann::json(nullptr);
}

std::string num(double v, double scale) {
  if (!std::isfinite(v)) return "";
  return fmt::format("{:.3f}", v * scale);
}

}  // namespace

nlohmann::json vec3_json(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json realism_json(const eval::RealismReport& r, double slide_tolerance_m) {
  const eval::RealismSummary& s = r.summary;
  nlohmann::json j;
  j["frames"] = s.frames;
  j["rhythm"] = std::string(anatomy::rhythm_model_name(s.rhythm));
  j["elevated_frames"] = s.elevated_frames;
  j["max_elevation_deg"] = s.max_elevation * kDegPerRad;
  j["min_elevation_deg"] = eval::kRealismMinElevation * kDegPerRad;
  // The humerus never elevated: the figures against the rhythm are kept, but marked n/a.
  j["applicable"] = s.applicable();
  if (!s.applicable())
    j["not_applicable"] = fmt::format("the humerus is never elevated {:.0f} deg or more (at most {:.1f} deg): the "
                                      "rhythm says nothing reliable about the scapula below it",
                                      eval::kRealismMinElevation * kDegPerRad, s.max_elevation * kDegPerRad);
  j["scapula_protraction_err_deg"] = stats(s.scapula_protraction, kDegPerRad);
  j["scapula_upward_rotation_err_deg"] = stats(s.scapula_upward_rotation, kDegPerRad);
  j["scapula_tilt_err_deg"] = stats(s.scapula_posterior_tilt, kDegPerRad);
  j["clavicle_elevation_err_deg"] = stats(s.clavicle_elevation, kDegPerRad);
  j["clavicle_retraction_err_deg"] = stats(s.clavicle_retraction, kDegPerRad);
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
                  {"scapula_protraction_err_deg", stats(s.truth_scapula_protraction, kDegPerRad)},
                  {"scapula_upward_rotation_err_deg", stats(s.truth_scapula_upward_rotation, kDegPerRad)},
                  {"scapula_tilt_err_deg", stats(s.truth_scapula_posterior_tilt, kDegPerRad)},
                  {"clavicle_elevation_err_deg", stats(s.truth_clavicle_elevation, kDegPerRad)},
                  {"clavicle_retraction_err_deg", stats(s.truth_clavicle_retraction, kDegPerRad)},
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
      "{},{},{},{},{},{},{},{},{},{},{},{},{},{}", num(f.humerothoracic.plane_of_elevation, kDegPerRad),
      num(f.humerothoracic.elevation, kDegPerRad), num(e.scapula_protraction, kDegPerRad), num(e.scapula_upward_rotation, kDegPerRad),
      num(e.scapula_posterior_tilt, kDegPerRad), num(e.clavicle_elevation, kDegPerRad), num(e.clavicle_retraction, kDegPerRad),
      num(f.ts_from_rhythm_m, kMm), num(f.ai_from_rhythm_m, kMm), num(f.ts_off_thorax_m, kMm),
      num(f.ai_off_thorax_m, kMm), num(f.ai_spine_m, kMm), num(f.ai_spine_reference_m, kMm), f.ai_spine_in_range ? 1 : 0);
  if (f.truth_error) {
    out += fmt::format(",{},{},{},{},{}", num(f.truth_error->scapula_protraction, kDegPerRad),
                       num(f.truth_error->scapula_upward_rotation, kDegPerRad), num(f.truth_error->scapula_posterior_tilt, kDegPerRad),
                       num(f.ts_truth_m, kMm), num(f.ai_truth_m, kMm));
  } else {
    out += ",,,,,";
  }
  return out;
}

nlohmann::json truth_errors_json(const eval::TruthErrors& e, const std::string& truth_file) {
  nlohmann::json j;
  using eval::ErrorStats;
  j["file"] = truth_file;
  j["frames"] = e.frames;
  j["humerothoracic_rms_deg"] = scaled(e.humerothoracic, &ErrorStats::rms, kDegPerRad);
  j["humerothoracic_max_deg"] = scaled(e.humerothoracic, &ErrorStats::max, kDegPerRad);
  const char* names[] = {"sc", "ac", "gh"};
  for (std::size_t k = 0; k < 3; ++k) {
    j[std::string(names[k]) + "_angle_rms_deg"] = scaled(e.joints[k], &ErrorStats::rms, kDegPerRad);
    j[std::string(names[k]) + "_angle_max_deg"] = scaled(e.joints[k], &ErrorStats::max, kDegPerRad);
  }
  j["ts_error_mm"] = scaled(e.ts, &ErrorStats::rms, kMm);
  j["ts_error_max_mm"] = scaled(e.ts, &ErrorStats::max, kMm);
  j["ai_error_mm"] = scaled(e.ai, &ErrorStats::rms, kMm);
  j["ai_error_max_mm"] = scaled(e.ai, &ErrorStats::max, kMm);
  j["gh_centre_error_mm"] = scaled(e.gh_centre, &ErrorStats::rms, kMm);
  j["scapula_orientation_rms_deg"] = scaled(e.scapula_orientation, &ErrorStats::rms, kDegPerRad);
  j["clavicle_orientation_rms_deg"] = scaled(e.clavicle_orientation, &ErrorStats::rms, kDegPerRad);
  j["root_position_rms_mm"] = 1000.0 * e.root_position.rms;
  j["root_rotation_rms_deg"] = math::rad_to_deg(e.root_rotation.rms);
  nlohmann::json dofs = nlohmann::json::object();
  for (const auto& d : e.dofs) dofs[d.label] = math::rad_to_deg(d.error.rms);
  j["dofs_rms_deg"] = dofs;
  return j;
}

namespace {
nlohmann::json counts_json(const mocap::GapFillCounts& c) {
  return {{"gaps_filled", c.gaps_filled},
          {"frames_filled", c.frames_filled},
          {"gaps_too_long", c.gaps_too_long},
          {"gaps_at_ends", c.gaps_at_ends},
          {"gaps_unsupported", c.gaps_unsupported}};
}
}  // namespace

nlohmann::json fill_json(const mocap::CleaningReport& r, const mocap::MarkerTrial& trial) {
  nlohmann::json j = counts_json(r.fill.total);
  j["method"] = mocap::to_string(r.fill_options.method);
  j["max_gap_frames"] = r.fill_options.max_gap;
  if (r.fill_options.method == mocap::FillMethod::spline) j["spline_window"] = r.fill_options.spline_window;
  if (r.fill_options.method == mocap::FillMethod::rigid) {
    nlohmann::json gs = nlohmann::json::array();
    for (const auto& g : r.groups) gs.push_back(g.markers);
    j["rigid_groups"] = gs;
  }
  nlohmann::json per = nlohmann::json::object();
  for (std::size_t m = 0; m < r.fill.per_marker.size() && m < trial.marker_count(); ++m) {
    const auto& c = r.fill.per_marker[m];
    if (c == mocap::GapFillCounts{}) continue;
    per[trial.marker_names[m]] = counts_json(c);
  }
  j["per_marker"] = per;
  return j;
}

nlohmann::json lowpass_json(const mocap::CleaningReport& r) {
  nlohmann::json j;
  j["cutoff_hz"] = r.lowpass_options.cutoff_hz ? nlohmann::json(*r.lowpass_options.cutoff_hz) : nlohmann::json(nullptr);
  if (r.lowpass.applied) {
    j["order"] = 4;
    j["zero_lag"] = true;
    j["segments_filtered"] = r.lowpass.segments_filtered;
    j["segments_too_short"] = r.lowpass.segments_too_short;
    j["frames_unfiltered"] = r.lowpass.frames_unfiltered;
  }
  return j;
}

nlohmann::json outliers_json(const mocap::OutlierReport& r, const mocap::MarkerTrial& trial) {
  nlohmann::json by = nlohmann::json::object();
  for (std::size_t k = 0; k < mocap::kOutlierReasonCount; ++k)
    by[mocap::to_string(static_cast<mocap::OutlierReason>(k))] = r.removed_by_reason[k];
  nlohmann::json runs = nlohmann::json::array();
  for (const auto& run : r.runs) {
    nlohmann::json j = {{"marker", trial.marker_names[run.marker]},
                        {"first_frame", trial.frame_numbers[run.first]},
                        {"last_frame", trial.frame_numbers[run.last]},
                        {"frames", run.frames()},
                        {"reason", mocap::to_string(run.reason)},
                        {"repaired", run.repaired},
                        {"detail", run.detail}};
    if (run.partner) j["partner"] = trial.marker_names[*run.partner];
    runs.push_back(std::move(j));
  }
  const mocap::OutlierOptions& o = r.options;
  return {{"samples_checked", r.samples_checked},
          {"samples_removed", r.samples_removed},
          {"samples_swapped", r.samples_swapped},
          {"removed_by_reason", by},
          {"groups_checked", r.groups_checked},
          {"runs", runs},
          {"options",
           {{"max_abs_coordinate_m", o.max_abs_coordinate_m},
            {"check_motion", o.check_motion},
            {"max_speed_m_s", o.max_speed_m_s},
            {"max_acceleration_m_s2", o.max_acceleration_m_s2},
            {"noise_factor", o.noise_factor},
            {"max_ghost_s", o.max_ghost_s},
            {"check_rigidity", o.check_rigidity},
            {"rigidity_tolerance_m", o.rigidity_tolerance_m},
            {"rigidity_noise_factor", o.rigidity_noise_factor},
            {"swaps", mocap::to_string(o.swaps)}}}};
}

namespace {
nlohmann::json median_max(std::vector<double> v) {
  if (v.empty()) return {{"median", nullptr}, {"max", nullptr}};
  const double mx = *std::max_element(v.begin(), v.end());
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return {{"median", v[v.size() / 2]}, {"max", mx}};
}
}  // namespace

nlohmann::json smoothing_json(const ik::TrialSmoothingReport& r) {
  using Kind = ik::SeriesSmoothing::Kind;
  nlohmann::json series = nlohmann::json::object();
  std::vector<double> noise_sd, smoothed_sd;
  std::size_t smoothed = 0, left = 0, still = 0, bridged = 0, clamped = 0;
  for (const auto& s : r.series) {
    // Angles in degrees, positions in millimetres; a quaternion component has no unit.
    const double unit = s.kind == Kind::position ? 1000.0 : s.kind == Kind::angle ? math::kDegPerRad : 1.0;
    const char* suffix = s.kind == Kind::position ? "_mm" : "_deg";
    const double scale = s.kind == Kind::position ? 1000.0 : math::kDegPerRad;
    nlohmann::json comps = nlohmann::json::array();
    for (std::size_t k = 0; k < s.models.size(); ++k) {
      const bool cv = s.models[k] == math::KalmanModel::constant_velocity;
      comps.push_back({{"model", std::string(math::kalman_model_name(s.models[k]))},
                       {"sd", unit * std::sqrt(s.noise[k].r)},
                       {cv ? "q_per_s3" : "q_per_s5", unit * unit * s.noise[k].q}});
    }
    nlohmann::json j = {{"kind", s.kind == Kind::angle ? "angle" : s.kind == Kind::rotation ? "rotation" : "position"},
                        {"smoothed", s.smoothed},
                        {"measured_frames", s.measured_frames},
                        {"bridged_frames", s.bridged_frames},
                        {"at_bound", s.at_bound},
                        {std::string("noise_sd") + suffix, scale * s.noise_sd},
                        {std::string("smoothed_sd") + suffix, scale * s.smoothed_sd},
                        {std::string("change_rms") + suffix, scale * s.change_rms},
                        {"components", comps}};
    series[s.label] = std::move(j);
    s.smoothed ? ++smoothed : ++left;
    if (s.smoothed) bridged = std::max(bridged, s.bridged_frames);
    if (s.smoothed && s.noise_sd == 0.0) ++still;
    if (s.smoothed && s.noise_sd > 0.0 && s.kind != Kind::position && s.label != "root.rotation") {
      noise_sd.push_back(math::rad_to_deg(s.noise_sd));
      smoothed_sd.push_back(math::rad_to_deg(s.smoothed_sd));
    }
  }
  nlohmann::json dofs = nlohmann::json::object();
  for (const auto& d : r.dofs) {
    clamped += d.clamped_frames;
    dofs[d.label] = {{"smoothed", d.smoothed},
                     {"series", d.series < r.series.size() ? r.series[d.series].label : std::string()},
                     {"change_rms_deg", math::rad_to_deg(d.change_rms_rad)},
                     {"clamped_frames", d.clamped_frames}};
  }
  return {{"method", "rts"},
          {"model", r.model ? std::string(math::kalman_model_name(*r.model)) : std::string("auto")},
          {"noise", "maximum-likelihood"},
          {"limits", r.limits},
          {"root", r.root},
          {"sample_interval_s", r.sample_interval_s},
          {"series_smoothed", smoothed},
          {"series_left", left},
          {"series_constant", still},
          {"joint_noise_sd_deg", median_max(noise_sd)},
          {"joint_smoothed_sd_deg", median_max(smoothed_sd)},
          {"bridged_frames", bridged},
          {"clamped_frames", clamped},
          {"seconds", r.seconds},
          {"series", series},
          {"dofs", dofs}};
}

nlohmann::json settings_json(const SolveSettings& s, const mocap::MarkerTrial& trial) {
  const ik::TrialSolveOptions& opt = s.options;
  nlohmann::json j = {{"protocol", s.protocol}, {"model", s.model}, {"markers", s.markers}, {"chains", s.chains},
                      {"effectors", s.effectors}, {"order", s.order},
                      {"convergence", std::string(ik::convergence_name(opt.common.convergence))},
                      {"tolerance_m", opt.common.tolerance_m},
                      {"max_iterations", opt.common.max_iterations}, {"frames", s.frames}, {"start", s.start},
                      {"threads", opt.threads}, {"chunk_frames", opt.chunk_frames}, {"placement", s.placement}, {"exclude_markers", s.exclude_markers},
                      {"lab_axes", s.lab_axes}, {"stiffness", s.stiffness},
                      {"joints", s.joints}, {"limits", s.limits ? "on" : "off"},
                      {"limits_option", s.limits_option}};
  j["fill"] = fill_json(s.cleaning, trial);
  j["lowpass"] = lowpass_json(s.cleaning);
  if (s.cleaning.outliers) j["outliers"] = outliers_json(*s.cleaning.outliers, trial);
  if (s.smoothing) j["smoothing"] = smoothing_json(*s.smoothing);
  // The optimality tests' tolerances, with the ε the solver reads (CCD and JT converge linearly
  // and read the looser one); lm always tests optimality.
  const bool linear = opt.solver == ik::SolverKind::ccd || opt.solver == ik::SolverKind::jt;
  j["optimality"] = {{"gradient_tolerance", opt.common.gradient_tolerance},
                     {"step_tolerance_deg", math::rad_to_deg(opt.common.step_tolerance_rad)},
                     {"cost_tolerance", linear ? opt.common.linear_cost_tolerance : opt.common.cost_tolerance}};
  j["solver"] = std::string(ik::solver_kind_name(opt.solver));
  // W as `--rhythm W` says it: lm keeps σ = W × 5 cm/rad (rhythm_weight_m_per_rad below).
  j["rhythm_weight"] = opt.solver == ik::SolverKind::lm ? opt.lm.rhythm_weight / ik::kRhythmMetresPerRadian
                                                        : opt.dls.rhythm_weight;
  j["rhythm_model"] = std::string(anatomy::rhythm_model_name(opt.rhythm_model));
  if (opt.solver == ik::SolverKind::lm) {
    const ik::WholeBodyOptions& w = opt.lm;
    j["rhythm_weight_m_per_rad"] = w.rhythm_weight;
    j["lm"] = {{"initial_damping", w.initial_damping},
               {"max_step_deg", math::rad_to_deg(w.max_step_rad)},
               {"temporal_weight_m_per_rad", w.temporal_weight},
               {"loss", std::string(ik::robust_loss_name(w.loss))},
               {"loss_scale_m", w.loss_scale_m},
               {"chain_warm_start", w.chain_warm_start}};
  } else if (opt.solver != ik::SolverKind::ccd) {
    const ik::DlsOptions d = ik::effective_dls_options(opt);
    j["dls"] = {{"method", d.transpose ? "transpose" : "damped-least-squares"},
                {"max_step_deg", math::rad_to_deg(d.max_step_rad)},
                {"max_error_m", d.max_error_m},
                {"damping_max_m", d.damping_max},
                {"damping_threshold_m", d.damping_threshold},
                {"min_error_change_m", d.min_error_change_m},
                {"secondary_iterations", d.secondary_iterations},
                {"secondary_slack_m", d.secondary_slack_m}};
  }
  return j;
}

}  // namespace rameno::report
