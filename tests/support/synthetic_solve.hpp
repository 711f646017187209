#pragma once
// A solve of a trial synthesised by forward kinematics of the default humanoid: the subject walks
// and turns while abducting the right arm to about 86° and back (an ABD-like trial), the thesis's
// marker set on the right side. Shared by the export tests (tests/report).

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "rameno/anatomy/defaults.hpp"
#include "rameno/anatomy/dof_angles.hpp"
#include "rameno/ik/motion.hpp"
#include "rameno/model/animation.hpp"
#include "rameno/report/export.hpp"
#include "rameno/io/hanim.hpp"
#include "rameno/report/solve_report.hpp"
#include "rameno/ik/plan.hpp"
#include "rameno/ik/trial_solver.hpp"
#include "rameno/mocap/marker_trial.hpp"
#include "rameno/model/pose.hpp"
#include "support/fk_trial.hpp"

namespace rameno::testing {

struct SyntheticSolve {
  model::Skeleton skeleton;
  anatomy::DofModel dofs;
  mocap::MarkerTrial trial;
  std::vector<std::vector<double>> truth;  // q per frame
  std::vector<model::Pose> poses;          // the generating pose per frame
  ik::Plan plan;
  ik::TrialSolution solution;

  static inline const std::vector<std::string>& kMarkers = kThesisRightArm;

  explicit SyntheticSolve(std::size_t frames = 60, double rate_hz = 50.0)
      : skeleton(io::read_hanim(std::string(RAMENO_DATA_DIR) + "/models/rameno-humanoid.x3d").value()),
        dofs(anatomy::default_dof_model(skeleton)) {
    const auto& s = skeleton;
    trial = fk_trial(
        s, dofs, kMarkers, frames, rate_hz,
        [&](double u, std::vector<double>& q, Eigen::Vector3d& root, Eigen::Quaterniond& turn) {
          dof_angle(s, dofs, q, "r_shoulder", "z") = -1.5 * std::sin(std::numbers::pi * u);
          dof_angle(s, dofs, q, "r_shoulder", "x") = 0.2 * std::sin(2 * std::numbers::pi * u);
          dof_angle(s, dofs, q, "r_elbow", "x") = 0.4 * u;
          dof_angle(s, dofs, q, "vt6", "x") = 0.05 * u;
          root = Eigen::Vector3d(0.3 * u, 0.0, 0.5 - u);
          turn = Eigen::AngleAxisd(0.6 * u, Eigen::Vector3d::UnitY());
        },
        [&](const std::vector<double>& q, const model::Pose& pose) {
          truth.push_back(q);
          poses.push_back(pose);
        });
    trial.format = "synthetic";
    trial.source_path = "synthetic-abd";
    std::vector<mocap::BoundMarker> b;
    for (std::size_t m = 0; m < kMarkers.size(); ++m)
      b.push_back(mocap::BoundMarker{m, s.site_id(kMarkers[m]), 1.0, kMarkers[m], m < 3});
    plan = ik::make_plan(s, dofs, b, ik::plan_chains(s, dofs, b), ik::PlacementMethod::rigid, trial.marker_names);
    ik::TrialSolveOptions opt;
    opt.common.tolerance_m = 0.002;
    opt.start = ik::StartPose::previous;
    solution = ik::solve_trial(s, dofs, plan, trial, opt);
  }

  [[nodiscard]] report::SolveRecord record() const { return report::SolveRecord{skeleton, dofs, plan, trial, solution, {}}; }
};

}  // namespace rameno::testing
