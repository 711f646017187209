#include "rameno/ik/trial_solver.hpp"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

#include "rameno/core/names.hpp"

namespace rameno::ik {

namespace {
std::optional<std::int64_t> parse_int(std::string_view t) {
  while (!t.empty() && t.front() == ' ') t.remove_prefix(1);
  while (!t.empty() && t.back() == ' ') t.remove_suffix(1);
  std::int64_t v = 0;
  const auto* end = t.data() + t.size();
  auto [p, ec] = std::from_chars(t.data(), end, v);
  if (ec != std::errc() || p != end || t.empty()) return std::nullopt;
  return v;
}
}  // namespace

std::optional<FrameSelection> FrameSelection::parse(std::string_view text, std::string* why) {
  auto fail = [&](const std::string& m) -> std::optional<FrameSelection> {
    if (why) *why = m;
    return std::nullopt;
  };
  FrameSelection sel;
  const auto c1 = text.find(':');
  if (c1 == std::string_view::npos) {
    const auto v = parse_int(text);
    if (!v) return fail("frame selection \"" + std::string(text) + "\" should be start:stop[:step], e.g. 80:1200:10");
    sel.start = sel.stop = *v;
    return sel;
  }
  const auto c2 = text.find(':', c1 + 1);
  const std::string_view a = text.substr(0, c1);
  const std::string_view b = text.substr(c1 + 1, c2 == std::string_view::npos ? std::string_view::npos : c2 - c1 - 1);
  const std::string_view c = c2 == std::string_view::npos ? std::string_view{} : text.substr(c2 + 1);
  if (a.empty()) sel.open_start = true;
  else if (auto v = parse_int(a)) sel.start = *v;
  else return fail("frame selection \"" + std::string(text) + "\": start \"" + std::string(a) + "\" is not a whole number");
  if (b.empty()) sel.open_stop = true;
  else if (auto v = parse_int(b)) sel.stop = *v;
  else return fail("frame selection \"" + std::string(text) + "\": stop \"" + std::string(b) + "\" is not a whole number");
  if (!c.empty()) {
    const auto v = parse_int(c);
    if (!v || *v <= 0) return fail("frame selection \"" + std::string(text) + "\": step must be a whole number >= 1");
    sel.step = *v;
  }
  if (!sel.open_start && !sel.open_stop && sel.stop < sel.start)
    return fail("frame selection \"" + std::string(text) + "\": stop is before start");
  return sel;
}

std::vector<std::size_t> FrameSelection::pick(const mocap::MarkerTrial& trial) const {
  std::vector<std::size_t> out;
  if (trial.frame_count() == 0) return out;
  const std::int64_t first = open_start ? trial.frame_numbers.front() : start;
  const std::int64_t last = open_stop ? std::numeric_limits<std::int64_t>::max() : stop;
  for (std::size_t f = 0; f < trial.frame_count(); ++f) {
    const std::int64_t n = trial.frame_numbers[f];
    if (n < first || n > last) continue;
    if ((n - first) % step != 0) continue;
    out.push_back(f);
  }
  return out;
}

FrameWorkspace::FrameWorkspace(const model::Skeleton& s, const anatomy::DofModel& dm, const Plan& plan,
                               const WholeBody* wb)
    : fk(s), pose(s) {
  if (wb) {
    whole_body.emplace(s, dm, *wb);
    whole_body_targets.resize(wb->markers().size());
  }
  ccd.resize(s, dm);
  dls.resize(s, dm);
  targets.resize(kMaxEffectors);
  model_points.resize(plan.placement.bindings.size());
  measured_points.resize(plan.placement.bindings.size());
  weights.resize(plan.placement.bindings.size());
}

namespace {
// A span of FrameOutput is empty (not wanted) or holds one element per chain or bound marker.
void check_room(std::size_t room, std::size_t wanted, const char* what) {
  if (room != 0 && room != wanted)
    throw std::invalid_argument("solve_frame: room for " + std::to_string(room) + " " + what + " where the plan has " +
                                std::to_string(wanted));
}
}  // namespace

namespace {

// The frame's verdict from its chains' (FrameResult::criterion): the first chain that did not
// converge names it; when every chain converged, the one that converged least strictly (the
// largest criterion, tolerance > cost > step > gradient) among those that had markers to solve.
struct ChainsVerdict {
  bool converged = true;
  StopCriterion criterion = StopCriterion::no_data;  ///< no_data while no chain had markers
  void add(const ChainReport& rep) {
    if (!converged) return;
    if (!rep.converged) {
      converged = false;
      criterion = rep.criterion;
    } else if (rep.criterion != StopCriterion::no_data &&
               (criterion == StopCriterion::no_data || rep.criterion > criterion)) {
      criterion = rep.criterion;
    }
  }
};

// The plan's chains in order, each from the posture its ancestors reached (ws.fk current for q on
// entry, and on return). Adds the iterations; returns the chains' verdict.
// `only`, when given, picks the chains to solve (the others are left as they are).
ChainsVerdict solve_chains(const model::Skeleton& s, const anatomy::DofModel& dm, const Plan& plan,
                           const mocap::MarkerTrial& trial, std::size_t f, std::span<double> q,
                           const TrialSolveOptions& options, FrameWorkspace& ws, const FrameOutput& out,
                           const RhythmTask* rhythm, int& iterations, const std::vector<bool>* only = nullptr) {
  const bool jacobian = options.solver != SolverKind::ccd;
  const DlsOptions dls_options = jacobian ? effective_dls_options(options) : DlsOptions{};
  ChainsVerdict verdict;
  for (std::size_t c = 0; c < plan.chains.size(); ++c) {
    if (only && !(*only)[c]) continue;
    const Chain& chain = plan.chains[c];
    const auto& bind = plan.effector_markers[c];
    for (std::size_t e = 0; e < bind.size(); ++e) {
      ws.targets[e].position = trial.at(f, plan.markers[bind[e]].marker);
      ws.targets[e].orientation.reset();
    }
    const ParentFrame parent = parent_frame(s, ws.pose, ws.fk, chain.top);
    const std::span<const Target> targets(ws.targets.data(), bind.size());
    // The thorax stays where the chains before this one put it, unless this chain moves it.
    const Eigen::Matrix3d* thorax =
        rhythm ? &ws.fk.joint_rotation[static_cast<std::size_t>(rhythm->frames().thorax.value)] : nullptr;
    const ChainReport rep =
        jacobian ? solve_dls(s, dm, chain, targets, parent, q, options.common, dls_options, ws.dls, rhythm, thorax)
                 : solve_ccd(s, dm, chain, targets, parent, q, options.common, options.ccd, ws.ccd);
    if (!out.chain_reports.empty()) out.chain_reports[c] = rep;
    iterations += rep.iterations;
    verdict.add(rep);
    for (auto j : chain.joints) ws.pose.joint_rotations[static_cast<std::size_t>(j.value)] = dm.joint_rotation(j, q);
    model::forward_kinematics_subtree(s, ws.pose, chain.top, ws.fk);
  }
  return verdict;
}

// Chain reports after a whole-body solve: each chain's effector residuals; a held chain's own
// solve (iterations, verdict), every other chain the joint solve's (the frame's total is in
// FrameResult).
void report_chains(const Plan& plan, const mocap::MarkerTrial& trial, std::size_t f,
                   const model::KinematicsWorkspace& fk, const WholeBodyReport& rep, const std::vector<bool>& held,
                   bool presolved_all, const FrameOutput& out) {
  if (out.chain_reports.empty()) return;
  for (std::size_t c = 0; c < plan.chains.size(); ++c) {
    // A held chain keeps its own solve's report; the others report the joint solve (its iterations
    // on each, after their chain-by-chain warm start's when the frame started from rest).
    ChainReport cr;
    if (held[c]) {
      cr = out.chain_reports[c];
    } else {
      cr.iterations = (presolved_all ? out.chain_reports[c].iterations : 0) + rep.iterations;
      cr.converged = rep.converged();
      cr.criterion = rep.criterion;
    }
    const auto& bind = plan.effector_markers[c];
    cr.effector_count = bind.size();
    for (std::size_t e = 0; e < bind.size(); ++e) {
      const Eigen::Vector3d& m = trial.at(f, plan.markers[bind[e]].marker);
      const auto site = static_cast<std::size_t>(plan.chains[c].effectors[e].site.value);
      cr.residual_m[e] = m.allFinite() ? (fk.site_position[site] - m).norm() : std::numeric_limits<double>::quiet_NaN();
    }
    out.chain_reports[c] = cr;
  }
}

// The first of `frames` (an index into it) with enough root markers for the plan's placement;
// frames.size() when none has.
std::size_t first_placeable(const Plan& plan, const mocap::MarkerTrial& trial, const std::vector<std::size_t>& frames) {
  if (plan.placement.method == PlacementMethod::none) return 0;
  const auto& pb = plan.placement.bindings;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    std::size_t seen = 0;
    for (auto b : pb) seen += trial.at(frames[i], plan.markers[b].marker).allFinite() && plan.markers[b].weight > 0.0;
    if (seen >= 3) return i;
  }
  return frames.size();
}

}  // namespace

