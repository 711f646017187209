// The full-body simulated trial (sim/full_body.hpp) and its joint least-squares solve: the
// humanoid of data/models driven by the CMU BVH of ../shared/data (GPL-3 data, read in place;
// the tests that need it skip without it).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <set>

#include "rameno/anatomy/isb_frames.hpp"
#include "rameno/anatomy/rhythm.hpp"
#include "rameno/math/angle.hpp"
#include "rameno/anatomy/shoulder.hpp"
#include "rameno/ik/problem.hpp"
#include "rameno/ik/trial_solver.hpp"
#include "rameno/ik/whole_body.hpp"
#include "rameno/io/bvh.hpp"
#include "rameno/io/hanim.hpp"
#include "rameno/io/marker_file.hpp"
#include "rameno/io/marker_set.hpp"
#include "rameno/model/pose.hpp"
#include "rameno/sim/full_body.hpp"

namespace {

using namespace rameno;

const std::string kBvh = std::string(RAMENO_SHARED_DATA_DIR) + "/imusim-qtm-tsv-cmu-bvh/16_15.bvh";

model::Skeleton humanoid() {
  auto h = io::read_hanim(std::string(RAMENO_DATA_DIR) + "/models/rameno-humanoid.x3d");
  EXPECT_TRUE(h.ok());
  return sim::with_full_body_sites(h.value());
}

mocap::MarkerSet full_body_set() {
  auto set = io::load_marker_set(std::string(RAMENO_DATA_DIR) + "/markersets/plug-in-gait-full-body.json");
  EXPECT_TRUE(set.ok());
  return set.value();
}

struct Source {
  model::Skeleton skeleton;
  model::Motion motion;
};

Source cmu() {
  auto bvh = io::read_bvh(kBvh);
  EXPECT_TRUE(bvh.ok());
  Source s;
  s.skeleton = io::skeleton_from_bvh(bvh.value(), 0.01);
  s.motion = io::motion_from_bvh(bvh.value(), s.skeleton, 0.01);
  return s;
}

TEST(FullBody, SitesAndSetBindEveryMarker) {
  const model::Skeleton h = humanoid();
  const mocap::MarkerSet set = full_body_set();
  ASSERT_EQ(set.markers.size(), 39u);
  std::set<std::string> names;
  for (const auto& m : set.markers) {
    names.insert(m.name);
    EXPECT_TRUE(h.find_site(m.site)) << m.name << " -> " << m.site;
  }
  EXPECT_EQ(names.size(), 39u);
  // The set's file and the simulator's list are the same markers on the same Sites.
  for (const auto& [marker, site] : sim::plug_in_gait_full_body_sites()) {
    const auto it = std::find_if(set.markers.begin(), set.markers.end(), [&](const auto& m) { return m.name == marker; });
    ASSERT_NE(it, set.markers.end()) << marker;
    EXPECT_EQ(it->site, site);
  }
  // Adding them again changes nothing (a subject that has them keeps its own).
  EXPECT_EQ(sim::with_full_body_sites(h), h);
}

TEST(FullBody, MappedJointsTakeTheSourceOrientationsAndTheMarkersCarryTheNoise) {
  if (!std::filesystem::exists(kBvh)) GTEST_SKIP() << "shared data not present: " << kBvh;
  const model::Skeleton h = humanoid();
  const Source src = cmu();
  const sim::FullBodyTrial trial = sim::simulate_full_body(h, src.skeleton, src.motion);
  ASSERT_EQ(trial.markers.frame_count(), src.motion.frame_count());
  ASSERT_EQ(trial.markers.marker_count(), 39u);
  EXPECT_NEAR(trial.markers.rate_hz, 1.0 / 0.00833333, 1e-6);  // the BVH's Frame Time

  model::Pose hp(h), sp(src.skeleton);
  model::KinematicsWorkspace hk(h), sk(src.skeleton);
  double sum = 0.0, sum_sq = 0.0;
  long n = 0;
  for (std::size_t f = 0; f < src.motion.frame_count(); f += 7) {
    for (std::size_t j = 0; j < h.joint_count(); ++j) hp.joint_rotations[j] = trial.truth.joint_rotations[f * h.joint_count() + j];
    hp.root_rotation = trial.truth.root_rotation[f];
    hp.root_translation = trial.truth.root_translation[f];
    model::forward_kinematics(h, hp, hk);
    for (std::size_t j = 0; j < src.skeleton.joint_count(); ++j)
      sp.joint_rotations[j] = src.motion.rotation(f, model::JointId{static_cast<std::int32_t>(j)});
    sp.root_rotation = src.motion.root_rotation[f];
    sp.root_translation = src.motion.root_translation[f];
    model::forward_kinematics(src.skeleton, sp, sk);
    for (const auto& [hj, sj] : sim::cmu_joint_map()) {
      const auto a = static_cast<std::size_t>(h.joint_id(hj).value), b = static_cast<std::size_t>(src.skeleton.joint_id(sj).value);
      EXPECT_LT((hk.joint_rotation[a] - sk.joint_rotation[b]).norm(), 1e-9) << hj << " frame " << f;
    }
    for (std::size_t m = 0; m < 39; ++m) {
      const auto site = h.site_id(sim::plug_in_gait_full_body_sites()[m].second);
      const Eigen::Vector3d e = trial.markers.at(f, m) - hk.site_position[static_cast<std::size_t>(site.value)];
      for (int k = 0; k < 3; ++k) {
        sum += e[k];
        sum_sq += e[k] * e[k];
        ++n;
      }
    }
  }
  const double mean = sum / static_cast<double>(n);
  const double sd = std::sqrt(sum_sq / static_cast<double>(n) - mean * mean);
  EXPECT_NEAR(sd, 0.001, 0.00005);       // 1 mm, 5 % for the sample of 8,000 coordinates
  EXPECT_LT(std::abs(mean), 0.00005);
  // The humanoid's root moves as the source's, scaled by the legs' ratio (0.83 m against 0.8 m of
  // the CMU subject: between 0.5 and 2); the first frame stands where the rest pose does.
  const Eigen::Vector3d h0 = h.joint(h.root()).center;
  EXPECT_LT((trial.truth.root_translation[0] + trial.truth.root_rotation[0] * h0 - h0).norm(), 1e-12);
}

TEST(FullBody, JointLeastSquaresFitsTheMarkersToTheNoise) {
  if (!std::filesystem::exists(kBvh)) GTEST_SKIP() << "shared data not present: " << kBvh;
  const model::Skeleton h = humanoid();
  const Source src = cmu();
  sim::FullBodyOptions o;
  o.noise_sd_m = 0.0;
  sim::FullBodyTrial trial = sim::simulate_full_body(h, src.skeleton, src.motion, o);
  auto problem = ik::make_solve_problem(h, full_body_set(), std::move(trial.markers), anatomy::default_joint_model_set(h));
  ASSERT_TRUE(problem.ok()) << problem.error().to_string();
  EXPECT_EQ(problem.value().plan.markers.size(), 39u);
  ik::TrialSolveOptions opt;
  opt.solver = ik::SolverKind::lm;
  opt.start = ik::StartPose::previous;
  opt.frames = ik::FrameSelection::parse("1:60");
  const ik::TrialSolution sol = ik::solve_trial(problem.value(), opt);
  ASSERT_EQ(sol.frames.size(), 60u);
  double sum = 0.0;
  long n = 0;
  for (std::size_t f = 0; f < sol.frames.size(); ++f)
    for (std::size_t m = 0; m < sol.marker_count; ++m) {
      const double e = sol.marker_error_m[f * sol.marker_count + m];
      if (std::isfinite(e)) {
        sum += e * e;
        ++n;
      }
    }
  // Without noise the posture that made the markers would fit them exactly; what is left over all
  // 39 markers (2.6 mm RMS when measured) comes from the joint models' limits, which the CMU
  // subject's motion passes, and from the held neck, solved to the chain tolerance, not the optimum.
  EXPECT_EQ(n, 60 * 39);
  EXPECT_LT(std::sqrt(sum / static_cast<double>(n)), 0.004);
}

// One frame of markers where the humanoid's Sites are at rest: (marker name, Site name) pairs.
mocap::MarkerTrial rest_trial(const model::Skeleton& h, const std::vector<std::pair<std::string, std::string>>& markers) {
  mocap::MarkerTrial trial;
  trial.format = "synthetic";
  trial.rate_hz = 100.0;
  for (const auto& m : markers) trial.marker_names.push_back(m.first);
  trial.resize(1, markers.size());
  trial.frame_numbers[0] = 1;
  model::Pose rest(h);
  model::KinematicsWorkspace fk(h);
  model::forward_kinematics(h, rest, fk);
  for (std::size_t m = 0; m < markers.size(); ++m)
    trial.at(0, m) = fk.site_position[static_cast<std::size_t>(h.site_id(markers[m].second).value)];
  return trial;
}

// The joint solve recomputes only the frames it reads. On the full body, that is every joint on
// the way from a solved DOF to a marker, and none of the hands' fingers that carry no marker.
TEST(FullBody, TheJointSolveReadsTheFramesOfTheMarkersPathsOnly) {
  const model::Skeleton h = humanoid();
  const mocap::MarkerSet set = full_body_set();
  std::vector<std::pair<std::string, std::string>> markers;
  for (const auto& m : set.markers) markers.emplace_back(m.name, m.site);
  auto problem = ik::make_solve_problem(h, set, rest_trial(h, markers), anatomy::default_joint_model_set(h));
  ASSERT_TRUE(problem.ok()) << problem.error().to_string();
  const ik::SolveProblem& p = problem.value();
  const ik::WholeBody wb(p.skeleton, p.dofs(), p.plan);
  const auto& frames = wb.frame_joints();
  ASSERT_FALSE(frames.empty());
  auto reads = [&](model::JointId j) { return std::binary_search(frames.begin(), frames.end(), j.value); };
  auto moving = [&](model::JointId j) {
    return std::any_of(wb.moving_subtrees().begin(), wb.moving_subtrees().end(), [&](std::int32_t top) {
      return j.value >= top && j.value < p.skeleton.subtree_end(model::JointId{top}).value;
    });
  };
  EXPECT_TRUE(std::is_sorted(frames.begin(), frames.end()));
  std::size_t in_subtrees = 0;
  for (std::size_t j = 0; j < p.skeleton.joint_count(); ++j) in_subtrees += moving(model::JointId{static_cast<std::int32_t>(j)}) ? 1 : 0;
  for (const std::int32_t j : wb.joints()) EXPECT_TRUE(reads(model::JointId{j})) << p.skeleton.joints()[static_cast<std::size_t>(j)].name;
  for (std::size_t m = 0; m < wb.markers().size(); ++m) {
    const model::JointId carrier = p.skeleton.site(wb.site(m)).joint;
    EXPECT_TRUE(reads(carrier) || !moving(carrier)) << p.skeleton.site(wb.site(m)).name;
  }
  // Each frame read has its parent's frame current: read too, or above every moving subtree.
  for (const std::int32_t j : frames) {
    const auto parent = p.skeleton.joints()[static_cast<std::size_t>(j)].parent;
    if (parent && moving(*parent)) EXPECT_TRUE(reads(*parent)) << p.skeleton.joints()[static_cast<std::size_t>(j)].name;
  }
  int fingers = 0;
  for (const char* finger : {"l_pinky3", "r_ring2", "l_thumb1"})
    if (const auto j = p.skeleton.find_joint(finger)) {
      ++fingers;
      EXPECT_TRUE(moving(*j)) << finger;  // in a solved subtree, so left alone by choice
      EXPECT_FALSE(reads(*j)) << finger;
    }
  EXPECT_EQ(fingers, 3);
  EXPECT_LT(frames.size(), in_subtrees);
}

// A problem whose only girdle marker is the acromion: no marker sits below the scapula, yet the
// rhythm reads the scapula's and the humerus's frames, which the clavicle's DOFs move.
TEST(FullBody, TheJointSolveReadsTheRhythmsBonesWithoutMarkersOnThem) {
  const model::Skeleton h = humanoid();
  auto set = io::load_marker_set(std::string(RAMENO_DATA_DIR) + "/markersets/thesis.json");
  ASSERT_TRUE(set.ok());
  std::vector<std::pair<std::string, std::string>> markers;  // the thesis set's names are Site names
  for (const char* name : {"r_pelvis", "l_pelvis", "sacrum_cra", "vt1", "r_acromion"}) markers.emplace_back(name, name);
  auto problem = ik::make_solve_problem(h, set.value(), rest_trial(h, markers), anatomy::default_joint_model_set(h));
  ASSERT_TRUE(problem.ok()) << problem.error().to_string();
  const ik::SolveProblem& p = problem.value();
  const ik::WholeBody wb(p.skeleton, p.dofs(), p.plan);
  ASSERT_TRUE(wb.rhythm_bones().has_value());
  const auto& frames = wb.frame_joints();
  for (const model::JointId bone : *wb.rhythm_bones()) {
    const bool in_subtree = std::any_of(wb.moving_subtrees().begin(), wb.moving_subtrees().end(), [&](std::int32_t top) {
      return bone.value >= top && bone.value < p.skeleton.subtree_end(model::JointId{top}).value;
    });
    if (in_subtree) EXPECT_TRUE(std::binary_search(frames.begin(), frames.end(), bone.value)) << p.skeleton.joints()[static_cast<std::size_t>(bone.value)].name;
  }
  // The humerus moves with the clavicle here and carries no marker of this problem.
  const model::JointId humerus = (*wb.rhythm_bones())[3];
  EXPECT_TRUE(std::binary_search(frames.begin(), frames.end(), humerus.value));
  for (std::size_t m = 0; m < wb.markers().size(); ++m)
    EXPECT_FALSE(p.skeleton.is_ancestor(humerus, p.skeleton.site(wb.site(m)).joint)) << p.skeleton.site(wb.site(m)).name;

  // A rhythm naming other bones than the skeleton's ISB shoulder is refused, not read stale.
  anatomy::IsbShoulderFrames other = *anatomy::isb_shoulder_frames(p.skeleton);
  std::swap(other.scapula, other.humerus);
  const ik::RhythmTask wrong(other, anatomy::RhythmModel::combined);
  ik::WholeBodyWorkspace ws(p.skeleton, p.dofs(), wb);
  std::vector<double> q(p.dofs().size(), 0.0);
  std::vector<Eigen::Vector3d> targets(wb.markers().size(), Eigen::Vector3d::Zero());
  ik::WholeBodyOptions o;
  o.rhythm_weight = 0.05;
  EXPECT_THROW((void)ik::solve_whole_body(p.skeleton, p.dofs(), wb, targets, Eigen::Quaterniond::Identity(),
                                          Eigen::Vector3d::Zero(), q, ik::SolverOptions{}, o, ws, &wrong),
               std::invalid_argument);
}

}  // namespace

