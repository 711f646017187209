// `make bench-compare [BENCH_JSON=FILE]`: rameno against Simbody's Assembler (OpenSim's IK engine)
// on the same 9-DOF SC–AC–GH chain, the same markers and the same frames (docs/PERFORMANCE.md).
//
// The trial is the bundled ABD (data/trials/synthetic: 1400 frames at 200 Hz, 1 mm marker noise,
// soft-tissue artefact) on its subject model with rameno's default joint model. The chain's parent
// (the thorax) is posed per frame as the simulator posed it (ABD.truth.csv); D, EL and EM are
// taken into its frame, where both solvers see a fixed base:
//   rameno:  ik::solve_fast_chain (ik/fast_chain.hpp) at the least-squares optimum (SolverOptions'
//            optimality tests), and for reference ik::solve_dls with the same tests;
//   Simbody: the same joints as nine Pin mobilizers (same centres, axes and composition order),
//            the three markers as one Markers goal of weight 1, Assembler accuracy 1e-5.
// Warm: every frame from the previous solution (Simbody: Assembler::track; rameno: the previous
// solution extrapolated at constant velocity). Cold: the thesis's 113 frames 80:1200:10, each
// from the rest pose (Simbody: assemble() from the default state). Each pass is repeated, the
// solvers interleaved, and the median time taken. Heap allocations inside rameno's timed loops
// are counted by replacing the global operator new.
//
// The upper body: ik::solve_trial with the joint least-squares solve (SolverKind::lm) of every
// chain of the thesis marker set on the same trial, warm, one thread; markers only, and again with
// the shoulder rhythm term of `rameno solve`'s defaults (--rhythm 1).
// The full body: the same solve of every chain of Plug-in Gait's full-body set (39 markers) on the
// humanoid driven by the CMU BVH 16_15 (sim/full_body.hpp, read from ../shared/data: it may not be
// copied into the project), 1 mm noise, warm, one thread; skipped (null) when the file is absent.
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <new>
#include <optional>
#include <string>
#include <vector>

#include "rameno/anatomy/shoulder.hpp"
#include "rameno/ik/dls.hpp"
#include "rameno/ik/fast_chain.hpp"
#include "rameno/ik/problem.hpp"
#include "rameno/ik/trial_solver.hpp"
#include "rameno/io/hanim.hpp"
#include "rameno/io/marker_file.hpp"
#include "rameno/io/marker_set.hpp"
#include "rameno/io/truth.hpp"
#include "rameno/io/bvh.hpp"
#include "rameno/sim/full_body.hpp"
#include "allocation_counter.hpp"
#include "simbody_chain.hpp"

namespace {
std::atomic<long>& g_allocations = rameno_bench::allocations;
}  // namespace

namespace {

using namespace rameno;
using Clock = std::chrono::steady_clock;
ik::FastChainOptions g_fast;  // --damping MU0: the fast solver's initial damping
ik::WholeBodyOptions g_lm;    // --lm-damping MU0: the joint least squares' initial damping
bool g_extrapolate = true;    // --no-extrapolation: warm from the previous solution as it is

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "bench-compare: %s\n", what.c_str());
  std::exit(1);
}

