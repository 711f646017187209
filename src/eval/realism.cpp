#include "rameno/eval/realism.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "rameno/math/angle.hpp"

namespace rameno::eval {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::optional<Eigen::Vector3d> site_position(const model::Skeleton& s, const char* name) {
  const auto id = s.find_site(name);
  if (!id) return std::nullopt;
  return s.site(*id).position;
}

GirdleErrors difference(const anatomy::GirdleAngles& a, const anatomy::GirdleAngles& b) {
  GirdleErrors e;
  e.scapula_protraction = math::wrap_angle(a.scapula.internal_rotation - b.scapula.internal_rotation);
  e.scapula_upward_rotation = math::wrap_angle(a.scapula.upward_rotation - b.scapula.upward_rotation);
  e.scapula_posterior_tilt = math::wrap_angle(a.scapula.posterior_tilt - b.scapula.posterior_tilt);
  e.clavicle_elevation = math::wrap_angle(a.clavicle.elevation - b.clavicle.elevation);
  e.clavicle_retraction = math::wrap_angle(a.clavicle.retraction - b.clavicle.retraction);
  return e;
}

// Distance of p from the line through a and b.
double line_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d d = (b - a).normalized();
  const Eigen::Vector3d v = p - a;
  return (v - v.dot(d) * d).norm();
}

struct Acc {
  double sum = 0.0, sq = 0.0, max = 0.0;
  std::size_t n = 0;
  void add(double v) {
    if (!std::isfinite(v)) return;
    sum += v;
    sq += v * v;
    max = std::max(max, std::abs(v));
    ++n;
  }
  [[nodiscard]] Summary finish() const {
    if (n == 0) return {};
    const double c = static_cast<double>(n);
    return Summary{sum / c, std::sqrt(sq / c), max, n};
  }
};

}  // namespace

std::optional<ThoraxEllipsoid> fit_thorax_ellipsoid(const model::Skeleton& s, const anatomy::IsbShoulderFrames& isb,
                                                    std::string* why) {
  auto fail = [&](const std::string& m) -> std::optional<ThoraxEllipsoid> {
    if (why) *why = m;
    return std::nullopt;
  };
  const char* names[] = {"incisura_jugularis", "processus_xiphoideus", "c7_spinous", "t8_spinous", "vt1",
                         "r_sternoclavicular_site", "r_trigonum_spinae", "r_angulus_inferior"};
  const auto ij = site_position(s, "incisura_jugularis");
  if (!ij) return fail("thorax ellipsoid: the model has no Site incisura_jugularis");
  const Eigen::Matrix3d& t0 = isb.thorax_rest;
  ThoraxEllipsoid e;
  std::vector<Eigen::Vector3d> pts;
  for (const char* n : names) {
    const auto p = site_position(s, n);
    if (!p) return fail(std::string("thorax ellipsoid: the model has no Site ") + n);
    const Eigen::Vector3d u = t0.transpose() * (*p - *ij);
    e.points.emplace_back(n);
    pts.push_back(u);
    if (std::abs(u.z()) > 1e-6) pts.push_back(Eigen::Vector3d(u.x(), u.y(), -u.z()));  // mirror image
  }
  // The centre lies at the height of the midpoint of PX and T8 (the lower point of the ISB thorax
  // axis, about where the rib cage is deepest and widest) and in the mid-sagittal plane: the
  // landmarks span too little of the thorax's height to fit its vertical centre too. The form is
  // taken about the points' mean depth mx (A (x − mx)² + B (y − yc)² + C z² + D (x − mx) = 1 cannot
  // describe a surface through its own origin, and the mean lies inside the thorax).
  const auto px = site_position(s, "processus_xiphoideus"), t8 = site_position(s, "t8_spinous");
  const double yc = (t0.transpose() * (0.5 * (*px + *t8) - *ij)).y();
  double mx = 0.0;
  for (const auto& p : pts) mx += p.x();
  mx /= static_cast<double>(pts.size());
  Eigen::MatrixXd a(static_cast<Eigen::Index>(pts.size()), 4);
  Eigen::VectorXd rhs = Eigen::VectorXd::Ones(static_cast<Eigen::Index>(pts.size()));
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double x = pts[i].x() - mx, y = pts[i].y() - yc, z = pts[i].z();
    a.row(static_cast<Eigen::Index>(i)) << x * x, y * y, z * z, x;
  }
  const Eigen::VectorXd c = a.colPivHouseholderQr().solve(rhs);
  if (!(c[0] > 0.0 && c[1] > 0.0 && c[2] > 0.0))
    return fail("thorax ellipsoid: the thorax landmarks do not fit an ellipsoid (a quadratic coefficient is not positive)");
  const double g = 1.0 + c[3] * c[3] / (4.0 * c[0]);
  e.centre = Eigen::Vector3d(mx - c[3] / (2.0 * c[0]), yc, 0.0);
  e.radii = Eigen::Vector3d(std::sqrt(g / c[0]), std::sqrt(g / c[1]), std::sqrt(g / c[2]));
  double sq = 0.0;
  for (const auto& p : pts) {
    const double d = signed_distance(e, p);
    sq += d * d;
  }
  e.fit_rms_m = std::sqrt(sq / static_cast<double>(pts.size()));
  return e;
}

