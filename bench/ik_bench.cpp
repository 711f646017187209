// Benchmarks of the IK engine on the bundled humanoid (README "Performance"):
//   the SC–AC–GH chain with the three humerus end effectors D, EL, EM (thesis §9.1), solved
//   cold (from the rest pose, as the thesis did) and warm (from the previous frame), and the
//   whole-trial throughput of the thesis's full chain hierarchy on 1 and 2 threads; the same chain
//   by damped least squares and the Jacobian transpose (ik/dls.hpp, docs/SOLVERS.md).
// Heap allocations inside the timed solves are counted by replacing the global operator new.
#include <benchmark/benchmark.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <numbers>
#include <optional>

#include "rameno/anatomy/defaults.hpp"
#include "rameno/ik/ccd.hpp"
#include "rameno/ik/dls.hpp"
#include "rameno/ik/trial_solver.hpp"
#include "allocation_counter.hpp"
#include "rameno/io/hanim.hpp"

namespace {
std::atomic<long>& g_allocations = rameno_bench::allocations;
}  // namespace

namespace {

using namespace rameno;

struct Setup {
  model::Skeleton skel;
  anatomy::DofModel dofs;
  ik::Chain chain;
  std::vector<std::vector<ik::Target>> targets;  // one set per frame of an abduction-flexion motion
  ik::ParentFrame parent;

  Setup() {
    auto res = io::read_hanim(std::string(RAMENO_DATA_DIR) + "/models/rameno-humanoid.x3d");
    if (!res.ok()) {
      std::fprintf(stderr, "%s\n", res.error().to_string().c_str());
      std::exit(1);
    }
    skel = std::move(res).value();
    dofs = anatomy::default_dof_model(skel);
    const std::vector<std::string> joints = {"r_sternoclavicular", "r_acromioclavicular", "r_shoulder"};
    const std::vector<std::string> ees = {"r_deltoid", "r_elbow_lat", "r_elbow_med"};
    std::vector<model::JointId> js;
    for (const auto& j : joints) js.push_back(skel.joint_id(j));
    std::vector<ik::EndEffector> e;
    for (const auto& n : ees) e.push_back(ik::EndEffector{skel.site_id(n), 1.0, n});
    chain = ik::make_chain(skel, dofs, "shoulder", js, e);
    model::Pose pose(skel);
    model::KinematicsWorkspace fk(skel);
    model::forward_kinematics(skel, pose, fk);
    parent = ik::parent_frame(skel, pose, fk, chain.top);
    // 7 s at 200 Hz (thesis §9.1): abduction to 120° and back, with some flexion and clavicle motion.
    const int frames = 1400;
    for (int f = 0; f < frames; ++f) {
      const double s = std::sin(std::numbers::pi * f / (frames - 1));
      std::vector<double> q(dofs.size(), 0.0);
      q[static_cast<std::size_t>(dofs.find(skel, "r_shoulder", "z")->value)] = -2.1 * s * 0.8;
      q[static_cast<std::size_t>(dofs.find(skel, "r_shoulder", "x")->value)] = 0.3 * s;
      q[static_cast<std::size_t>(dofs.find(skel, "r_sternoclavicular", "z")->value)] = -0.25 * s;
      q[static_cast<std::size_t>(dofs.find(skel, "r_acromioclavicular", "z")->value)] = -0.2 * s;
      dofs.to_pose(q, pose);
      model::forward_kinematics(skel, pose, fk);
      std::vector<ik::Target> t;
      for (const auto& n : ees) t.push_back(ik::Target{fk.site_position[static_cast<std::size_t>(skel.site_id(n).value)], {}});
      targets.push_back(std::move(t));
    }
  }
};

const Setup& setup() {
  static const Setup s;
  return s;
}

void run_chain(benchmark::State& state, ik::MultiEffector mode, bool warm) {
  const Setup& s = setup();
  ik::CcdWorkspace ws;
  ws.resize(s.skel, s.dofs);
  std::vector<double> q(s.dofs.size(), 0.0);
  const ik::SolverOptions common{.convergence = ik::Convergence::tolerance};  // the thesis's 2 cm test
  ik::CcdOptions opt;
  opt.mode = mode;
  std::size_t f = 0;
  long iterations = 0, failed = 0, solves = 0;
  const long before = g_allocations.load();
  for (auto _ : state) {
    if (!warm) std::fill(q.begin(), q.end(), 0.0);
    const ik::ChainReport r = ik::solve_ccd(s.skel, s.dofs, s.chain, s.targets[f], s.parent, q, common, opt, ws);
    benchmark::DoNotOptimize(r);
    iterations += r.iterations;
    failed += r.converged ? 0 : 1;
    ++solves;
    if (++f == s.targets.size()) {
      f = 0;
      if (warm) std::fill(q.begin(), q.end(), 0.0);
    }
  }
  const long allocs = g_allocations.load() - before;
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(solves), benchmark::Counter::kIsRate);
  state.counters["iterations"] = static_cast<double>(iterations) / static_cast<double>(std::max(1L, solves));
  state.counters["failed_pct"] = 100.0 * static_cast<double>(failed) / static_cast<double>(std::max(1L, solves));
  state.counters["allocs_per_solve"] = static_cast<double>(allocs) / static_cast<double>(std::max(1L, solves));
}

