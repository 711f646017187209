#pragma once
/// \file
/// Trials made by forward kinematics of a model, for tests of any module above mocap: exact
/// markers, so whatever a solve gets wrong is the solver's.

#include <Eigen/Geometry>
#include <functional>
#include <string>
#include <vector>

#include "rameno/anatomy/dof_model.hpp"
#include "rameno/mocap/lab_axes.hpp"
#include "rameno/mocap/marker_trial.hpp"
#include "rameno/model/pose.hpp"

namespace rameno::testing {

/// The thesis's right-arm marker set (§7.2.1): pelvis triangle, vt1, acromion, deltoid, epicondyles,
/// styloids, hand.
inline const std::vector<std::string> kThesisRightArm = {"r_pelvis",    "l_pelvis",    "sacrum_cra",  "vt1",
                                                         "r_acromion",  "r_deltoid",   "r_elbow_lat", "r_elbow_med",
                                                         "r_wrist_rad", "r_wrist_uln", "r_hand"};

/// The DOF angles (radians, zero on entry) and the root's placement at u = f / (frames − 1).
using FkMotion = std::function<void(double u, std::vector<double>& q, Eigen::Vector3d& root_translation,
                                    Eigen::Quaterniond& root_rotation)>;

/// A trial whose markers are the model's Sites `sites` posed by `motion`, frame by frame: no noise,
/// no gaps; +Z up as Qualisys writes it.
/// `each`, when given, sees every frame's angles and pose (the ground truth).
inline mocap::MarkerTrial fk_trial(const model::Skeleton& s, const anatomy::DofModel& dm, const std::vector<std::string>& sites,
                                   std::size_t frames, double rate_hz, const FkMotion& motion,
                                   const std::function<void(const std::vector<double>&, const model::Pose&)>& each = {}) {
  mocap::MarkerTrial t;
  t.rate_hz = rate_hz;
  t.marker_names = sites;
  t.resize(frames, sites.size());
  t.lab_axes = mocap::LabAxes::z_up();
  model::Pose pose(s);
  model::KinematicsWorkspace fk(s);
  std::vector<double> q;
  for (std::size_t f = 0; f < frames; ++f) {
    const double u = frames > 1 ? static_cast<double>(f) / static_cast<double>(frames - 1) : 0.0;
    q.assign(dm.size(), 0.0);
    Eigen::Vector3d root = Eigen::Vector3d::Zero();
    Eigen::Quaterniond turn = Eigen::Quaterniond::Identity();
    motion(u, q, root, turn);
    dm.to_pose(q, pose);
    pose.root_translation = root;
    pose.root_rotation = turn;
    model::forward_kinematics(s, pose, fk);
    for (std::size_t m = 0; m < sites.size(); ++m) t.at(f, m) = fk.site_position[static_cast<std::size_t>(s.site_id(sites[m]).value)];
    if (each) each(q, pose);
  }
  return t;
}

/// q[dof (joint, axis)] in a motion.
inline double& dof_angle(const model::Skeleton& s, const anatomy::DofModel& dm, std::vector<double>& q, const char* joint,
                         const char* axis) {
  return q[static_cast<std::size_t>(dm.find(s, joint, axis)->value)];
}

}  // namespace rameno::testing