double signed_distance(const ThoraxEllipsoid& e, const Eigen::Vector3d& p) {
  // In the first octant of the ellipsoid's own axes (the distance is symmetric in each axis).
  Eigen::Vector3d y = (p - e.centre).cwiseAbs();
  const Eigen::Vector3d& r = e.radii;
  for (int i = 0; i < 3; ++i) y[i] = std::max(y[i], 1e-15);  // a point on an axis plane: the limit
  const double level = (y.array() / r.array()).square().sum();
  if (level == 1.0) return 0.0;
  // F(t) = Σ (r_i y_i / (r_i² + t))² − 1 decreases on t > −min r_i²; its root gives the closest
  // point x_i = r_i² y_i / (r_i² + t). Outside the root is positive, inside negative.
  auto f = [&](double t) {
    double sum = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double q = r[i] * y[i] / (r[i] * r[i] + t);
      sum += q * q;
    }
    return sum - 1.0;
  };
  const double rmin2 = r.minCoeff() * r.minCoeff();
  double lo = level > 1.0 ? 0.0 : -rmin2 + rmin2 * 1e-15;
  double hi = level > 1.0 ? r.maxCoeff() * y.norm() : 0.0;
  for (int it = 0; it < 200 && hi - lo > 1e-16 * std::max(1.0, std::abs(hi)); ++it) {
    const double mid = 0.5 * (lo + hi);
    if (f(mid) > 0.0) lo = mid;
    else hi = mid;
  }
  const double t = 0.5 * (lo + hi);
  Eigen::Vector3d x;
  for (int i = 0; i < 3; ++i) x[i] = r[i] * r[i] * y[i] / (r[i] * r[i] + t);
  const double d = (x - y).norm();
  return level > 1.0 ? d : -d;
}

std::optional<RealismEvaluator> RealismEvaluator::make(const model::Skeleton& s, const RealismOptions& options,
                                                       std::string* why) {
  auto isb = anatomy::isb_shoulder_frames(s, why);
  if (!isb) return std::nullopt;
  const Eigen::Matrix3d& t0 = isb->thorax_rest;
  anatomy::GirdleAngles rest;
  rest.clavicle = anatomy::clavicle_angles(t0.transpose() * isb->clavicle_rest);
  rest.scapula = anatomy::scapula_angles(t0.transpose() * isb->scapula_rest);
  const anatomy::HumerothoracicAngles rest_dir =
      anatomy::humerus_direction_angles((t0.transpose() * isb->humerus_rest).col(1));
  anatomy::ShoulderRhythm rhythm(options.rhythm, rest, rest_dir.plane_of_elevation, rest_dir.elevation);
  RealismEvaluator ev(*isb, rhythm, options);
  ev.aa_ = s.site_id("r_angulus_acromialis");
  ev.ts_ = s.site_id("r_trigonum_spinae");
  ev.ai_ = s.site_id("r_angulus_inferior");
  ev.ij_rest_ = *site_position(s, "incisura_jugularis");
  ev.thorax_centre_ = s.joint(isb->thorax).center;
  auto u = [&](const Eigen::Vector3d& p) -> Eigen::Vector3d { return t0.transpose() * (p - ev.ij_rest_); };
  ev.c7_ = u(*site_position(s, "c7_spinous"));
  ev.t8_ = u(*site_position(s, "t8_spinous"));
  ev.sc_centre_ = u(s.joint(isb->clavicle).center);
  ev.ac_centre_ = u(s.joint(isb->scapula).center);
  ev.ts_rest_ = u(s.site(ev.ts_).position);
  ev.ai_rest_ = u(s.site(ev.ai_).position);
  ev.ellipsoid_ = fit_thorax_ellipsoid(s, *isb);
  return ev;
}

