#include "rameno/ik/smoothing.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "rameno/anatomy/joint_model.hpp"
#include "rameno/math/angle.hpp"
#include "rameno/math/euler.hpp"

namespace rameno::ik {

namespace {

// A sample without a measurement in a series (math/kalman.hpp).
constexpr double kNoMeasurement = std::numeric_limits<double>::quiet_NaN();

// Where each solved frame sits on the grid of its frame numbers: frame numbers strictly
// increasing, the grid step their greatest common difference. Frame numbers that are not (or a
// grid more than ten times the frames long) fall back to one sample per frame.
struct Grid {
  std::vector<std::size_t> sample;  // per solved frame
  std::size_t length = 0;
  std::int64_t step = 1;
};

Grid grid_of(const TrialSolution& sol) {
  Grid g;
  const std::size_t n = sol.frames.size();
  g.sample.resize(n);
  std::int64_t step = 0;
  bool increasing = true;
  for (std::size_t i = 1; i < n; ++i) {
    const std::int64_t d = sol.frames[i].frame - sol.frames[i - 1].frame;
    if (d <= 0) increasing = false;
    else step = std::gcd(step, d);
  }
  if (increasing && step > 0) {
    const auto span = static_cast<std::size_t>((sol.frames.back().frame - sol.frames.front().frame) / step) + 1;
    if (span <= 10 * n) {
      g.step = step;
      g.length = span;
      for (std::size_t i = 0; i < n; ++i)
        g.sample[i] = static_cast<std::size_t>((sol.frames[i].frame - sol.frames.front().frame) / step);
      return g;
    }
  }
  g.length = n;
  std::iota(g.sample.begin(), g.sample.end(), std::size_t{0});
  return g;
}

// Seconds between grid samples: the step over the rate; else the median spacing of the frames'
// times per grid sample; else 1 (the smoothed curves do not depend on it, only the reported q).
double sample_interval(const TrialSolution& sol, const mocap::MarkerTrial& trial, const Grid& g) {
  if (trial.rate_hz > 0.0 && std::isfinite(trial.rate_hz)) return static_cast<double>(g.step) / trial.rate_hz;
  std::vector<double> d;
  for (std::size_t i = 1; i < sol.frames.size(); ++i) {
    const double dt = sol.frames[i].time - sol.frames[i - 1].time;
    const auto ds = static_cast<double>(g.sample[i]) - static_cast<double>(g.sample[i - 1]);
    if (dt > 0.0 && ds > 0.0) d.push_back(dt / ds);
  }
  if (d.empty()) return 1.0;
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

// Row of the trial for each solved frame (the solution holds frame numbers).
std::vector<std::size_t> trial_rows(const TrialSolution& sol, const mocap::MarkerTrial& trial) {
  const auto& fn = trial.frame_numbers;
  const bool sorted = std::is_sorted(fn.begin(), fn.end());
  std::vector<std::size_t> rows;
  rows.reserve(sol.frames.size());
  for (const auto& fr : sol.frames) {
    const auto it = sorted ? std::lower_bound(fn.begin(), fn.end(), fr.frame) : std::find(fn.begin(), fn.end(), fr.frame);
    if (it == fn.end() || *it != fr.frame)
      throw std::invalid_argument("smooth_trial: frame " + std::to_string(fr.frame) + " is not a frame of the trial");
    rows.push_back(static_cast<std::size_t>(it - fn.begin()));
  }
  return rows;
}

// A chain's effectors had a measurement in the frame (its report has a finite residual).
bool chain_measured(const ChainReport& rep) {
  for (std::size_t e = 0; e < rep.effector_count && e < rep.residual_m.size(); ++e)
    if (std::isfinite(rep.residual_m[e])) return true;
  return false;
}

// The components of one quantity on the grid (component-major; NaN = not measured), and the
// smoothed ones.
struct Components {
  std::size_t count = 0, length = 0;
  std::vector<double> y, out;
  Components(std::size_t c, std::size_t n) : count(c), length(n), y(c * n, kNoMeasurement), out(c * n, kNoMeasurement) {}
  std::span<double> y_of(std::size_t c) { return std::span(y).subspan(c * length, length); }
  std::span<double> out_of(std::size_t c) { return std::span(out).subspan(c * length, length); }
  [[nodiscard]] bool reached(std::size_t g) const { return std::isfinite(out[g]); }
  [[nodiscard]] bool measured(std::size_t g) const { return std::isfinite(y[g]); }
};

// The four components of a rotation's quaternion at grid sample g, its sign kept on the side of
// the previous measurement's.
void put_rotation(Components& c, std::size_t g, Eigen::Quaterniond r, Eigen::Quaterniond& previous) {
  r.normalize();
  if (previous.coeffs().squaredNorm() > 0.0 && r.dot(previous) < 0.0) r.coeffs() = -r.coeffs();
  previous = r;
  const double v[4] = {r.w(), r.x(), r.y(), r.z()};
  for (std::size_t k = 0; k < 4; ++k) c.y_of(k)[g] = v[k];
}
Eigen::Quaterniond rotation_at(Components& c, std::size_t g) {
  return Eigen::Quaterniond(c.out_of(0)[g], c.out_of(1)[g], c.out_of(2)[g], c.out_of(3)[g]).normalized();
}

// Fits and smooths every component (each its own model and noise by maximum likelihood). Fills
// the fit's figures of `rep`; false, and rep.smoothed false, unless every component was smoothed.
bool smooth_components(Components& c, std::optional<math::KalmanModel> model, double dt, math::KalmanWorkspace& ws,
                       SeriesSmoothing& rep) {
  double sum_r = 0.0, sum_sd2 = 0.0;
  rep.smoothed = true;
  for (std::size_t k = 0; k < c.count; ++k) {
    const std::span<const double> y = c.y_of(k);
    std::optional<math::KalmanNoiseEstimate> est;
    math::KalmanModel m = math::KalmanModel::constant_velocity;
    if (model) {
      m = *model;
      est = math::estimate_kalman_noise(y, m, dt);
    } else {
      // Both models have two noise parameters and their likelihoods count the same innovations.
      const auto cv = math::estimate_kalman_noise(y, math::KalmanModel::constant_velocity, dt);
      const auto ca = math::estimate_kalman_noise(y, math::KalmanModel::constant_acceleration, dt);
      const bool take_ca = ca && (!cv || ca->log_likelihood > cv->log_likelihood);
      m = take_ca ? math::KalmanModel::constant_acceleration : math::KalmanModel::constant_velocity;
      est = take_ca ? ca : cv;
    }
    rep.models.push_back(m);
    if (!est) {
      rep.noise.push_back({});
      rep.smoothed = false;
      continue;
    }
    rep.noise.push_back(est->noise);
    rep.at_bound = rep.at_bound || est->at_bound;
    const math::KalmanRun run = math::rts_smooth(y, c.out_of(k), m, dt, est->noise, ws);
    rep.smoothed = rep.smoothed && run.changed;
    sum_r += est->noise.r;
    sum_sd2 += run.sd * run.sd;
  }
  const double n = static_cast<double>(c.count);
  const double f = rep.kind == SeriesSmoothing::Kind::rotation ? 4.0 / 3.0 : 1.0 / n;
  rep.noise_sd = std::sqrt(f * sum_r);
  rep.smoothed_sd = std::sqrt(f * sum_sd2);
  return rep.smoothed;
}

void finish_change(SeriesSmoothing& rep, double sum_sq) {
  rep.change_rms = rep.measured_frames ? std::sqrt(sum_sq / static_cast<double>(rep.measured_frames)) : 0.0;
}

// The root placement, smoothed: the path of the root joint's centre (not of the model's origin,
// which the rotation's noise would swing on a lever of the pelvis height) and the rotation.
void smooth_root(TrialSolution& sol, const Eigen::Vector3d& centre, const Grid& grid, const TrialSmoothingOptions& options,
                 double dt, math::KalmanWorkspace& ws, TrialSmoothingReport& report) {
  const std::size_t n = sol.frames.size();
  Components pos(3, grid.length), rot(4, grid.length);
  Eigen::Quaterniond previous(0, 0, 0, 0);
  SeriesSmoothing rp{.label = "root.position", .kind = SeriesSmoothing::Kind::position};
  SeriesSmoothing rr{.label = "root.rotation", .kind = SeriesSmoothing::Kind::rotation};
  for (std::size_t i = 0; i < n; ++i) {
    if (!sol.frames[i].placed) continue;
    const mocap::RigidTransform& p = sol.placement[i];
    const Eigen::Vector3d c = p.rotation * centre + p.translation;
    for (std::size_t k = 0; k < 3; ++k) pos.y_of(k)[grid.sample[i]] = c[static_cast<Eigen::Index>(k)];
    put_rotation(rot, grid.sample[i], p.rotation, previous);
    ++rp.measured_frames;
  }
  rr.measured_frames = rp.measured_frames;
  const bool ok = smooth_components(pos, options.model, dt, ws, rp) & smooth_components(rot, options.model, dt, ws, rr);
  if (ok) {
    double sq_p = 0.0, sq_r = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t g = grid.sample[i];
      if (!pos.reached(g)) continue;  // before the first or after the last placement
      mocap::RigidTransform& p = sol.placement[i];
      const Eigen::Quaterniond r = rotation_at(rot, g);
      const Eigen::Vector3d c(pos.out_of(0)[g], pos.out_of(1)[g], pos.out_of(2)[g]);
      if (pos.measured(g)) {
        sq_p += (c - (p.rotation * centre + p.translation)).squaredNorm();
        const double a = r.angularDistance(p.rotation);
        sq_r += a * a;
      } else {
        ++rp.bridged_frames;
        ++rr.bridged_frames;
      }
      p.rotation = r;
      p.translation = c - r * centre;
    }
    finish_change(rp, sq_p);
    finish_change(rr, sq_r);
  } else {  // a root that cannot be smoothed in every component is left as solved
    rp.smoothed = rr.smoothed = false;
  }
  report.series.push_back(std::move(rp));
  report.series.push_back(std::move(rr));
}

}  // namespace

TrialSmoothingReport smooth_trial(const model::Skeleton& s, const anatomy::DofModel& dm, const Plan& plan,
                                  const mocap::MarkerTrial& trial, TrialSolution& sol,
                                  const TrialSmoothingOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t n = sol.frames.size();
  if (sol.dof_count != dm.size() || sol.q.size() != n * dm.size() || sol.placement.size() != n ||
      sol.marker_count != plan.markers.size() || sol.marker_error_m.size() != n * plan.markers.size())
    throw std::invalid_argument("smooth_trial: the solution was not solved on this DOF model and plan");
  const bool reports = sol.chain_count == plan.chains.size() && sol.chain_reports.size() == n * plan.chains.size();

  TrialSmoothingReport report;
  report.model = options.model;
  report.limits = options.limits;
  report.root = options.root;
  if (n == 0) return report;
  const Grid grid = grid_of(sol);
  const double dt = report.sample_interval_s = sample_interval(sol, trial, grid);
  const std::vector<std::size_t> rows = trial_rows(sol, trial);
  const std::vector<double> solved = sol.q;

  // The chains that move each DOF (none: the DOF is not solved, and not smoothed).
  std::vector<std::vector<std::size_t>> chains_of(dm.size());
  for (std::size_t c = 0; c < plan.chains.size(); ++c)
    for (auto d : plan.chains[c].dofs) {
      auto& v = chains_of[static_cast<std::size_t>(d.value)];
      if (std::find(v.begin(), v.end(), c) == v.end()) v.push_back(c);
    }
  std::vector<bool> frame_ok(n);
  for (std::size_t i = 0; i < n; ++i)
    frame_ok[i] = sol.frames[i].placed && sol.frames[i].criterion != StopCriterion::no_data;

  math::KalmanWorkspace ws;
  std::vector<char> measured(n);  // the current joint's measurements
  std::vector<char> dof_measured(n * dm.size(), 0);
  std::vector<DofSmoothing> dof_reports(dm.size());
  for (std::size_t jj = 0; jj < dm.joint_count(); ++jj) {
    const model::JointId j{static_cast<std::int32_t>(jj)};
    const anatomy::JointDofs& jd = dm.joint(j);
    std::vector<std::size_t> dofs, chains;
    for (std::int32_t k = 0; k < jd.count; ++k) {
      const auto d = static_cast<std::size_t>(jd.first + k);
      if (chains_of[d].empty()) continue;
      dofs.push_back(d);
      for (auto c : chains_of[d])
        if (std::find(chains.begin(), chains.end(), c) == chains.end()) chains.push_back(c);
    }
    if (dofs.empty()) continue;
    std::size_t count = 0;
    for (std::size_t i = 0; i < n; ++i) {
      bool m = frame_ok[i];
      if (m && reports)
        m = std::any_of(chains.begin(), chains.end(),
                        [&](std::size_t c) { return chain_measured(sol.chain_reports[i * sol.chain_count + c]); });
      measured[i] = m;
      count += m;
      for (auto d : dofs) dof_measured[i * dm.size() + d] = m;
    }
    auto q_of = [&](std::size_t i) { return std::span<double>(sol.q.data() + i * sol.dof_count, sol.dof_count); };

    if (jd.count == 3 && dofs.size() == 3) {
      // The rotation, back to the joint's Euler angles nearest the solver's.
      SeriesSmoothing rep{.label = s.joint(j).name, .kind = SeriesSmoothing::Kind::rotation};
      rep.measured_frames = count;
      Components c(4, grid.length);
      Eigen::Quaterniond previous(0, 0, 0, 0);
      for (std::size_t i = 0; i < n; ++i)
        if (measured[i]) put_rotation(c, grid.sample[i], dm.joint_rotation(j, q_of(i)), previous);
      if (smooth_components(c, options.model, dt, ws, rep)) {
        const math::EulerFrame ef = anatomy::joint_euler_frame(dm, j);
        double sq = 0.0;
        for (std::size_t i = 0; i < n; ++i) {
          const std::size_t g = grid.sample[i];
          if (!c.reached(g)) continue;
          const Eigen::Quaterniond r = rotation_at(c, g);
          const std::span<double> q = q_of(i);
          const auto f = static_cast<std::size_t>(jd.first);
          const Eigen::Vector3d ref(q[f], q[f + 1], q[f + 2]);
          if (c.measured(g)) {
            const double a = r.angularDistance(dm.joint_rotation(j, q));
            sq += a * a;
          } else {
            ++rep.bridged_frames;
          }
          const Eigen::Vector3d a = math::euler_closest(ef.sequence(), ef.decompose(r), ref);
          for (std::size_t k = 0; k < 3; ++k) q[f + k] = a[static_cast<Eigen::Index>(k)];
        }
        finish_change(rep, sq);
      }
      for (auto d : dofs) {
        dof_reports[d].series = report.series.size();
        dof_reports[d].smoothed = rep.smoothed;
      }
      report.series.push_back(std::move(rep));
      continue;
    }

    // One or two DOFs: each angle on its own, unwrapped towards the previous measurement.
    for (auto d : dofs) {
      const anatomy::DofIndex di{static_cast<std::int32_t>(d)};
      SeriesSmoothing rep{.label = dm.label(s, di), .kind = SeriesSmoothing::Kind::angle};
      rep.measured_frames = count;
      Components c(1, grid.length);
      double previous = kNoMeasurement;
      for (std::size_t i = 0; i < n; ++i) {
        const double v = q_of(i)[d];
        if (!measured[i] || !std::isfinite(v)) continue;
        previous = std::isfinite(previous) ? math::unwrap_angle(v, previous) : v;
        c.y[grid.sample[i]] = previous;
      }
      if (smooth_components(c, options.model, dt, ws, rep)) {
        double sq = 0.0;
        for (std::size_t i = 0; i < n; ++i) {
          const std::size_t g = grid.sample[i];
          if (!c.reached(g)) continue;  // before the first or after the last measurement
          if (c.measured(g)) sq += (c.out[g] - c.y[g]) * (c.out[g] - c.y[g]);
          else ++rep.bridged_frames;
          q_of(i)[d] = c.out[g];
        }
        finish_change(rep, sq);
      }
      dof_reports[d].series = report.series.size();
      dof_reports[d].smoothed = rep.smoothed;
      report.series.push_back(std::move(rep));
    }
  }
  if (options.root) smooth_root(sol, s.joint(s.root()).center, grid, options, dt, ws, report);

  // Limits: the DOFs whose range depends on another's angle (the second-swing rule) after the
  // others, so that they are judged by the clamped controller.
  std::vector<std::size_t> order;
  for (std::size_t pass = 0; pass < 2; ++pass)
    for (std::size_t d = 0; d < dm.size(); ++d) {
      const anatomy::DofIndex di{static_cast<std::int32_t>(d)};
      if (dof_reports[d].smoothed && dm.flip_controller(di).has_value() == (pass == 1)) order.push_back(d);
    }
  for (std::size_t i = 0; i < n && options.limits; ++i) {
    const std::span<double> q(sol.q.data() + i * sol.dof_count, sol.dof_count);
    for (const std::size_t d : order) {
      const double before = q[d];
      dm.clamp(anatomy::DofIndex{static_cast<std::int32_t>(d)}, q);
      // clamp returns the representative nearest the range's middle: only a real move counts.
      if (std::abs(std::remainder(q[d] - before, math::kTwoPi)) > 1e-12) ++dof_reports[d].clamped_frames;
    }
  }
  for (std::size_t d = 0; d < dm.size(); ++d) {
    if (chains_of[d].empty()) continue;
    DofSmoothing& r = dof_reports[d];
    r.dof = anatomy::DofIndex{static_cast<std::int32_t>(d)};
    r.label = dm.label(s, r.dof);
    double sq = 0.0;
    std::size_t m = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!dof_measured[i * dm.size() + d]) continue;
      const double e = std::remainder(sol.q[i * sol.dof_count + d] - solved[i * sol.dof_count + d], math::kTwoPi);
      sq += e * e;
      ++m;
    }
    r.change_rms_rad = m ? std::sqrt(sq / static_cast<double>(m)) : 0.0;
    report.dofs.push_back(std::move(r));
  }

  // The marker errors of the smoothed motion; frames whose root was not placed keep NaN.
  if (sol.solver_marker_error_m.empty()) sol.solver_marker_error_m = sol.marker_error_m;
  model::Pose pose(s);
  model::KinematicsWorkspace fk(s);
  for (std::size_t i = 0; i < n; ++i) {
    if (!sol.frames[i].placed) continue;
    pose.root_rotation = sol.placement[i].rotation;
    pose.root_translation = sol.placement[i].translation;
    dm.to_pose(sol.q_of(i), pose);
    model::forward_kinematics(s, pose, fk);
    marker_errors(plan, trial, rows[i], fk, std::span(sol.marker_error_m).subspan(i * sol.marker_count, sol.marker_count));
  }
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

TrialSmoothingReport smooth_trial(const SolveProblem& p, TrialSolution& solution, const TrialSmoothingOptions& options) {
  return smooth_trial(p.skeleton, p.dofs(), p.plan, p.trial, solution, options);
}

}  // namespace rameno::ik
