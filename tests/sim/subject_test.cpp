#include "rameno/sim/subject.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "support/test_humanoid.hpp"

namespace rameno::sim {
namespace {

const Eigen::Vector3d& center(const model::Skeleton& s, const char* j) { return s.joint(s.joint_id(j)).center; }
const Eigen::Vector3d& site(const model::Skeleton& s, const char* n) { return s.site(s.site_id(n)).position; }

TEST(Subject, StatureComesFromTheInfoElseTheSkull) {
  const model::Skeleton base = testing::test_humanoid();
  EXPECT_DOUBLE_EQ(skeleton_stature(base), 1.75);
  model::SkeletonBuilder b;
  model::Joint root;
  root.name = "HumanoidRoot";
  root.center = {0, 0.9, 0};
  b.add_joint(root);
  model::Site tip;
  tip.name = "skull_tip";
  tip.position = {0, 1.62, 0};
  b.add_site(tip, "HumanoidRoot");
  EXPECT_DOUBLE_EQ(skeleton_stature(std::move(b).build()), 1.62);
}

TEST(Subject, ScalingWithoutPerturbationScalesEveryPoint) {
  const model::Skeleton base = testing::test_humanoid();
  SubjectOptions o;
  o.height_m = 1.90;
  o.perturb = false;
  SubjectReport rep;
  const model::Skeleton s = make_subject(base, o, &rep);
  const double k = 1.90 / 1.75;
  EXPECT_DOUBLE_EQ(rep.scale, k);
  ASSERT_EQ(s.joint_count(), base.joint_count());
  for (std::size_t j = 0; j < s.joint_count(); ++j) {
    EXPECT_EQ(s.joints()[j].name, base.joints()[j].name);
    EXPECT_LT((s.joints()[j].center - k * base.joints()[j].center).norm(), 1e-15);
  }
  for (std::size_t i = 0; i < s.sites().size(); ++i)
    EXPECT_LT((s.sites()[i].position - k * base.sites()[i].position).norm(), 1e-15);
  EXPECT_DOUBLE_EQ(skeleton_stature(s), 1.90);
  EXPECT_EQ(s.info().name, "rameno_subject_1");
}

TEST(Subject, PerturbationIsSeededAndWithinItsBounds) {
  const model::Skeleton base = testing::test_humanoid();
  SubjectOptions o;
  SubjectReport r1, r2;
  const model::Skeleton a = make_subject(base, o, &r1);
  EXPECT_EQ(a, make_subject(base, o, &r2));  // deterministic
  o.seed = 2;
  const model::Skeleton c = make_subject(base, o);
  EXPECT_FALSE(a == c);
  EXPECT_GT((center(a, "r_shoulder") - center(c, "r_shoulder")).norm(), 1e-6);
  // Each drawn value within ±2 SD.
  for (int side = 0; side < 2; ++side) {
    EXPECT_LE(std::abs(r1.clavicle_factor[side] - 1.0), 2 * 0.03);
    EXPECT_LE(std::abs(r1.upper_arm_factor[side] - 1.0), 2 * 0.03);
    EXPECT_LE(r1.gh_shift[side].cwiseAbs().maxCoeff(), 2 * 0.005);
    EXPECT_LE(r1.sc_shift[side].cwiseAbs().maxCoeff(), 2 * 0.003);
  }
  EXPECT_NE(r1.upper_arm_factor[0], 1.0);
}

TEST(Subject, SegmentsStretchAndCentresMoveAsDrawn) {
  const model::Skeleton base = testing::test_humanoid();
  SubjectOptions o;
  o.height_m = 1.80;
  o.seed = 17;
  SubjectReport r;
  const model::Skeleton s = make_subject(base, o, &r);
  const double k = r.scale;
  // Upper arm: elbow − (GH without its own shift) = k · factor · base vector.
  const Eigen::Vector3d arm = center(s, "r_elbow") - (center(s, "r_shoulder") - r.gh_shift[0]);
  EXPECT_LT((arm - k * r.upper_arm_factor[0] * (center(base, "r_elbow") - center(base, "r_shoulder"))).norm(), 1e-12);
  const Eigen::Vector3d fore = center(s, "r_wrist") - center(s, "r_elbow");
  EXPECT_LT((fore - k * r.forearm_factor[0] * (center(base, "r_wrist") - center(base, "r_elbow"))).norm(), 1e-12);
  const Eigen::Vector3d clav = (center(s, "r_acromioclavicular") - r.ac_shift[0]) - (center(s, "r_sternoclavicular") - r.sc_shift[0]);
  EXPECT_LT((clav - k * r.clavicle_factor[0] *
                        (center(base, "r_acromioclavicular") - center(base, "r_sternoclavicular"))).norm(),
            1e-12);
  // The scapula stays a rigid body (only scaled): TS -> AA and TS -> AI.
  EXPECT_LT(((site(s, "r_angulus_acromialis") - site(s, "r_trigonum_spinae")) -
             k * (site(base, "r_angulus_acromialis") - site(base, "r_trigonum_spinae"))).norm(), 1e-12);
  EXPECT_LT(((site(s, "r_angulus_inferior") - site(s, "r_trigonum_spinae")) -
             k * (site(base, "r_angulus_inferior") - site(base, "r_trigonum_spinae"))).norm(), 1e-12);
  // The GH site marks the moved GH centre; the epicondyle markers moved with the elbow.
  EXPECT_LT((site(s, "r_glenohumeral_site") - center(s, "r_shoulder")).norm(), 1e-12);
  EXPECT_NEAR(site(s, "r_elbow_lat").y(), center(s, "r_elbow").y(), 1e-12);
  // The spine and the pelvis only scale.
  EXPECT_LT((center(s, "vt1") - k * center(base, "vt1")).norm(), 1e-15);
  EXPECT_LT((site(s, "r_pelvis") - k * site(base, "r_pelvis")).norm(), 1e-15);
}

TEST(Subject, BadOptionsThrow) {
  const model::Skeleton base = testing::test_humanoid();
  SubjectOptions o;
  o.height_m = 0.0;
  EXPECT_THROW((void)make_subject(base, o), std::invalid_argument);
  o.height_m = 1.7;
  o.gh_sd_m = -1.0;
  EXPECT_THROW((void)make_subject(base, o), std::invalid_argument);
}

}  // namespace
}  // namespace rameno::sim
