#include "rameno/ik/plan.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "ik/test_arm.hpp"
#include "rameno/anatomy/defaults.hpp"
#include "rameno/ik/ccd.hpp"

namespace rameno::ik {
namespace {

std::vector<BoundMarker> bind_all(const model::Skeleton& s, const std::vector<std::string>& names,
                                    const std::vector<std::string>& root = {}) {
  std::vector<BoundMarker> out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    BoundMarker b;
    b.marker = i;
    b.site = s.site_id(names[i]);
    b.label = names[i];
    b.root = std::find(root.begin(), root.end(), names[i]) != root.end();
    out.push_back(b);
  }
  return out;
}

const std::vector<std::string> kThesisMarkers = {"r_pelvis", "l_pelvis", "sacrum_cra", "vt1", "r_acromion",
                                                 "r_deltoid", "r_elbow_lat", "r_elbow_med", "r_wrist_rad",
                                                 "r_wrist_uln", "r_hand"};

TEST(PlanChains, FollowsTheThesisHierarchy) {
  // §7.3.5: root (pelvis) -> spine to vt1 -> SC (acromion) -> AC + GH (D, EM, EL) -> elbow -> wrist.
  const auto s = testing::test_arm();
  const auto dm = anatomy::DofModel::uniform(s);
  const auto markers = bind_all(s, kThesisMarkers, {"r_pelvis", "l_pelvis", "sacrum_cra"});
  const auto chains = plan_chains(s, dm, markers);
  ASSERT_EQ(chains.size(), 5u);
  EXPECT_EQ(chains[0].joints, (std::vector<std::string>{"vt1"}));
  EXPECT_EQ(chains[0].effectors, (std::vector<std::string>{"vt1"}));
  EXPECT_EQ(chains[1].joints, (std::vector<std::string>{"r_sternoclavicular"}));
  EXPECT_EQ(chains[1].effectors, (std::vector<std::string>{"r_acromion"}));
  EXPECT_EQ(chains[2].joints, (std::vector<std::string>{"r_shoulder", "r_acromioclavicular"}));
  EXPECT_EQ(chains[2].effectors, (std::vector<std::string>{"r_deltoid", "r_elbow_lat", "r_elbow_med"}));
  EXPECT_EQ(chains[3].joints, (std::vector<std::string>{"r_elbow"}));
  EXPECT_EQ(chains[4].joints, (std::vector<std::string>{"r_wrist"}));
}

TEST(PlanChains, MissingMarkersMergeChainsAndSeveralPrimaryBasesWork) {
  const auto s = testing::test_arm();
  const auto dm = anatomy::DofModel::uniform(s);
  // No acromion marker: SC joins the AC + GH chain below vt1.
  auto markers = bind_all(s, {"vt1", "r_deltoid", "r_elbow_lat"});
  auto chains = plan_chains(s, dm, markers);
  ASSERT_EQ(chains.size(), 2u);
  EXPECT_EQ(chains[1].joints, (std::vector<std::string>{"r_shoulder", "r_acromioclavicular", "r_sternoclavicular"}));
  // Primary bases at the shoulder and at the elbow of an arm-only trial.
  markers = bind_all(s, {"r_elbow_lat", "r_wrist_rad", "r_hand"});
  chains = plan_chains(s, dm, markers, {s.joint_id("r_acromioclavicular"), s.joint_id("r_elbow")});
  ASSERT_EQ(chains.size(), 4u);
  EXPECT_EQ(chains[0].joints, (std::vector<std::string>{"r_shoulder"}));
  EXPECT_EQ(chains[1].joints, (std::vector<std::string>{"r_elbow"}));
  EXPECT_EQ(chains[2].joints, (std::vector<std::string>{"r_wrist"}));
  EXPECT_EQ(chains[3].joints, (std::vector<std::string>{"r_wrist"}));  // from the second base
}

// A thorax marker that places the root (the ISB sets' IJ, PX, C7, T8) holds the joints between the
// root and it at rest: the chains below start from its joint. As an ordinary marker it would close
// the vt1 chain; without it, vt1 would join the clavicle's chain and be bent to fit the acromion.
TEST(PlanChains, RootMarkersAboveThePelvisMakeTheirJointABase) {
  const auto s = testing::test_arm();
  const auto dm = anatomy::DofModel::uniform(s);
  auto chains = plan_chains(s, dm, bind_all(s, {"vt1", "r_acromion", "r_deltoid"}, {"vt1"}));
  ASSERT_EQ(chains.size(), 2u);
  EXPECT_EQ(chains[0].joints, (std::vector<std::string>{"r_sternoclavicular"}));
  EXPECT_EQ(chains[1].joints, (std::vector<std::string>{"r_shoulder", "r_acromioclavicular"}));
  chains = plan_chains(s, dm, bind_all(s, {"r_pelvis", "r_acromion", "r_deltoid"}, {"r_pelvis"}));
  ASSERT_EQ(chains.size(), 2u);
  EXPECT_EQ(chains[0].joints, (std::vector<std::string>{"r_sternoclavicular", "vt1"}));
}

TEST(MakePlan, ResolvesEffectorsByLabelAndRejectsUnknownNames) {
  const auto s = testing::test_arm();
  const auto dm = anatomy::DofModel::uniform(s);
  auto markers = bind_all(s, {"r_deltoid", "r_elbow_lat", "r_elbow_med"});
  markers[0].label = "D";
  const std::vector<std::string> names = {"r_deltoid", "r_elbow_lat", "r_elbow_med"};
  const std::vector<ChainSpec> spec{{"shoulder", {"r_sternoclavicular", "r_acromioclavicular", "r_shoulder"}, {"r_elbow_lat", "D"}}};
  const Plan p = make_plan(s, dm, markers, spec, PlacementMethod::none, names);
  ASSERT_EQ(p.chains.size(), 1u);
  EXPECT_EQ(p.effector_markers[0], (std::vector<std::size_t>{1, 0}));
  const std::vector<ChainSpec> bad{{"shoulder", {"r_shoulder"}, {"EX"}}};
  EXPECT_THROW(make_plan(s, dm, markers, bad, PlacementMethod::none, names), std::invalid_argument);
}

// A spine of 17 vertebrae (vl5 … vt1) on a sagittal curve, for the spreading property of §9.2.2.
model::Skeleton spine() {
  model::SkeletonBuilder b;
  b.add_joint(model::Joint{.name = "HumanoidRoot", .center = {0, 1.0, 0}});
  std::vector<std::string> names;
  for (int i = 5; i >= 1; --i) names.push_back("vl" + std::to_string(i));
  for (int i = 12; i >= 1; --i) names.push_back("vt" + std::to_string(i));
  std::string parent = "HumanoidRoot";
  for (std::size_t i = 0; i < names.size(); ++i) {
    const double t = static_cast<double>(i) / 16.0;
    b.add_joint(model::Joint{.name = names[i], .center = {0, 1.05 + 0.45 * t, -0.03 * std::sin(std::numbers::pi * t)}},
                std::string_view(parent));
    parent = names[i];
  }
  b.add_site(model::Site{.name = "vt1", .position = {0, 1.51, -0.07}}, "vt1");
  return std::move(b).build();
}

TEST(SpineChain, TheBendIsSpreadOverTheVertebrae) {
  const auto s = spine();
  const auto dm = anatomy::default_dof_model(s);
  const auto markers = bind_all(s, {"vt1"});
  const auto specs = plan_chains(s, dm, markers);
  ASSERT_EQ(specs.size(), 1u);
  ASSERT_EQ(specs[0].joints.size(), 17u);
  const Plan plan = make_plan(s, dm, markers, specs, PlacementMethod::none, {"vt1"});
  // Target: a forward flexion of 30° spread evenly over the column in truth.
  std::vector<double> truth(dm.size(), 0.0);
  for (const auto& j : specs[0].joints) truth[static_cast<std::size_t>(dm.find(s, j, "x")->value)] = (30.0 / 17.0) * std::numbers::pi / 180.0;
  model::Pose pose(s);
  model::KinematicsWorkspace fk(s);
  dm.to_pose(truth, pose);
  model::forward_kinematics(s, pose, fk);
  const std::vector<Target> targets{Target{fk.site_position[0], {}}};
  std::vector<double> q(dm.size(), 0.0);
  model::Pose rest(s);
  model::forward_kinematics(s, rest, fk);
  CcdWorkspace ws;
  ws.resize(s, dm);
  SolverOptions common;
  CcdOptions opt;
  common.tolerance_m = 0.002;
  const ChainReport r =
      solve_ccd(s, dm, plan.chains[0], targets, parent_frame(s, rest, fk, plan.chains[0].top), q, common, opt, ws);
  ASSERT_TRUE(r.converged);
  double total = 0.0, largest = 0.0;
  for (const auto& j : specs[0].joints) {
    const double a = dm.joint_rotation(s.joint_id(j), q).angularDistance(Eigen::Quaterniond::Identity());
    total += a;
    largest = std::max(largest, a);
  }
  EXPECT_GT(total, 0.0);
  EXPECT_LT(largest / total, 0.25) << "one vertebra carries " << 100 * largest / total << "% of the bend";
}

}  // namespace
}  // namespace rameno::ik