DlsOptions effective_dls_options(const TrialSolveOptions& options) {
  DlsOptions d = options.dls;
  d.transpose = options.solver == SolverKind::jt;
  return d;
}

FrameResult solve_frame(const model::Skeleton& s, const anatomy::DofModel& dm, const Plan& plan,
                        const mocap::MarkerTrial& trial, std::size_t f, std::span<double> q,
                        const TrialSolveOptions& options, FrameWorkspace& ws, const FrameOutput& out,
                        const RhythmTask* rhythm, const WholeBody* whole_body) {
  check_room(out.chain_reports.size(), plan.chains.size(), "chain reports");
  check_room(out.marker_errors_m.size(), plan.markers.size(), "marker errors");
  FrameResult r;
  r.frame = trial.frame_numbers[f];
  r.time = f < trial.times.size() ? trial.times[f] : 0.0;

  // 1. Root placement (§7.3.2).
  const auto& pb = plan.placement.bindings;
  if (plan.placement.method == PlacementMethod::none) {
    r.placed = true;
  } else if (plan.placement.method == PlacementMethod::rigid || plan.placement.method == PlacementMethod::robust) {
    for (std::size_t i = 0; i < pb.size(); ++i) {
      const BoundMarker& m = plan.markers[pb[i]];
      ws.model_points[i] = s.site(m.site).position;
      ws.measured_points[i] = trial.at(f, m.marker);
      ws.weights[i] = m.weight;
    }
    const auto res = plan.placement.method == PlacementMethod::robust
                         ? mocap::register_rigid_robust(ws.model_points, ws.measured_points, ws.weights)
                         : mocap::register_rigid(ws.model_points, ws.measured_points, ws.weights);
    if (res) {
      ws.pose.root_rotation = res->transform.rotation;
      ws.pose.root_translation = res->transform.translation;
      r.placed = true;
      r.placement_rms_m = res->rms_residual_m;
    } else if (options.start == StartPose::previous && ws.has_placement) {
      // Fewer than three root markers: with a warm start, the previous frame's orientation is kept
      // and the translation refitted to the root markers still seen (at least one).
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      double w = 0.0;
      for (std::size_t i = 0; i < pb.size(); ++i)
        if (ws.measured_points[i].allFinite() && ws.weights[i] > 0.0) {
          sum += ws.weights[i] * (ws.measured_points[i] - ws.pose.root_rotation * ws.model_points[i]);
          w += ws.weights[i];
        }
      if (w > 0.0) {
        ws.pose.root_translation = sum / w;
        r.placed = true;
        r.placement_held = true;
        double se = 0.0;
        for (std::size_t i = 0; i < pb.size(); ++i)
          if (ws.measured_points[i].allFinite() && ws.weights[i] > 0.0)
            se += ws.weights[i] * (ws.pose.root_rotation * ws.model_points[i] + ws.pose.root_translation -
                                   ws.measured_points[i]).squaredNorm();
        r.placement_rms_m = std::sqrt(se / w);
      }
    }
  } else {
    // The thesis's pelvis triangle: bindings must be r_pelvis, l_pelvis, sacrum_cra (by site name).
    const Eigen::Vector3d* pts[3] = {nullptr, nullptr, nullptr};
    const Eigen::Vector3d* mdl[3] = {nullptr, nullptr, nullptr};
    for (auto b : pb) {
      const BoundMarker& m = plan.markers[b];
      const std::string& n = s.site(m.site).name;
      const int k = n == "r_pelvis" ? 0 : n == "l_pelvis" ? 1 : n == "sacrum_cra" ? 2 : -1;
      if (k >= 0) {
        pts[k] = &trial.at(f, m.marker);
        mdl[k] = &s.site(m.site).position;
      }
    }
    if (pts[0] && pts[1] && pts[2]) {
      const Eigen::Vector3d& root_c = s.joints()[0].center;
      if (auto c = mocap::PelvisCoefficients::from_model(*mdl[0], *mdl[1], *mdl[2], root_c)) {
        if (auto res = mocap::place_pelvis_thesis(*mdl[0], *mdl[1], *mdl[2], root_c, *pts[0], *pts[1], *pts[2], *c)) {
          ws.pose.root_rotation = res->transform.rotation;
          ws.pose.root_translation = res->transform.translation;
          r.placed = true;
          r.placement_rms_m = res->rms_residual_m;
        }
      }
    }
  }
  if (r.placed) ws.has_placement = true;
  if (out.placement) {
    out.placement->rotation = ws.pose.root_rotation;
    out.placement->translation = ws.pose.root_translation;
  }
  if (!r.placed) {
    // Too few root markers in this frame: nothing to solve from; the frame is reported as failed.
    r.criterion = StopCriterion::no_data;
    std::fill(out.chain_reports.begin(), out.chain_reports.end(), ChainReport{});
    std::fill(out.marker_errors_m.begin(), out.marker_errors_m.end(), std::numeric_limits<double>::quiet_NaN());
    return r;
  }

  // 2. The chains in order, each from the posture its ancestors reached; or the whole body at once,
  //    from there when the frame starts from rest.
  dm.to_pose(q, ws.pose);
  model::forward_kinematics(s, ws.pose, ws.fk);
  if (options.solver != SolverKind::lm || plan.chains.empty()) {
    const ChainsVerdict v = solve_chains(s, dm, plan, trial, f, q, options, ws, out, rhythm, r.iterations);
    r.converged = v.converged;
    r.criterion = v.criterion;
  } else {
    if (!whole_body || !ws.whole_body) throw std::invalid_argument("solve_frame: the whole-body solver needs its problem");
    // The held chains on their own first (WholeBody); every chain when the frame starts from rest.
    const bool from_rest = std::all_of(whole_body->dofs().begin(), whole_body->dofs().end(),
                                       [&](anatomy::DofIndex d) { return q[static_cast<std::size_t>(d.value)] == 0.0; });
    TrialSolveOptions first = options;
    first.solver = SolverKind::dls;
    // The held chains are underdetermined (more than three DOFs per marker): solved to their
    // optimum they bend to fit their markers' noise exactly, so they are solved as the thesis's
    // hierarchy does, until every effector is within the tolerance. Measured on a simulated
    // abduction (1 mm noise): humerothoracic 1.24° RMS this way, 1.83° with the spine at its optimum.
    first.common.convergence = Convergence::tolerance;
    const bool all = from_rest && options.lm.chain_warm_start;
    const FrameOutput reports{out.chain_reports, {}, nullptr};  // the chains solved first report themselves
    solve_chains(s, dm, plan, trial, f, q, first, ws, reports, rhythm, r.iterations,
                 all ? nullptr : &whole_body->held_chains());
    for (std::size_t m = 0; m < whole_body->markers().size(); ++m)
      ws.whole_body_targets[m] = trial.at(f, plan.markers[whole_body->markers()[m]].marker);
    const WholeBodyReport rep =
        solve_whole_body(s, dm, *whole_body, ws.whole_body_targets, ws.pose.root_rotation, ws.pose.root_translation, q,
                         options.common, options.lm, *ws.whole_body, rhythm);
    r.iterations += rep.iterations;
    r.converged = rep.converged();
    r.criterion = rep.criterion;
    dm.to_pose(q, ws.pose);
    model::forward_kinematics(s, ws.pose, ws.fk);
    report_chains(plan, trial, f, ws.fk, rep, whole_body->held_chains(), all, out);
  }

  // 3. Per-marker error (OpenSim-style report): every bound marker against its Site.
  if (!out.marker_errors_m.empty()) marker_errors(plan, trial, f, ws.fk, out.marker_errors_m);
  return r;
}