FrameRealism RealismEvaluator::evaluate(const model::KinematicsWorkspace& fk, std::int64_t frame,
                                        const sim::TruthFrame* truth, const Eigen::Matrix3d& to_world) const {
  FrameRealism out;
  out.frame = frame;
  auto idx = [](model::JointId j) { return static_cast<std::size_t>(j.value); };
  const Eigen::Matrix3d& t0 = isb_.thorax_rest;
  const Eigen::Matrix3d& rt = fk.joint_rotation[idx(isb_.thorax)];
  const Eigen::Vector3d& xt = fk.joint_position[idx(isb_.thorax)];
  // World point -> ISB thorax coordinates of the thorax segment at rest.
  auto local = [&](const Eigen::Vector3d& p) -> Eigen::Vector3d {
    return t0.transpose() * (thorax_centre_ + rt.transpose() * (p - xt) - ij_rest_);
  };
  const Eigen::Matrix3d wt = rt * t0;
  const Eigen::Matrix3d h_rel = wt.transpose() * fk.joint_rotation[idx(isb_.humerus)] * isb_.humerus_rest;
  const Eigen::Matrix3d c_rel = wt.transpose() * fk.joint_rotation[idx(isb_.clavicle)] * isb_.clavicle_rest;
  auto site = [&](model::SiteId id) -> const Eigen::Vector3d& { return fk.site_position[static_cast<std::size_t>(id.value)]; };
  const Eigen::Matrix3d s_rel = wt.transpose() * anatomy::isb_scapula_frame(site(aa_), site(ts_), site(ai_));

  out.humerothoracic = anatomy::humerus_direction_angles(h_rel.col(1));
  out.solved.clavicle = anatomy::clavicle_angles(c_rel);
  out.solved.scapula = anatomy::scapula_angles(s_rel);
  out.reference = rhythm_(out.humerothoracic.plane_of_elevation, out.humerothoracic.elevation);
  out.rhythm_error = difference(out.solved, out.reference);

  // Where the rhythm's clavicle and scapula put TS and AI: rotations about the SC and AC centres of
  // the segments' rest frames into the rhythm's orientations (thorax ISB coordinates).
  const Eigen::Matrix3d rc = anatomy::clavicle_rotation(out.reference.clavicle) * isb_.clavicle_rest.transpose() * t0;
  const Eigen::Matrix3d rs = anatomy::scapula_rotation(out.reference.scapula) * isb_.scapula_rest.transpose() * t0;
  const Eigen::Vector3d ac_ref = sc_centre_ + rc * (ac_centre_ - sc_centre_);
  const Eigen::Vector3d ts_ref = ac_ref + rs * (ts_rest_ - ac_centre_);
  const Eigen::Vector3d ai_ref = ac_ref + rs * (ai_rest_ - ac_centre_);
  const Eigen::Vector3d ts = local(site(ts_)), ai = local(site(ai_));
  out.ts_from_rhythm_m = (ts - ts_ref).norm();
  out.ai_from_rhythm_m = (ai - ai_ref).norm();
  out.ts_off_thorax_m = ellipsoid_ ? signed_distance(*ellipsoid_, ts) : kNaN;
  out.ai_off_thorax_m = ellipsoid_ ? signed_distance(*ellipsoid_, ai) : kNaN;
  out.ai_spine_m = line_distance(ai, c7_, t8_);
  out.ai_spine_reference_m = line_distance(ai_ref, c7_, t8_);
  out.ai_spine_in_range = std::abs(out.ai_spine_m - out.ai_spine_reference_m) <= options_.slide_tolerance_m;

  if (truth) {
    out.truth_error = difference(out.solved, truth->girdle);
    out.ts_truth_m = (site(ts_) - to_world * truth->point(sim::TruthPoint::trigonum_spinae)).norm();
    out.ai_truth_m = (site(ai_) - to_world * truth->point(sim::TruthPoint::angulus_inferior)).norm();
  }
  return out;
}

