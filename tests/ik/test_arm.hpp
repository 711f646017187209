#pragma once
// A small upper-limb skeleton for solver tests, independent of the shipped humanoid: thorax root,
// vt1, sternoclavicular, acromioclavicular, glenohumeral, elbow; the thesis's arm markers as Sites.
#include <Eigen/SVD>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "rameno/anatomy/dof_model.hpp"
#include "rameno/ik/chain.hpp"
#include "rameno/ik/frames.hpp"
#include "rameno/model/pose.hpp"
#include "rameno/model/skeleton.hpp"

namespace rameno::testing {

inline model::Skeleton test_arm() {
  using model::Joint;
  using model::Site;
  model::SkeletonBuilder b;
  b.add_joint(Joint{.name = "HumanoidRoot", .center = {0, 1.0, 0}});
  b.add_joint(Joint{.name = "vt1", .center = {0, 1.45, -0.05}}, std::string_view("HumanoidRoot"));
  b.add_joint(Joint{.name = "r_sternoclavicular", .center = {-0.02, 1.42, 0.05}}, std::string_view("vt1"));
  b.add_joint(Joint{.name = "r_acromioclavicular", .center = {-0.16, 1.45, 0.0}}, std::string_view("r_sternoclavicular"));
  b.add_joint(Joint{.name = "r_shoulder", .center = {-0.18, 1.41, 0.01}}, std::string_view("r_acromioclavicular"));
  b.add_joint(Joint{.name = "r_elbow", .center = {-0.19, 1.11, 0.0}}, std::string_view("r_shoulder"));
  b.add_joint(Joint{.name = "r_wrist", .center = {-0.19, 0.86, 0.02}}, std::string_view("r_elbow"));
  b.add_site(Site{.name = "r_pelvis", .position = {-0.12, 0.98, 0.10}}, "HumanoidRoot");
  b.add_site(Site{.name = "l_pelvis", .position = {0.12, 0.98, 0.10}}, "HumanoidRoot");
  b.add_site(Site{.name = "sacrum_cra", .position = {0.0, 1.02, -0.10}}, "HumanoidRoot");
  b.add_site(Site{.name = "vt1", .position = {0.0, 1.46, -0.09}}, "vt1");
  b.add_site(Site{.name = "r_acromion", .position = {-0.17, 1.47, 0.0}}, "r_sternoclavicular");
  b.add_site(Site{.name = "r_deltoid", .position = {-0.22, 1.28, 0.01}}, "r_shoulder");
  b.add_site(Site{.name = "r_elbow_lat", .position = {-0.225, 1.11, 0.0}}, "r_shoulder");
  b.add_site(Site{.name = "r_elbow_med", .position = {-0.15, 1.11, -0.01}}, "r_shoulder");
  b.add_site(Site{.name = "r_wrist_rad", .position = {-0.21, 0.86, 0.04}}, "r_elbow");
  b.add_site(Site{.name = "r_wrist_uln", .position = {-0.19, 0.86, -0.01}}, "r_elbow");
  b.add_site(Site{.name = "r_hand", .position = {-0.20, 0.78, 0.03}}, "r_wrist");
  return std::move(b).build();
}

/// Random angles in [-range, range] for the DOFs of the named joints; others 0.
inline std::vector<double> random_q(const model::Skeleton& s, const anatomy::DofModel& dm,
                                    const std::vector<std::string>& joints, double range, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-range, range);
  std::vector<double> q(dm.size(), 0.0);
  for (const auto& n : joints) {
    const auto& jd = dm.joint(s.joint_id(n));
    for (int k = 0; k < jd.count; ++k) q[static_cast<std::size_t>(jd.first + k)] = u(rng);
  }
  return q;
}

/// The least-squares optimum of turning rigid points about a fixed centre c onto targets, from
/// theory (Kabsch; Arun et al. 1987): R maximises tr(Rᵀ H), H = Σ (x_i − c)(p_i − c)ᵀ, so
/// R = U diag(1, 1, det(U Vᵀ)) Vᵀ for H = U Σ Vᵀ. `cost` receives min Σ |c + R (p_i − c) − x_i|².
inline Eigen::Matrix3d best_rotation_about(const Eigen::Vector3d& c, const std::vector<Eigen::Vector3d>& p,
                                           const std::vector<Eigen::Vector3d>& x, double* cost = nullptr) {
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < p.size(); ++i) h += (x[i] - c) * (p[i] - c).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  const Eigen::Matrix3d r = svd.matrixU() * d * svd.matrixV().transpose();
  if (cost) {
    *cost = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) *cost += (c + r * (p[i] - c) - x[i]).squaredNorm();
  }
  return r;
}

/// A chain of the named joints with the named Sites as end effectors of weight 1.
inline ik::Chain named_chain(const model::Skeleton& s, const anatomy::DofModel& dm, const std::vector<std::string>& joints,
                             const std::vector<std::string>& sites) {
  std::vector<model::JointId> js;
  for (const auto& j : joints) js.push_back(s.joint_id(j));
  std::vector<ik::EndEffector> ee;
  for (const auto& n : sites) ee.push_back(ik::EndEffector{s.site_id(n), 1.0, n});
  return ik::make_chain(s, dm, "test", js, ee);
}

/// The frame of the chain's parent in the rest pose.
inline ik::ParentFrame rest_parent(const model::Skeleton& s, model::KinematicsWorkspace& fk, const ik::Chain& c) {
  model::Pose pose(s);
  model::forward_kinematics(s, pose, fk);
  return ik::parent_frame(s, pose, fk, c.top);
}

/// The named Sites' positions in posture q, as targets.
inline std::vector<ik::Target> site_targets(const model::Skeleton& s, const anatomy::DofModel& dm, model::KinematicsWorkspace& fk,
                                            const std::vector<double>& q, const std::vector<std::string>& sites) {
  model::Pose pose(s);
  dm.to_pose(q, pose);
  model::forward_kinematics(s, pose, fk);
  std::vector<ik::Target> t;
  for (const auto& n : sites) t.push_back(ik::Target{fk.site_position[static_cast<std::size_t>(s.site_id(n).value)], {}});
  return t;
}

/// The SC, AC and GH joints with every axis limited (GH to ±shoulder_limit, the girdle to ±0.15);
/// the AC's y axis with the given static stiffness.
inline anatomy::DofModel limited_girdle(const model::Skeleton& s, double shoulder_limit, double ac_y_stiffness = 1.0) {
  std::vector<anatomy::JointDofSpec> specs;
  for (const char* j : {"r_sternoclavicular", "r_acromioclavicular", "r_shoulder"}) {
    anatomy::JointDofSpec spec;
    spec.joint = j;
    spec.sequence = "xyz";
    const double l = std::string_view(j) == "r_shoulder" ? shoulder_limit : 0.15;
    spec.limits = {anatomy::Range{-l, l}, anatomy::Range{-l, l}, anatomy::Range{-l, l}};
    if (std::string_view(j) == "r_acromioclavicular") spec.static_stiffness = {1.0, ac_y_stiffness, 1.0};
    specs.push_back(spec);
  }
  return anatomy::DofModelBuilder(s, specs, true, "xyz").build();
}

}  // namespace rameno::testing