void BM_ShoulderChain_Warm_LeastSquares(benchmark::State& st) { run_chain(st, ik::MultiEffector::least_squares, true); }
void BM_ShoulderChain_Cold_LeastSquares(benchmark::State& st) { run_chain(st, ik::MultiEffector::least_squares, false); }
void BM_ShoulderChain_Warm_Averaging(benchmark::State& st) { run_chain(st, ik::MultiEffector::averaging, true); }
void BM_ShoulderChain_Cold_Averaging(benchmark::State& st) { run_chain(st, ik::MultiEffector::averaging, false); }
void BM_ShoulderChain_Warm_Sequential(benchmark::State& st) { run_chain(st, ik::MultiEffector::sequential, true); }
BENCHMARK(BM_ShoulderChain_Warm_LeastSquares);
BENCHMARK(BM_ShoulderChain_Cold_LeastSquares);
BENCHMARK(BM_ShoulderChain_Warm_Averaging);
BENCHMARK(BM_ShoulderChain_Cold_Averaging);
BENCHMARK(BM_ShoulderChain_Warm_Sequential);

// The same chain and targets solved by damped least squares (ik/dls.hpp, docs/SOLVERS.md), the
// transpose method, and DLS with the shoulder-rhythm secondary task.
void run_dls(benchmark::State& state, bool warm, bool transpose, double rhythm_weight, double tolerance_m = 0.02) {
  const Setup& s = setup();
  ik::DlsWorkspace ws;
  ws.resize(s.skel, s.dofs);
  std::optional<ik::RhythmTask> rhythm;
  if (rhythm_weight > 0.0) rhythm.emplace(ik::RhythmTask::for_skeleton(s.skel, anatomy::RhythmModel::combined));
  std::vector<double> q(s.dofs.size(), 0.0);
  ik::SolverOptions common;
  common.convergence = ik::Convergence::tolerance;
  common.tolerance_m = tolerance_m;
  ik::DlsOptions opt;
  opt.transpose = transpose;
  opt.rhythm_weight = rhythm_weight;
  std::size_t f = 0;
  long iterations = 0, failed = 0, solves = 0;
  const long before = g_allocations.load();
  for (auto _ : state) {
    if (!warm) std::fill(q.begin(), q.end(), 0.0);
    const ik::ChainReport r =
        ik::solve_dls(s.skel, s.dofs, s.chain, s.targets[f], s.parent, q, common, opt, ws, rhythm ? &*rhythm : nullptr);
    benchmark::DoNotOptimize(r);
    iterations += r.iterations;
    failed += r.converged ? 0 : 1;
    ++solves;
    if (++f == s.targets.size()) {
      f = 0;
      if (warm) std::fill(q.begin(), q.end(), 0.0);
    }
  }
  const long allocs = g_allocations.load() - before;
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(solves), benchmark::Counter::kIsRate);
  state.counters["iterations"] = static_cast<double>(iterations) / static_cast<double>(std::max(1L, solves));
  state.counters["failed_pct"] = 100.0 * static_cast<double>(failed) / static_cast<double>(std::max(1L, solves));
  state.counters["allocs_per_solve"] = static_cast<double>(allocs) / static_cast<double>(std::max(1L, solves));
}