template <class T>
T take(Result<T> r) {
  if (!r.ok()) fail(r.error().to_string());
  return std::move(r).value();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Data {
  model::Skeleton skeleton;
  anatomy::JointModelSet joint_set;
  mocap::MarkerSet set;
  mocap::MarkerTrial trial;
};

Data load(const std::string& dir) {
  Data d;
  d.skeleton = take(io::read_hanim(dir + "/trials/synthetic/ABD.subject.x3d"));
  d.joint_set = anatomy::default_joint_model_set(d.skeleton);
  d.set = take(io::load_marker_set(dir + "/markersets/thesis.json"));
  d.trial = take(io::read_marker_file(dir + "/trials/synthetic/ABD.tsv"));
  return d;
}

const std::vector<std::string> kChainJoints = {"r_sternoclavicular", "r_acromioclavicular", "r_shoulder"};
const std::vector<std::string> kMarkers = {"r_deltoid", "r_elbow_lat", "r_elbow_med"};

// The chain problem both solvers see: per frame, D, EL, EM in the frame of the chain's parent.
struct ChainProblem {
  ik::SolveProblem problem;
  ik::Chain chain;
  ik::ParentFrame base;                          // the parent at rest: model space
  std::vector<std::array<ik::Target, 3>> targets;  // per frame
  std::vector<double> observations;              // frames × 3 markers × 3 (NaN: missing)
  std::vector<std::size_t> cold_frames;          // 80:1200:10
};

ChainProblem make_chain_problem(const Data& d, const std::string& truth_path) {
  ik::ProblemOptions po;
  po.chains = {model::ChainSpec{"spine", {"vl5", "vl4", "vl3", "vl2", "vl1", "vt12", "vt11", "vt10", "vt9", "vt8", "vt7", "vt6", "vt5", "vt4", "vt3", "vt2", "vt1"}, {"vt1"}},
               model::ChainSpec{"shoulder", kChainJoints, kMarkers}};
  ChainProblem c{take(ik::make_solve_problem(d.skeleton, d.set, d.trial, d.joint_set, po)), {}, {}, {}, {}, {}};
  const model::Skeleton& s = c.problem.skeleton;
  const anatomy::DofModel& dm = c.problem.dofs();
  // The thorax of every frame as the simulator posed it (ABD.truth.csv): a base that the markers'
  // noise does not shake, so that the chain's own problem is what both solvers see.
  const sim::GroundTruth truth = take(io::read_truth_csv(truth_path));
  if (truth.frame_count() != c.problem.trial.frame_count()) fail("the truth file does not match the trial");
  std::vector<std::int32_t> truth_dof(truth.dof_labels.size(), -1);
  for (std::size_t i = 0; i < truth.dof_labels.size(); ++i)
    for (std::size_t k = 0; k < dm.size(); ++k)
      if (dm.label(s, anatomy::DofIndex{static_cast<std::int32_t>(k)}) == truth.dof_labels[i]) truth_dof[i] = static_cast<std::int32_t>(k);
  std::vector<model::JointId> js;
  for (const auto& j : kChainJoints) js.push_back(s.joint_id(j));
  std::vector<ik::EndEffector> ee;
  for (const auto& n : kMarkers) ee.push_back(ik::EndEffector{s.site_id(n), 1.0, n});
  c.chain = ik::make_chain(s, dm, "shoulder", js, ee);
  const model::JointId parent = *s.joint(c.chain.top).parent;
  const Eigen::Vector3d parent_center = s.joint(parent).center;
  c.base.rotation.setIdentity();
  c.base.position = parent_center;
  c.base.center = parent_center;
  std::array<std::size_t, 3> column{};
  for (std::size_t m = 0; m < 3; ++m) {
    const auto it = std::find(c.problem.trial.marker_names.begin(), c.problem.trial.marker_names.end(), kMarkers[m]);
    if (it == c.problem.trial.marker_names.end()) fail("the trial lacks " + kMarkers[m]);
    column[m] = static_cast<std::size_t>(it - c.problem.trial.marker_names.begin());
  }
  model::Pose pose(s);
  model::KinematicsWorkspace fk(s);
  const std::size_t frames = truth.frame_count();
  c.targets.resize(frames);
  c.observations.resize(frames * 9);
  for (std::size_t f = 0; f < frames; ++f) {
    pose.root_rotation = truth.frames[f].root_rotation;
    pose.root_translation = truth.frames[f].root_translation;
    std::vector<double> q_truth(dm.size(), 0.0);
    for (std::size_t i = 0; i < truth_dof.size(); ++i)
      if (truth_dof[i] >= 0) q_truth[static_cast<std::size_t>(truth_dof[i])] = truth.dof_angles[f * truth.dof_labels.size() + i];
    dm.to_pose(q_truth, pose);
    model::forward_kinematics(s, pose, fk);
    const auto p = static_cast<std::size_t>(parent.value);
    for (std::size_t m = 0; m < 3; ++m) {
      const Eigen::Vector3d x = c.problem.trial.at(f, column[m]);
      const Eigen::Vector3d local = parent_center + fk.joint_rotation[p].transpose() * (x - fk.joint_position[p]);
      c.targets[f][m].position = local;  // NaN stays NaN: inactive
      for (int k = 0; k < 3; ++k) c.observations[f * 9 + m * 3 + static_cast<std::size_t>(k)] = local[k];
    }
  }
  c.cold_frames = ik::FrameSelection::parse("80:1200:10")->pick(c.problem.trial);
  return c;
}

rameno_compare::SimbodyChain make_simbody(const ChainProblem& c, double accuracy) {
  const model::Skeleton& s = c.problem.skeleton;
  const anatomy::DofModel& dm = c.problem.dofs();
  std::vector<rameno_compare::PinJoint> joints;
  for (std::size_t i = 0; i < kChainJoints.size(); ++i) {
    const model::JointId j = s.joint_id(kChainJoints[i]);
    rameno_compare::PinJoint pj;
    const Eigen::Vector3d center = s.joint(j).center - c.base.center + c.base.position;
    pj.center = {center.x(), center.y(), center.z()};
    pj.parent = static_cast<int>(i) - 1;
    const auto& jd = dm.joint(j);
    for (std::int32_t k = jd.count; k-- > 0;) {  // outermost first: R = R(a_3) R(a_2) R(a_1)
      const Eigen::Vector3d& a = dm.dofs()[static_cast<std::size_t>(jd.first + k)].axis;
      pj.axes.push_back({a.x(), a.y(), a.z()});
    }
    joints.push_back(pj);
  }
  std::vector<rameno_compare::ChainMarker> markers;
  for (const auto& n : kMarkers) {
    const model::Site& site = s.site(s.site_id(n));
    const auto it = std::find(kChainJoints.begin(), kChainJoints.end(), s.joint(site.joint).name);
    if (it == kChainJoints.end()) fail(n + " is not carried by the chain's joints");
    const Eigen::Vector3d off = site.position - s.joint(site.joint).center;
    markers.push_back({static_cast<int>(it - kChainJoints.begin()), {off.x(), off.y(), off.z()}, 1.0});
  }
  return rameno_compare::SimbodyChain(joints, markers, accuracy);
}

struct PassResult {
  double seconds = 0.0;
  double rms_m = 0.0;       // RMS marker distance over the frames and markers
  double iterations = 0.0;  // per frame
  long allocations = 0;
  std::size_t frames = 0;
  bool all_converged = true;
  std::array<long, 7> criteria{};  // frames per StopCriterion
};

// One rameno solver over `frames`: start(i) sets q before the i-th solve, solve(f) solves frame f.
template <class Start, class Solve>
PassResult chain_pass(const std::vector<std::size_t>& frames, Start&& start, Solve&& solve) {
  PassResult r;
  double sum_sq = 0.0;
  long its = 0, markers = 0;
  std::size_t i = 0;
  const long allocs_before = g_allocations.load();
  const auto t0 = Clock::now();
  for (const std::size_t f : frames) {
    start(i++);
    const ik::ChainReport rep = solve(f);
    its += rep.iterations;
    ++r.criteria[static_cast<std::size_t>(rep.criterion)];
    r.all_converged = r.all_converged && rep.converged;
    for (std::size_t m = 0; m < 3; ++m)
      if (std::isfinite(rep.residual_m[m])) {
        sum_sq += rep.residual_m[m] * rep.residual_m[m];
        ++markers;
      }
  }
  r.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  r.allocations = g_allocations.load() - allocs_before;
  r.frames = frames.size();
  r.rms_m = std::sqrt(sum_sq / static_cast<double>(std::max(1L, markers)));
  r.iterations = static_cast<double>(its) / static_cast<double>(frames.size());
  return r;
}

// rameno's fast solver (warm: each frame from the previous solution extrapolated at constant
// velocity; cold: each from rest).
PassResult rameno_pass(const ChainProblem& c, const ik::FastChain& fc, const std::vector<std::size_t>& frames, bool warm,
                       std::vector<double>& q, std::vector<double>& q_prev, std::vector<double>& q_prev2) {
  const ik::SolverOptions common;  // optimality
  std::fill(q.begin(), q.end(), 0.0);
  std::fill(q_prev.begin(), q_prev.end(), 0.0);
  std::fill(q_prev2.begin(), q_prev2.end(), 0.0);
  const auto cols = fc.columns();
  return chain_pass(
      frames,
      [&](std::size_t i) {
        if (!warm) {
          std::fill(q.begin(), q.end(), 0.0);
        } else if (g_extrapolate && i >= 2) {
          for (const auto& col : cols) {
            const auto k = static_cast<std::size_t>(col.q_index);
            q[k] = 2.0 * q_prev[k] - q_prev2[k];
          }
        }
      },
      [&](std::size_t f) {
        const ik::ChainReport rep = ik::solve_fast_chain(fc, c.targets[f], c.base, q, common, g_fast);
        for (const auto& col : cols) {
          const auto k = static_cast<std::size_t>(col.q_index);
          q_prev2[k] = q_prev[k];
          q_prev[k] = q[k];
        }
        return rep;
      });
}

// rameno's DLS at the optimum (the existing solver, for reference): warm from the previous solution.
PassResult dls_pass(const ChainProblem& c, const std::vector<std::size_t>& frames, bool warm, std::vector<double>& q,
                    ik::DlsWorkspace& ws) {
  const ik::SolverOptions common;
  const ik::DlsOptions dls;
  std::fill(q.begin(), q.end(), 0.0);
  return chain_pass(
      frames, [&](std::size_t) { if (!warm) std::fill(q.begin(), q.end(), 0.0); },
      [&](std::size_t f) {
        return ik::solve_dls(c.problem.skeleton, c.problem.dofs(), c.chain, c.targets[f], c.base, q, common, dls, ws);
      });
}

PassResult simbody_pass(const ChainProblem& c, const std::vector<std::size_t>& frames, bool warm, double accuracy) {
  // A fresh assembler per pass: the warm pass tracks from the rest pose as rameno's does. The
  // timed pass only solves; a second, untimed pass (the same deterministic solves) measures the
  // markers' errors, so that Simbody's time holds no reporting.
  PassResult r;
  {
    rameno_compare::SimbodyChain sb = make_simbody(c, accuracy);
    const auto t0 = Clock::now();
    for (const std::size_t f : frames) {
      if (warm) (void)sb.track(&c.observations[f * 9]);
      else (void)sb.assemble_from_rest(&c.observations[f * 9]);
    }
    r.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  }
  rameno_compare::SimbodyChain sb = make_simbody(c, accuracy);
  double sum_sq = 0.0;
  long markers = 0;
  std::array<double, 3> errors{};
  for (const std::size_t f : frames) {
    if (warm) (void)sb.track(&c.observations[f * 9]);
    else (void)sb.assemble_from_rest(&c.observations[f * 9]);
    sb.squared_errors(errors.data());
    for (std::size_t m = 0; m < 3; ++m)
      if (std::isfinite(c.observations[f * 9 + m * 3])) {
        sum_sq += errors[m];
        ++markers;
      }
  }
  r.frames = frames.size();
  r.rms_m = std::sqrt(sum_sq / static_cast<double>(std::max(1L, markers)));
  return r;
}

struct Side {
  std::vector<double> seconds;
  PassResult last;
  void add(const PassResult& p) {
    seconds.push_back(p.seconds);
    last = p;
  }
  [[nodiscard]] double fps() const { return static_cast<double>(last.frames) / median(seconds); }
};

// ik::solve_trial with the joint least squares, warm, one thread, `repeat` times: frames/s (median),
// marker RMS over the jointly solved markers, allocations of the last run, iterations per frame.
struct TrialBench {
  double fps = 0.0, rms_m = 0.0, iterations = 0.0;
  std::size_t frames = 0, dofs = 0, markers = 0;
  long allocations = 0;
  double allocations_per_frame = 0.0;
  bool all_converged = true;
};

TrialBench bench_trial(const ik::SolveProblem& problem, int repeat, double rhythm = 0.0) {
  ik::TrialSolveOptions opt;
  opt.solver = ik::SolverKind::lm;
  opt.start = ik::StartPose::previous;
  opt.threads = 1;
  opt.lm = g_lm;
  opt.lm.rhythm_weight = rhythm * ik::kRhythmMetresPerRadian;
  std::vector<double> secs;
  ik::TrialSolution sol;
  TrialBench b;
  for (int k = 0; k < repeat; ++k) {
    const long before = g_allocations.load();
    sol = ik::solve_trial(problem, opt);
    b.allocations = g_allocations.load() - before;
    secs.push_back(sol.solve_seconds);
  }
  b.frames = sol.frames.size();
  b.fps = static_cast<double>(b.frames) / median(secs);
  // Allocations per frame: two untimed solves of the first quarter and the first half of the
  // frames (one warm path each, below the chunk size); what the set-up allocates cancels out.
  long counted[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    ik::TrialSolveOptions part = opt;
    part.frames = ik::FrameSelection::parse(std::to_string(problem.trial.frame_numbers.front()) + ":" +
                                            std::to_string(problem.trial.frame_numbers.front() +
                                                           static_cast<std::int64_t>(b.frames / (k == 0 ? 4 : 2)) - 1));
    const long before = g_allocations.load();
    (void)ik::solve_trial(problem, part);
    counted[k] = g_allocations.load() - before;
  }
  b.allocations_per_frame = static_cast<double>(counted[1] - counted[0]) / static_cast<double>(b.frames / 2 - b.frames / 4);
  const ik::WholeBody wb(problem.skeleton, problem.dofs(), problem.plan);
  double sum = 0.0;
  long n = 0, its = 0;
  for (std::size_t f = 0; f < sol.frames.size(); ++f) {
    its += sol.frames[f].iterations;
    b.all_converged = b.all_converged && sol.frames[f].converged;
    for (const std::size_t m : wb.markers()) {
      const double e = sol.marker_error_m[f * sol.marker_count + m];
      if (std::isfinite(e)) {
        sum += e * e;
        ++n;
      }
    }
  }
  b.rms_m = std::sqrt(sum / static_cast<double>(std::max(1L, n)));
  b.iterations = static_cast<double>(its) / static_cast<double>(std::max<std::size_t>(1, b.frames));
  b.dofs = wb.dofs().size();
  b.markers = wb.markers().size();
  return b;
}

// The full-body simulated trial as a solve problem, or nullopt when the BVH is absent.
std::optional<ik::SolveProblem> full_body_problem(const std::string& data_dir, const std::string& bvh_path) {
  if (!std::ifstream(bvh_path)) return std::nullopt;
  const model::Skeleton humanoid = sim::with_full_body_sites(take(io::read_hanim(data_dir + "/models/rameno-humanoid.x3d")));
  const io::Bvh bvh = take(io::read_bvh(bvh_path));
  const model::Skeleton source = io::skeleton_from_bvh(bvh, 0.01);
  const model::Motion motion = io::motion_from_bvh(bvh, source, 0.01);
  sim::FullBodyTrial trial = sim::simulate_full_body(humanoid, source, motion);
  const mocap::MarkerSet set = take(io::load_marker_set(data_dir + "/markersets/plug-in-gait-full-body.json"));
  const anatomy::JointModelSet joints = anatomy::default_joint_model_set(humanoid);
  return take(ik::make_solve_problem(humanoid, set, std::move(trial.markers), joints));
}

}  // namespace