namespace rameno {
namespace {

// With the rhythm term, the joint solve ends at the optimum of the whole cost, markers and rhythm:
// F = ½ Σ w_m |p_m − x_m|² + ½ σ² (|e_clavicle|² + |e_scapula|²), computed here from forward
// kinematics and RhythmTask::errors. Its central finite-difference gradient vanishes at the
// solution, and no DOF nudged either way lowers it. (The rhythm's desired frames turn with the
// humerus: a Jacobian that held them fixed would stop where that gradient is not zero.)
TEST(FullBody, WithTheRhythmTheJointSolveEndsAtTheOptimumOfTheWholeCost) {
  auto h = io::read_hanim(std::string(RAMENO_DATA_DIR) + "/models/rameno-humanoid.x3d");
  ASSERT_TRUE(h.ok());
  auto set = io::load_marker_set(std::string(RAMENO_DATA_DIR) + "/markersets/thesis.json");
  ASSERT_TRUE(set.ok());
  auto trial = io::read_marker_file(std::string(RAMENO_DATA_DIR) + "/trials/synthetic/ABD.tsv");
  ASSERT_TRUE(trial.ok());
  auto problem = ik::make_solve_problem(h.value(), set.value(), trial.value(), anatomy::default_joint_model_set(h.value()));
  ASSERT_TRUE(problem.ok()) << problem.error().to_string();
  const ik::SolveProblem& p = problem.value();
  ik::TrialSolveOptions opt;
  opt.solver = ik::SolverKind::lm;
  opt.start = ik::StartPose::previous;
  opt.threads = 1;
  opt.lm.rhythm_weight = ik::kRhythmMetresPerRadian;
  opt.frames = ik::FrameSelection::parse("560:600");  // the arm rising through 60-100 degrees
  const ik::TrialSolution sol = ik::solve_trial(p, opt);
  ASSERT_FALSE(sol.frames.empty());
  const ik::WholeBody wb(p.skeleton, p.dofs(), p.plan);
  const ik::RhythmTask rhythm = ik::RhythmTask::for_skeleton(p.skeleton, opt.rhythm_model);
  const auto& bones = *wb.rhythm_bones();
  const double sigma = opt.lm.rhythm_weight;
  const std::size_t f = sol.frames.size() - 1, row = p.trial.frame_count() > 0 ? [&] {
    for (std::size_t i = 0; i < p.trial.frame_numbers.size(); ++i)
      if (p.trial.frame_numbers[i] == sol.frames[f].frame) return i;
    return std::size_t{0};
  }() : 0;
  ASSERT_TRUE(sol.frames[f].converged);
  auto cost = [&](const std::vector<double>& q) {
    model::Pose pose(p.skeleton);
    model::KinematicsWorkspace fk(p.skeleton);
    p.dofs().to_pose(q, pose);
    pose.root_rotation = sol.placement[f].rotation;
    pose.root_translation = sol.placement[f].translation;
    model::forward_kinematics(p.skeleton, pose, fk);
    double c = 0.0;
    for (std::size_t m = 0; m < wb.markers().size(); ++m) {
      const Eigen::Vector3d& x = p.trial.at(row, p.plan.markers[wb.markers()[m]].marker);
      if (x.allFinite()) c += 0.5 * wb.weight(m) * (fk.site_position[static_cast<std::size_t>(wb.site(m).value)] - x).squaredNorm();
    }
    auto rot = [&](model::JointId j) { return fk.joint_rotation[static_cast<std::size_t>(j.value)]; };
    Eigen::Vector3d ec, es;
    rhythm.errors(rot(bones[0]), rot(bones[1]), rot(bones[2]), rot(bones[3]), ec, es);
    return c + 0.5 * sigma * sigma * (ec.squaredNorm() + es.squaredNorm());
  };
  const auto qs = sol.q_of(f);
  const std::vector<double> q(qs.begin(), qs.end());
  const double f0 = cost(q);
  double largest = 0.0;
  for (std::size_t k = 0; k < wb.dofs().size(); ++k) {
    const auto d = static_cast<std::size_t>(wb.dofs()[k].value);
    std::vector<double> up = q, down = q;
    up[d] += 1e-6;
    down[d] -= 1e-6;
    const double g = (cost(up) - cost(down)) / 2e-6;
    largest = std::max(largest, std::abs(g));
    EXPECT_NEAR(g, 0.0, 1e-10) << p.dofs().label(p.skeleton, wb.dofs()[k]);
    for (const double step : {1e-4, -1e-4}) {
      std::vector<double> n = q;
      n[d] += step;
      EXPECT_GE(cost(n), f0 - 1e-15) << p.dofs().label(p.skeleton, wb.dofs()[k]) << " by " << step;
    }
  }
  std::printf("largest |dF/dq| at the solution: %.2e (F = %.3e)\n", largest, f0);
}

// The rhythm's rates stay bounded where the published models are not smooth: at the cut of the
// plane of elevation 180° from the scapular plane (the models wrap the plane there), and with the
// arm overhead, where the plane loses its meaning. Away from both they are the rhythm's own
// derivatives: a finite difference of the desired frame agrees.
TEST(FullBody, TheRhythmsRatesStayBoundedAtTheCutAndOverhead) {
  const model::Skeleton h = humanoid();
  const auto f = anatomy::isb_shoulder_frames(h);
  ASSERT_TRUE(f.has_value());
  for (const anatomy::RhythmModel model : {anatomy::RhythmModel::combined, anatomy::RhythmModel::ludewig_planes}) {
    const ik::RhythmTask task(*f, model);
    auto humerus = [&](double plane, double elevation) {
      return Eigen::Matrix3d(f->thorax_rest * anatomy::humerothoracic_rotation({plane, elevation, 0.0}) *
                             f->humerus_rest.transpose());
    };
    const Eigen::Matrix3d thorax = Eigen::Matrix3d::Identity();
    for (const double plane : {anatomy::kScapularPlane + math::kPi - 1e-8, anatomy::kScapularPlane - math::kPi + 1e-8, 0.7}) {
      for (const double elevation : {math::deg_to_rad(60), math::deg_to_rad(179.5)}) {
        ik::RhythmTask::Rates r;
        task.rates(thorax, humerus(plane, elevation), r);
        for (const Eigen::Vector3d& v : {r.clavicle[0], r.clavicle[1], r.scapula[0], r.scapula[1]}) {
          ASSERT_TRUE(v.allFinite());
          EXPECT_LT(v.norm(), 2.0) << anatomy::rhythm_model_name(model) << " plane " << plane << " elevation " << elevation;
        }
        EXPECT_LT(r.plane_gradient.norm(), 1.0 / 0.17) << "plane " << plane << " elevation " << elevation;
      }
    }
    // Away from them: the scapula's desired frame turned by the rate over a small change of the
    // plane equals the desired frame there.
    const double p0 = 0.7, e0 = math::deg_to_rad(70), dp = 1e-4;
    ik::RhythmTask::Rates r;
    task.rates(thorax, humerus(p0, e0), r);
    Eigen::Matrix3d c0, s0, c1, s1;
    task.desired(thorax, humerus(p0, e0), c0, s0);
    task.desired(thorax, humerus(p0 + dp, e0), c1, s1);
    const Eigen::AngleAxisd turn(Eigen::Matrix3d(s1 * s0.transpose()));
    EXPECT_LT((turn.angle() * turn.axis() - r.scapula[0] * dp).norm(), 1e-7) << anatomy::rhythm_model_name(model);
  }
}

}  // namespace
}  // namespace rameno