void marker_errors(const Plan& plan, const mocap::MarkerTrial& trial, std::size_t f, const model::KinematicsWorkspace& fk,
                   std::span<double> errors_m) {
  if (errors_m.size() != plan.markers.size())
    throw std::invalid_argument("marker_errors: room for " + std::to_string(errors_m.size()) + " errors where the plan has " +
                                std::to_string(plan.markers.size()) + " markers");
  for (std::size_t b = 0; b < plan.markers.size(); ++b) {
    const Eigen::Vector3d& m = trial.at(f, plan.markers[b].marker);
    const Eigen::Vector3d& site = fk.site_position[static_cast<std::size_t>(plan.markers[b].site.value)];
    errors_m[b] = m.allFinite() ? (site - m).norm() : std::numeric_limits<double>::quiet_NaN();
  }
}

TrialSolution solve_trial(const model::Skeleton& s, const anatomy::DofModel& dm, const Plan& plan,
                          const mocap::MarkerTrial& trial, const TrialSolveOptions& options, const Progress& progress) {
  const std::vector<std::size_t> frames =
      options.frames ? options.frames->pick(trial) : [&] {
        std::vector<std::size_t> all(trial.frame_count());
        for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
        return all;
      }();
  TrialSolution sol;
  const std::size_t n = frames.size();
  sol.frames.resize(n);
  sol.dof_count = dm.size();
  sol.q.assign(n * dm.size(), 0.0);
  sol.placement.resize(n);
  sol.chain_count = plan.chains.size();
  sol.chain_reports.resize(n * plan.chains.size());
  sol.marker_count = plan.markers.size();
  sol.marker_error_m.assign(n * plan.markers.size(), 0.0);

  std::optional<RhythmTask> rhythm;
  if ((options.solver == SolverKind::dls && options.dls.rhythm_weight > 0.0) ||
      (options.solver == SolverKind::lm && options.lm.rhythm_weight > 0.0))
    rhythm.emplace(RhythmTask::for_skeleton(s, options.rhythm_model));
  const RhythmTask* task = rhythm ? &*rhythm : nullptr;
  std::optional<WholeBody> whole_body;
  if (options.solver == SolverKind::lm && !plan.chains.empty()) whole_body.emplace(s, dm, plan);
  const WholeBody* wb = whole_body ? &*whole_body : nullptr;

  const auto t0 = std::chrono::steady_clock::now();
  std::atomic<std::size_t> done{0};
  auto solve_one = [&](std::size_t i, FrameWorkspace& ws, std::span<double> q, int passes = 1) {
    const FrameOutput out{std::span(sol.chain_reports).subspan(i * sol.chain_count, sol.chain_count),
                          std::span(sol.marker_error_m).subspan(i * sol.marker_count, sol.marker_count),
                          &sol.placement[i]};
    int iterations = 0;
    for (int p = 0; p < passes; ++p) {
      sol.frames[i] = solve_frame(s, dm, plan, trial, frames[i], q, options, ws, out, task, wb);
      iterations += sol.frames[i].iterations;
    }
    sol.frames[i].iterations = iterations;
    const std::size_t d = ++done;
    if (progress) progress(d, n);
  };

  if (options.start == StartPose::previous || options.threads <= 1) {
    FrameWorkspace ws(s, dm, plan, wb);
    // The warm start: the solution of the last frame that converged (the rest pose until one has),
    // so that a frame that failed does not hand its posture on. With a warm start, frames before
    // the first one whose root can be placed are solved last, backwards from it, so that they too
    // can keep its placement (above).
    std::vector<double> q(dm.size(), 0.0), start(dm.size(), 0.0);
    const std::size_t first = options.start == StartPose::previous ? first_placeable(plan, trial, frames) : 0;
    // The whole-body solve's first frame with a warm start starts from rest, far from its solution
    // (its held chains by DLS, capped by the iteration limit): it is solved twice,
    // the second time from the first pass's posture, so that the frames after it do not inherit a
    // chain the first pass left short of its markers (measured on a real propulsion trial: a head
    // marker 230 mm off in the first frame with one pass, as close as the next frame's with two).
    auto solve_at = [&](std::size_t i) {
      std::copy(start.begin(), start.end(), q.begin());
      solve_one(i, ws, q, options.solver == SolverKind::lm && options.start == StartPose::previous && i == first ? 2 : 1);
      std::copy(q.begin(), q.end(), sol.q.begin() + static_cast<std::ptrdiff_t>(i * dm.size()));
      if (options.start == StartPose::previous && sol.frames[i].converged) start = q;
    };
    for (std::size_t i = first; i < n; ++i) solve_at(i);
    if (first > 0 && first < n) {
      ws.pose.root_rotation = sol.placement[first].rotation;
      ws.pose.root_translation = sol.placement[first].translation;
      std::copy_n(sol.q.begin() + static_cast<std::ptrdiff_t>(first * dm.size()), dm.size(), start.begin());
      for (std::size_t i = first; i-- > 0;) solve_at(i);
    }
  } else {
    tbb::task_arena arena(options.threads);
    tbb::enumerable_thread_specific<FrameWorkspace> workspaces([&] { return FrameWorkspace(s, dm, plan, wb); });
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4), [&](const tbb::blocked_range<std::size_t>& r) {
        FrameWorkspace& ws = workspaces.local();
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
          std::span<double> q(sol.q.data() + i * dm.size(), dm.size());
          std::fill(q.begin(), q.end(), 0.0);
          solve_one(i, ws, q);
        }
      });
    });
  }
  sol.solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sol;
}