void BM_ShoulderChain_Warm_Dls(benchmark::State& st) { run_dls(st, true, false, 0.0); }
void BM_ShoulderChain_Cold_Dls(benchmark::State& st) { run_dls(st, false, false, 0.0); }
void BM_ShoulderChain_Warm_Jt(benchmark::State& st) { run_dls(st, true, true, 0.0); }
void BM_ShoulderChain_Warm_Dls_Rhythm(benchmark::State& st) { run_dls(st, true, false, 0.5); }
// A 1 mm tolerance: every frame iterates (at 2 cm most warm frames are already within tolerance).
void BM_ShoulderChain_Warm_Dls_1mm(benchmark::State& st) { run_dls(st, true, false, 0.0, 0.001); }
void BM_ShoulderChain_Warm_Jt_1mm(benchmark::State& st) { run_dls(st, true, true, 0.0, 0.001); }
BENCHMARK(BM_ShoulderChain_Warm_Dls);
BENCHMARK(BM_ShoulderChain_Cold_Dls);
BENCHMARK(BM_ShoulderChain_Warm_Jt);
BENCHMARK(BM_ShoulderChain_Warm_Dls_Rhythm);
BENCHMARK(BM_ShoulderChain_Warm_Dls_1mm);
BENCHMARK(BM_ShoulderChain_Warm_Jt_1mm);

// The whole trial: the shoulder chain's targets as a marker trial, solved frame by frame on
// 1 or 2 threads from the rest pose (frames are independent then).
void BM_TrialThroughput(benchmark::State& state) {
  const Setup& s = setup();
  mocap::MarkerTrial trial;
  trial.rate_hz = 200;
  trial.marker_names = {"r_deltoid", "r_elbow_lat", "r_elbow_med"};
  trial.resize(s.targets.size(), 3);
  for (std::size_t f = 0; f < s.targets.size(); ++f)
    for (std::size_t m = 0; m < 3; ++m) trial.at(f, m) = s.targets[f][m].position;
  std::vector<mocap::BoundMarker> b;
  for (std::size_t m = 0; m < 3; ++m) b.push_back(mocap::BoundMarker{m, s.skel.site_id(trial.marker_names[m]), 1.0, trial.marker_names[m], false});
  const ik::Plan plan = ik::make_plan(s.skel, s.dofs, b,
                                      {ik::ChainSpec{"shoulder", {"r_sternoclavicular", "r_acromioclavicular", "r_shoulder"},
                                                     {"r_deltoid", "r_elbow_lat", "r_elbow_med"}}},
                                      ik::PlacementMethod::none, trial.marker_names);
  ik::TrialSolveOptions opt;
  opt.common.convergence = ik::Convergence::tolerance;
  opt.ccd.mode = ik::MultiEffector::least_squares;
  opt.threads = static_cast<int>(state.range(0));
  std::size_t frames = 0;
  for (auto _ : state) {
    const ik::TrialSolution sol = ik::solve_trial(s.skel, s.dofs, plan, trial, opt);
    benchmark::DoNotOptimize(sol.q.data());
    frames += sol.frames.size();
  }
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_TrialThroughput)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
