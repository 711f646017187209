#include "rameno/ik/trial_solver.hpp"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <numbers>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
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
  out.reserve(trial.frame_count());  // one allocation, whatever the selection picks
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

// The first of frames[lo, hi) with enough root markers for the plan's placement, counted from lo;
// hi - lo when none has.
std::size_t first_placeable(const Plan& plan, const mocap::MarkerTrial& trial, const std::vector<std::size_t>& frames,
                            std::size_t lo, std::size_t hi) {
  if (plan.placement.method == PlacementMethod::none) return 0;
  const auto& pb = plan.placement.bindings;
  for (std::size_t i = lo; i < hi; ++i) {
    std::size_t seen = 0;
    for (auto b : pb) seen += trial.at(frames[i], plan.markers[b].marker).allFinite() && plan.markers[b].weight > 0.0;
    if (seen >= 3) return i - lo;
  }
  return hi - lo;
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
  const std::size_t nd = dm.size();
  // Solves frame i (an index into `frames`) into row `row` of `into` (the solution, or a chunk's
  // scratch rows for the frames it solves only to warm up).
  auto solve_into = [&](std::size_t i, TrialSolution& into, std::size_t row, FrameWorkspace& ws, std::span<double> q,
                        int passes) {
    const FrameOutput out{std::span(into.chain_reports).subspan(row * sol.chain_count, sol.chain_count),
                          std::span(into.marker_error_m).subspan(row * sol.marker_count, sol.marker_count),
                          &into.placement[row]};
    int iterations = 0;
    for (int p = 0; p < passes; ++p) {
      into.frames[row] = solve_frame(s, dm, plan, trial, frames[i], q, options, ws, out, task, wb);
      iterations += into.frames[row].iterations;
    }
    into.frames[row].iterations = iterations;
    if (q.data() != into.q.data() + row * nd) std::copy(q.begin(), q.end(), into.q.begin() + static_cast<std::ptrdiff_t>(row * nd));
    const std::size_t d = ++done;
    if (progress) progress(d, n);
  };
  auto scratch_rows = [&](std::size_t rows) {
    TrialSolution t;
    t.frames.resize(rows);
    t.q.assign(rows * nd, 0.0);
    t.placement.resize(rows);
    t.chain_reports.resize(rows * sol.chain_count);
    t.marker_error_m.assign(rows * sol.marker_count, 0.0);
    return t;
  };

  // The warm start over frames [lo, hi): each frame from the solution of the last frame that
  // converged (the rest pose until one has), so that a frame that failed does not hand its posture
  // on. Frames before the first one whose root can be placed are solved last, backwards from it, so
  // that they too can keep its placement (solve_frame). Frames [lo, keep) only warm the path up:
  // they go to `warm` (row i - lo), the others to the solution.
  auto warm_path = [&](std::size_t lo, std::size_t keep, std::size_t hi, TrialSolution& warm) {
    FrameWorkspace ws(s, dm, plan, wb);
    std::vector<double> q(nd, 0.0), start(nd, 0.0);
    const std::size_t first = lo + first_placeable(plan, trial, frames, lo, hi);
    auto solve_at = [&](std::size_t i) {
      std::copy(start.begin(), start.end(), q.begin());
      // The whole-body solve's first frame starts from rest, far from its solution (its held chains
      // by DLS, capped by the iteration limit): it is solved twice, the second time from the first
      // pass's posture, so that the frames after it do not inherit a chain the first pass left short
      // of its markers (measured on a real propulsion trial: a head marker 230 mm off in the first
      // frame with one pass, as close as the next frame's with two).
      const int passes = options.solver == SolverKind::lm && i == first ? 2 : 1;
      if (i < keep) solve_into(i, warm, i - lo, ws, q, passes);
      else solve_into(i, sol, i, ws, q, passes);
      const FrameResult& r = i < keep ? warm.frames[i - lo] : sol.frames[i];
      if (r.converged) std::copy(q.begin(), q.end(), start.begin());
    };
    for (std::size_t i = first; i < hi; ++i) solve_at(i);
    if (first > lo && first < hi) {
      const mocap::RigidTransform& p = first < keep ? warm.placement[first - lo] : sol.placement[first];
      ws.pose.root_rotation = p.rotation;
      ws.pose.root_translation = p.translation;
      const double* qf = first < keep ? &warm.q[(first - lo) * nd] : &sol.q[first * nd];
      std::copy_n(qf, nd, start.begin());
      for (std::size_t i = first; i-- > lo;) solve_at(i);
    }
  };

  const std::size_t chunk = options.chunk_frames, overlap = options.chunk_overlap;
  if (options.start == StartPose::previous && (chunk == 0 || n <= chunk + overlap)) {
    TrialSolution none;
    warm_path(0, 0, n, none);
  } else if (options.start == StartPose::previous) {
    // Chunks of `chunk` frames, each warm within itself from `overlap` frames before its start, in
    // parallel; then, seam by seam in order, the solution is stitched: where a chunk's warm-up has
    // not met the previous chunk's path at the frame before its start, the previous path goes on
    // into the chunk, frame by frame, until the two agree, and the chunk's frames are kept from
    // there. The answer depends on the chunk size but not on the thread count (each chunk has a
    // workspace of its own); docs/SOLVERS.md gives the measurements.
    const std::size_t chunks = (n + chunk - 1) / chunk;
    std::vector<TrialSolution> warm(chunks);
    tbb::task_arena arena(std::max(1, options.threads));
    arena.execute([&] {
      tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t c) {
        const std::size_t b = c * chunk, e = std::min(n, b + chunk), lo = c == 0 ? 0 : b - std::min(b, overlap);
        warm[c] = scratch_rows(b - lo);
        warm_path(lo, b, e, warm[c]);
      }, tbb::simple_partitioner());
    });
    // Two paths meet at a frame when every marker is within 0.1 mm of the distance from its Site it
    // has on the other path — the same optimum — and, once each joint's angles are written as on the
    // other path (the same rotation: a three-DOF joint has two sets of Euler angles for it, and every
    // angle its whole turns), every DOF is within 0.02 rad (1.1°) of the other path's: a DOF the
    // markers hardly see, such as a forearm's twist, keeps what its path gave it. From there the
    // chunk's frames are kept, written as on the path they join, so that the curves stay continuous.
    constexpr double kMeetMarker = 1e-4, kMeetDof = 0.02, kTurn = 2.0 * std::numbers::pi, kPi = std::numbers::pi;
    const std::size_t nm = sol.marker_count;
    struct Rewrite {
      std::vector<std::uint8_t> branch;  ///< per joint: 0 as is, 1 (a+π, π−b, c+π), 2 (a+π, −b, c+π)
      std::vector<double> turns;         ///< per DOF, added after the branch
    };
    auto branch_of = [&](std::span<double> q, const anatomy::JointDofs& jd, std::uint8_t k) {
      if (k == 0) return;
      const auto f = static_cast<std::size_t>(jd.first);
      q[f] += kPi;
      q[f + 1] = k == 1 ? kPi - q[f + 1] : -q[f + 1];
      q[f + 2] += kPi;
    };
    std::vector<double> trial_q(nd);
    // How to write `own` (a frame of the chunk's path) as `ref` (the same frame on the path it
    // joins), into `w` (sized once: the seams allocate nothing per frame); false when the two are
    // not the same posture.
    Rewrite w;
    w.branch.assign(dm.joint_count(), 0);
    w.turns.assign(nd, 0.0);
    auto rewrite_for = [&](const double* ref, const double* own) -> bool {
      std::fill(w.branch.begin(), w.branch.end(), std::uint8_t{0});
      std::copy_n(own, nd, trial_q.begin());
      for (std::size_t j = 0; j < dm.joint_count(); ++j) {
        const anatomy::JointDofs& jd = dm.joint(model::JointId{static_cast<std::int32_t>(j)});
        if (jd.count != 3) continue;
        const auto f = static_cast<std::size_t>(jd.first);
        const Eigen::Quaterniond r0 = dm.joint_rotation(model::JointId{static_cast<std::int32_t>(j)}, trial_q);
        double best = std::numeric_limits<double>::infinity();
        for (std::uint8_t k = 0; k < 3; ++k) {
          const std::array<double, 3> cand{trial_q[f], trial_q[f + 1], trial_q[f + 2]};
          branch_of(trial_q, jd, k);
          const bool same = std::abs(dm.joint_rotation(model::JointId{static_cast<std::int32_t>(j)}, trial_q).dot(r0)) > 1.0 - 1e-12;
          double worst = 0.0;
          for (std::size_t d = f; d < f + 3; ++d) {
            const double delta = ref[d] - trial_q[d];
            worst = std::max(worst, std::abs(delta - kTurn * std::round(delta / kTurn)));
          }
          if (same && worst < best) {
            best = worst;
            w.branch[j] = k;
          }
          std::copy(cand.begin(), cand.end(), trial_q.begin() + static_cast<std::ptrdiff_t>(f));
        }
        branch_of(trial_q, jd, w.branch[j]);
      }
      for (std::size_t d = 0; d < nd; ++d) {
        const double delta = ref[d] - trial_q[d];
        w.turns[d] = std::round(delta / kTurn);
        if (!(std::abs(delta - kTurn * w.turns[d]) <= kMeetDof)) return false;
      }
      return true;
    };
    auto markers_meet = [&](const double* ea, const double* eb) {
      for (std::size_t m = 0; m < nm; ++m)
        if (std::isfinite(ea[m]) != std::isfinite(eb[m]) || (std::isfinite(ea[m]) && !(std::abs(ea[m] - eb[m]) <= kMeetMarker)))
          return false;
      return true;
    };
    auto apply = [&](const Rewrite& rw, std::size_t from, std::size_t e) {
      for (std::size_t i = from; i < e; ++i) {
        std::span<double> q(sol.q.data() + i * nd, nd);
        for (std::size_t j = 0; j < dm.joint_count(); ++j)
          if (rw.branch[j]) branch_of(q, dm.joint(model::JointId{static_cast<std::int32_t>(j)}), rw.branch[j]);
        for (std::size_t d = 0; d < nd; ++d) q[d] += rw.turns[d] * kTurn;
      }
    };
    std::vector<double> q(nd), kept(nd), start(nd);
    TrialSolution scratch = scratch_rows(1);
    for (std::size_t c = 1; c < chunks; ++c) {
      const std::size_t b = c * chunk, e = std::min(n, b + chunk), lo = b - std::min(b, overlap);
      const double* own = &warm[c].q[(b - 1 - lo) * nd];
      if (sol.frames[b - 1].converged && warm[c].frames[b - 1 - lo].converged &&
          markers_meet(&sol.marker_error_m[(b - 1) * nm], &warm[c].marker_error_m[(b - 1 - lo) * nm]))
        if (rewrite_for(&sol.q[(b - 1) * nd], own)) {
          apply(w, b, e);
          continue;
        }
      // Go on along the previous path, from the last frame before b that converged, until it meets
      // the chunk's.
      FrameWorkspace ws(s, dm, plan, wb);
      std::size_t from = b - 1;
      while (from > 0 && !sol.frames[from].converged) --from;
      std::copy_n(&sol.q[from * nd], nd, q.begin());
      ws.pose.root_rotation = sol.placement[b - 1].rotation;
      ws.pose.root_translation = sol.placement[b - 1].translation;
      ws.has_placement = sol.frames[b - 1].placed;
      std::vector<double> kept_errors(nm);
      for (std::size_t i = b; i < e; ++i) {
        std::copy_n(&sol.q[i * nd], nd, kept.begin());
        std::copy_n(&sol.marker_error_m[i * nm], nm, kept_errors.begin());
        const bool chunk_converged = sol.frames[i].converged;
        std::copy(q.begin(), q.end(), start.begin());
        solve_into(i, scratch, 0, ws, q, 1);
        if (chunk_converged && scratch.frames[0].converged && markers_meet(scratch.marker_error_m.data(), kept_errors.data()))
          if (rewrite_for(q.data(), kept.data())) {
            apply(w, i, e);
            break;
          }
        sol.frames[i] = scratch.frames[0];
        sol.placement[i] = scratch.placement[0];
        std::copy_n(scratch.chain_reports.begin(), sol.chain_count,
                    sol.chain_reports.begin() + static_cast<std::ptrdiff_t>(i * sol.chain_count));
        std::copy_n(scratch.marker_error_m.begin(), sol.marker_count,
                    sol.marker_error_m.begin() + static_cast<std::ptrdiff_t>(i * sol.marker_count));
        std::copy(q.begin(), q.end(), sol.q.begin() + static_cast<std::ptrdiff_t>(i * nd));
        if (!scratch.frames[0].converged) std::copy(start.begin(), start.end(), q.begin());  // a failed frame does not hand its posture on
      }
    }
  } else if (options.threads <= 1) {
    FrameWorkspace ws(s, dm, plan, wb);
    for (std::size_t i = 0; i < n; ++i) {
      std::span<double> q(sol.q.data() + i * nd, nd);
      std::fill(q.begin(), q.end(), 0.0);
      solve_into(i, sol, i, ws, q, 1);
    }
  } else {
    tbb::task_arena arena(options.threads);
    tbb::enumerable_thread_specific<FrameWorkspace> workspaces([&] { return FrameWorkspace(s, dm, plan, wb); });
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4), [&](const tbb::blocked_range<std::size_t>& r) {
        FrameWorkspace& ws = workspaces.local();
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
          std::span<double> q(sol.q.data() + i * nd, nd);
          std::fill(q.begin(), q.end(), 0.0);
          solve_into(i, sol, i, ws, q, 1);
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