TrialSolution solve_trial(const SolveProblem& p, const TrialSolveOptions& options, const Progress& progress) {
  return solve_trial(p.skeleton, p.dofs(), p.plan, p.trial, options, progress);
}

namespace {
constexpr NameTable<MultiEffector> kEffectorNames[] = {{MultiEffector::averaging, "averaging"},
                                                                         {MultiEffector::sequential, "sequential"},
                                                                         {MultiEffector::state_averaging, "state"},
                                                                         {MultiEffector::least_squares, "least-squares"}};
constexpr NameTable<StartPose> kStartNames[] = {{StartPose::rest, "rest"}, {StartPose::previous, "previous"}};
constexpr NameTable<PlacementMethod> kPlacementNames[] = {
    {PlacementMethod::rigid, "rigid"},
    {PlacementMethod::robust, "robust"},
    {PlacementMethod::thesis_pelvis, "thesis"},
    {PlacementMethod::none, "none"}};

}  // namespace

std::string_view multi_effector_name(MultiEffector m) { return name_in(kEffectorNames, m); }
std::optional<MultiEffector> parse_multi_effector(std::string_view name) { return value_named(kEffectorNames, name); }
std::string_view start_pose_name(StartPose s) { return name_in(kStartNames, s); }
std::optional<StartPose> parse_start_pose(std::string_view name) { return value_named(kStartNames, name); }
std::string_view placement_method_name(PlacementMethod p) { return name_in(kPlacementNames, p); }
std::optional<PlacementMethod> parse_placement_method(std::string_view name) { return value_named(kPlacementNames, name); }

}  // namespace rameno::ik