int main(int argc, char** argv) {
  std::string json_path, data_dir = RAMENO_DATA_DIR;
  int repeat = 5;
  bool upper_body = true;
  std::string bvh_path = RAMENO_SHARED_DATA_DIR "/imusim-qtm-tsv-cmu-bvh/16_15.bvh";
  std::string part = "both";  // --only warm|cold: that mode's passes alone (for callgrind)
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--json" && i + 1 < argc) json_path = argv[++i];
    else if (a == "--repeat" && i + 1 < argc) repeat = std::max(1, std::atoi(argv[++i]));
    else if (a == "--data" && i + 1 < argc) data_dir = argv[++i];
    else if (a == "--no-upper-body") upper_body = false;
    else if (a == "--bvh" && i + 1 < argc) bvh_path = argv[++i];
    else if (a == "--only-trials") part = "trials";
    else if (a == "--only-full-body") part = "full";
    else if (a == "--only" && i + 1 < argc) part = argv[++i];
    else if (a == "--no-extrapolation") g_extrapolate = false;
    else if (a == "--max-step" && i + 1 < argc) g_fast.max_step_rad = std::atof(argv[++i]);
    else if (a == "--damping" && i + 1 < argc) g_fast.initial_damping = std::atof(argv[++i]);
    else if (a == "--lm-damping" && i + 1 < argc) g_lm.initial_damping = std::atof(argv[++i]);
    else fail("usage: rameno_bench_compare [--json FILE] [--repeat N] [--data DIR] [--no-upper-body] [--bvh FILE] [--only-trials] [--only-full-body] [--damping MU0] [--lm-damping MU0] [--no-extrapolation] [--max-step RAD] [--only warm|cold]");
  }
  const double accuracy = 1e-5;
  const Data d = load(data_dir);
  const ChainProblem c = make_chain_problem(d, data_dir + "/trials/synthetic/ABD.truth.csv");
  const ik::FastChain fc(c.problem.skeleton, c.problem.dofs(), c.chain);
  std::vector<std::size_t> all(c.targets.size());
  for (std::size_t f = 0; f < all.size(); ++f) all[f] = f;
  std::vector<double> q(c.problem.dofs().size(), 0.0), q_prev = q, q_prev2 = q;
  ik::DlsWorkspace ws;
  ws.resize(c.problem.skeleton, c.problem.dofs());

  Side warm_r, warm_s, warm_d, cold_r, cold_s, cold_d;
  for (int k = 0; k < repeat; ++k) {  // interleaved: each repetition runs every solver once
    if (part == "trials" || part == "full") break;
    if (part != "cold") {
      warm_r.add(rameno_pass(c, fc, all, true, q, q_prev, q_prev2));
      warm_s.add(simbody_pass(c, all, true, accuracy));
      warm_d.add(dls_pass(c, all, true, q, ws));
    }
    if (part != "warm") {
      cold_r.add(rameno_pass(c, fc, c.cold_frames, false, q, q_prev, q_prev2));
      cold_s.add(simbody_pass(c, c.cold_frames, false, accuracy));
      cold_d.add(dls_pass(c, c.cold_frames, false, q, ws));
    }
  }
  if (part == "warm" || part == "cold") {  // one mode only (instruction counts under callgrind): no table
    std::printf("ran the %s passes only\n", part.c_str());
    return 0;
  }

  // The whole upper body: every chain of the thesis set (the automatic plan), joint least squares;
  // the full body: every chain of Plug-in Gait's full-body set on the CMU motion.
  TrialBench ub, ubr, fb;
  if (upper_body && part != "full") {
    const ik::SolveProblem problem = take(ik::make_solve_problem(d.skeleton, d.set, d.trial, d.joint_set));
    ub = bench_trial(problem, repeat);
    ubr = bench_trial(problem, repeat, 1.0);
  }
  const std::optional<ik::SolveProblem> full = upper_body ? full_body_problem(data_dir, bvh_path) : std::nullopt;
  if (full) fb = bench_trial(*full, repeat);
  auto trial_line = [](const char* what, const TrialBench& b) {
    std::printf("%s: %zu DOFs, %zu markers, %zu frames, joint least squares, warm, 1 thread: %.0f frames/s, RMS %.3f mm, "
                "%.2f iterations/frame, %ld allocations per trial, %.3f per frame%s\n",
                what, b.dofs, b.markers, b.frames, b.fps, b.rms_m * 1e3, b.iterations, b.allocations, b.allocations_per_frame,
                b.all_converged ? "" : " (some frames did not converge)");
  };
  if (part == "trials" || part == "full") {
    if (upper_body && part != "full") {
      trial_line("upper body (thesis set, ABD)", ub);
      trial_line("upper body with the rhythm term (--rhythm 1, the default solve's)", ubr);
    }
    if (full) trial_line("full body (Plug-in Gait full body, CMU 16_15)", fb);
    else std::printf("full body: %s not found, skipped\n", bvh_path.c_str());
    return 0;
  }

  const double warm_ratio = warm_r.fps() / warm_s.fps(), cold_ratio = cold_r.fps() / cold_s.fps();
  std::printf("SC-AC-GH chain (9 DOF), D EL EM, ABD %zu frames, 1 mm noise; medians of %d interleaved runs\n", all.size(), repeat);
  std::printf("%-6s %-28s %12s %10s %12s %14s\n", "", "solver", "frames/s", "RMS mm", "iter/frame", "allocs/frame");
  auto row = [](const char* mode, const char* name, const Side& s, bool iters) {
    std::printf("%-6s %-28s %12.0f %10.4f %12s %14.3f\n", mode, name, s.fps(), s.last.rms_m * 1e3,
                iters ? std::to_string(s.last.iterations).substr(0, 6).c_str() : "-",
                static_cast<double>(s.last.allocations) / static_cast<double>(s.last.frames));
  };
  row("warm", "rameno fast chain (optimum)", warm_r, true);
  row("warm", "rameno DLS (optimum)", warm_d, true);
  row("warm", "Simbody Assembler::track", warm_s, false);
  row("cold", "rameno fast chain (optimum)", cold_r, true);
  row("cold", "rameno DLS (optimum)", cold_d, true);
  row("cold", "Simbody Assembler::assemble", cold_s, false);
  std::printf("ratio rameno / Simbody: warm %.1fx, cold %.1fx; RMS rameno / Simbody: warm %.4f, cold %.4f\n", warm_ratio,
              cold_ratio, warm_r.last.rms_m / warm_s.last.rms_m, cold_r.last.rms_m / cold_s.last.rms_m);
  for (const auto* side : {&warm_r, &cold_r}) {
    std::printf("%s stops:", side == &warm_r ? "warm" : "cold");
    for (std::size_t k = 0; k < side->last.criteria.size(); ++k)
      if (side->last.criteria[k] > 0)
        std::printf(" %s %ld", std::string(ik::stop_criterion_name(static_cast<ik::StopCriterion>(k))).c_str(), side->last.criteria[k]);
    std::printf("\n");
  }
  if (!warm_r.last.all_converged || !cold_r.last.all_converged) std::printf("note: some rameno frames did not converge\n");
  if (upper_body) {
    trial_line("upper body (thesis set, ABD)", ub);
    trial_line("upper body with the rhythm term (--rhythm 1, the default solve's)", ubr);
  }
  if (full) trial_line("full body (Plug-in Gait full body, CMU 16_15)", fb);
  else if (upper_body) std::printf("full body: %s not found, skipped\n", bvh_path.c_str());

  if (!json_path.empty()) {
    std::FILE* out = std::fopen(json_path.c_str(), "w");
    if (!out) fail("cannot write " + json_path);
    auto mode_part = [&](const char* name, const Side& r, const Side& s, const Side& dls, double ratio) {
      std::fprintf(out,
                   "  \"%s\": {\"rameno_fps\": %.1f, \"simbody_fps\": %.1f, \"ratio\": %.2f, \"rameno_rms_mm\": %.5f, "
                   "\"simbody_rms_mm\": %.5f, \"rameno_iterations\": %.3f, \"rameno_allocations_per_frame\": %.3f, "
                   "\"rameno_dls_fps\": %.1f, \"rameno_dls_rms_mm\": %.5f, \"frames\": %zu},\n",
                   name, r.fps(), s.fps(), ratio, r.last.rms_m * 1e3, s.last.rms_m * 1e3, r.last.iterations,
                   static_cast<double>(r.last.allocations) / static_cast<double>(r.last.frames), dls.fps(),
                   dls.last.rms_m * 1e3, r.last.frames);
    };
    std::fprintf(out, "{\n");
    mode_part("warm", warm_r, warm_s, warm_d, warm_ratio);
    mode_part("cold", cold_r, cold_s, cold_d, cold_ratio);
    auto trial_part = [&](const char* name, const TrialBench& b, bool present) {
      if (!present) {
        std::fprintf(out, "  \"%s\": {\"fps\": null},\n", name);
        return;
      }
      std::fprintf(out, "  \"%s\": {\"fps\": %.1f, \"rms_mm\": %.4f, \"dofs\": %zu, \"markers\": %zu, \"frames\": %zu, "
                   "\"iterations\": %.3f, \"allocations_per_trial\": %ld, \"allocations_per_frame\": %.3f},\n",
                   name, b.fps, b.rms_m * 1e3, b.dofs, b.markers, b.frames, b.iterations, b.allocations, b.allocations_per_frame);
    };
    trial_part("upper_body", ub, upper_body);
    trial_part("upper_body_rhythm", ubr, upper_body);
    trial_part("full_body", fb, full.has_value());
    std::fprintf(out, "  \"repeat\": %d, \"simbody_accuracy\": %g\n}\n", repeat, accuracy);
    std::fclose(out);
  }
  return 0;
}