RealismSummary summarize(const std::vector<FrameRealism>& frames, anatomy::RhythmModel rhythm) {
  RealismSummary s;
  s.frames = frames.size();
  s.rhythm = rhythm;
  Acc pro, up, tilt, cel, cre, tsr, air, tso, aio, spine;
  Acc tpro, tup, ttilt, tcel, tcre, tts, tai;
  bool ellipsoid = false;
  s.ai_spine_min = frames.empty() ? 0.0 : std::numeric_limits<double>::infinity();
  for (const auto& f : frames) {
    s.max_elevation = std::max(s.max_elevation, f.humerothoracic.elevation);
    s.elevated_frames += f.humerothoracic.elevation >= kRealismMinElevation;
    pro.add(f.rhythm_error.scapula_protraction);
    up.add(f.rhythm_error.scapula_upward_rotation);
    tilt.add(f.rhythm_error.scapula_posterior_tilt);
    cel.add(f.rhythm_error.clavicle_elevation);
    cre.add(f.rhythm_error.clavicle_retraction);
    tsr.add(f.ts_from_rhythm_m);
    air.add(f.ai_from_rhythm_m);
    if (std::isfinite(f.ts_off_thorax_m)) ellipsoid = true;
    tso.add(f.ts_off_thorax_m);
    aio.add(f.ai_off_thorax_m);
    spine.add(f.ai_spine_m);
    s.ai_spine_min = std::min(s.ai_spine_min, f.ai_spine_m);
    if (!f.ai_spine_in_range) ++s.ai_spine_out_of_range;
    if (f.truth_error) {
      ++s.truth_frames;
      tpro.add(f.truth_error->scapula_protraction);
      tup.add(f.truth_error->scapula_upward_rotation);
      ttilt.add(f.truth_error->scapula_posterior_tilt);
      tcel.add(f.truth_error->clavicle_elevation);
      tcre.add(f.truth_error->clavicle_retraction);
      tts.add(f.ts_truth_m);
      tai.add(f.ai_truth_m);
    }
  }
  s.scapula_protraction = pro.finish();
  s.scapula_upward_rotation = up.finish();
  s.scapula_posterior_tilt = tilt.finish();
  s.clavicle_elevation = cel.finish();
  s.clavicle_retraction = cre.finish();
  s.ts_from_rhythm = tsr.finish();
  s.ai_from_rhythm = air.finish();
  if (ellipsoid) {
    s.ts_off_thorax = tso.finish();
    s.ai_off_thorax = aio.finish();
  }
  s.ai_spine = spine.finish();
  if (s.truth_frames > 0) {
    s.truth_scapula_protraction = tpro.finish();
    s.truth_scapula_upward_rotation = tup.finish();
    s.truth_scapula_posterior_tilt = ttilt.finish();
    s.truth_clavicle_elevation = tcel.finish();
    s.truth_clavicle_retraction = tcre.finish();
    s.truth_ts = tts.finish();
    s.truth_ai = tai.finish();
  }
  return s;
}

std::optional<RealismReport> evaluate_realism(const model::Skeleton& s, const anatomy::DofModel& dm,
                                              const mocap::MarkerTrial& trial, const ik::TrialSolution& sol,
                                              const sim::GroundTruth* truth, const RealismOptions& options,
                                              std::string* why) {
  const auto ev = RealismEvaluator::make(s, options, why);
  if (!ev) return std::nullopt;
  RealismReport rep;
  rep.ellipsoid = ev->ellipsoid();
  rep.frames.reserve(sol.frames.size());
  const Eigen::Matrix3d to_trial =
      truth ? Eigen::Matrix3d(trial.lab_axes.lab_to_model() * truth->lab_axes.lab_to_model().transpose())
            : Eigen::Matrix3d::Identity();
  model::Pose pose(s);
  model::KinematicsWorkspace fk(s);
  for (std::size_t f = 0; f < sol.frames.size(); ++f) {
    dm.to_pose(sol.q_of(f), pose);
    if (f < sol.placement.size()) {
      pose.root_rotation = sol.placement[f].rotation;
      pose.root_translation = sol.placement[f].translation;
    }
    model::forward_kinematics(s, pose, fk);
    const sim::TruthFrame* tf = nullptr;
    if (truth)
      if (const auto ti = truth->find_frame(sol.frames[f].frame)) tf = &truth->frames[*ti];
    rep.frames.push_back(ev->evaluate(fk, sol.frames[f].frame, tf, to_trial));
  }
  rep.summary = summarize(rep.frames, options.rhythm);
  return rep;
}

}  // namespace rameno::eval
