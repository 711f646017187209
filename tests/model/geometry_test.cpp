#include "rameno/model/geometry.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace rameno::model {
namespace {

// A small arm with everything with_geometry must carry over: limits, stiffness, segments with
// masses, sites on segments, Humanoid info. The leg is added between the arm's joints, so the
// base's pre-order differs from the order of addition.
Skeleton arm() {
  SkeletonBuilder b;
  HumanoidInfo info;
  info.name = "arm";
  info.version = "2.0";
  info.info["height"] = "1.75";
  b.info(info);
  b.add_joint(Joint{.name = "humanoid_root", .center = {0, 1, 0}});
  b.add_joint(Joint{.name = "r_shoulder",
                    .center = {-0.2, 1.4, 0},
                    .llimit = {-1, -2, -3},
                    .ulimit = {1, 2, 3},
                    .limit_orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY())),
                    .stiffness = {0.1, 0.2, 0.3}},
              std::string_view("humanoid_root"));
  b.add_joint(Joint{.name = "r_hip", .center = {-0.1, 0.9, 0}}, std::string_view("humanoid_root"));
  b.add_joint(Joint{.name = "r_elbow", .center = {-0.2, 1.1, 0}}, std::string_view("r_shoulder"));
  b.add_joint(Joint{.name = "r_knee", .center = {-0.1, 0.5, 0}}, std::string_view("r_hip"));
  b.add_segment(Segment{.name = "r_upperarm", .mass = 2.0, .center_of_mass = {-0.2, 1.25, 0}}, "r_shoulder");
  b.add_segment(Segment{.name = "r_forearm", .mass = 1.2, .center_of_mass = {-0.2, 0.95, 0}}, "r_elbow");
  b.add_site(Site{.name = "r_deltoid", .segment = SegmentId{0}, .position = {-0.25, 1.3, 0}}, "r_shoulder");
  b.add_site(Site{.name = "r_elbow_lat", .segment = SegmentId{1}, .position = {-0.23, 1.1, 0}}, "r_elbow");
  b.add_site(Site{.name = "r_knee_lat", .position = {-0.13, 0.5, 0}}, "r_knee");
  return std::move(b).build();
}

TEST(Geometry, RebuildingWithUnchangedGeometryGivesTheSameSkeleton) {
  const Skeleton s = arm();
  const SkeletonGeometry g = geometry_of(s);
  EXPECT_TRUE(g.extra_sites.empty());
  const Skeleton r = with_geometry(s, g, s.info());
  EXPECT_TRUE(r == s);
  // The same in detail, so that a failure says what differs.
  ASSERT_EQ(r.joint_count(), s.joint_count());
  for (std::size_t i = 0; i < s.joint_count(); ++i) {
    const JointId j{static_cast<std::int32_t>(i)};
    EXPECT_EQ(r.joint(j).name, s.joint(j).name);
    EXPECT_EQ(r.joint(j).parent, s.joint(j).parent);
    EXPECT_EQ(r.joint(j).children, s.joint(j).children);
    EXPECT_EQ(r.joint(j).center, s.joint(j).center);
    EXPECT_EQ(r.joint(j).llimit, s.joint(j).llimit);
    EXPECT_EQ(r.joint(j).ulimit, s.joint(j).ulimit);
    EXPECT_EQ(r.joint(j).stiffness, s.joint(j).stiffness);
    EXPECT_EQ(r.joint(j).limit_orientation.coeffs(), s.joint(j).limit_orientation.coeffs());
    EXPECT_EQ(r.subtree_end(j), s.subtree_end(j));
  }
  ASSERT_EQ(r.site_count(), s.site_count());
  for (std::size_t i = 0; i < s.site_count(); ++i) {
    EXPECT_EQ(r.sites()[i].name, s.sites()[i].name);
    EXPECT_EQ(r.sites()[i].joint, s.sites()[i].joint);
    EXPECT_EQ(r.sites()[i].segment, s.sites()[i].segment);
    EXPECT_EQ(r.sites()[i].position, s.sites()[i].position);
  }
  EXPECT_EQ(r.segments(), s.segments());
  EXPECT_EQ(r.info(), s.info());
  EXPECT_EQ(r.find_site("r_elbow_lat"), s.find_site("r_elbow_lat"));
  EXPECT_EQ(r.find_segment("r_forearm"), s.find_segment("r_forearm"));
}

TEST(Geometry, AMovedJointCentreMovesThatCentreOnly) {
  const Skeleton s = arm();
  SkeletonGeometry g = geometry_of(s);
  const JointId elbow = s.joint_id("r_elbow");
  const Eigen::Vector3d moved(-0.21, 1.08, 0.01);
  g.centers[static_cast<std::size_t>(elbow.value)] = moved;
  const Skeleton r = with_geometry(s, g, s.info());
  for (std::size_t i = 0; i < s.joint_count(); ++i) {
    const JointId j{static_cast<std::int32_t>(i)};
    EXPECT_EQ(r.joint(j).center, j == elbow ? moved : s.joint(j).center) << s.joint(j).name;
  }
  // Geometry, not a posture: what the elbow carries stays where it was.
  for (std::size_t i = 0; i < s.site_count(); ++i) EXPECT_EQ(r.sites()[i].position, s.sites()[i].position);
  EXPECT_EQ(r.segments(), s.segments());
}

TEST(Geometry, AMovedSiteKeepsItsJointAndSegment) {
  const Skeleton s = arm();
  SkeletonGeometry g = geometry_of(s);
  const SiteId lat = s.site_id("r_elbow_lat");
  const Eigen::Vector3d moved(-0.24, 1.09, 0.02);
  g.site_positions[static_cast<std::size_t>(lat.value)] = moved;
  const Skeleton r = with_geometry(s, g, s.info());
  EXPECT_EQ(r.site_id("r_elbow_lat"), lat);
  EXPECT_EQ(r.site(lat).position, moved);
  EXPECT_EQ(r.site(lat).joint, s.joint_id("r_elbow"));
  EXPECT_EQ(r.site(lat).segment, s.find_segment("r_forearm"));
  EXPECT_EQ(r.sites_of(s.joint_id("r_elbow")), s.sites_of(s.joint_id("r_elbow")));
  EXPECT_EQ(r.site(s.site_id("r_deltoid")).position, s.site(s.site_id("r_deltoid")).position);
}

TEST(Geometry, AxesMassesInfoAndExtraSitesAreTaken) {
  const Skeleton s = arm();
  SkeletonGeometry g = geometry_of(s);
  const JointId elbow = s.joint_id("r_elbow");
  const Eigen::Quaterniond axes(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()));
  g.limit_orientations[static_cast<std::size_t>(elbow.value)] = axes;
  g.masses[1] = 1.5;
  g.centers_of_mass[1] = {-0.2, 0.9, 0.01};
  g.extra_sites.push_back(Site{.name = "r_elbow_cluster", .joint = elbow, .position = {-0.2, 1.0, 0.05}});
  HumanoidInfo info = s.info();
  info.name = "subject";
  const Skeleton r = with_geometry(s, g, info);
  EXPECT_EQ(r.info().name, "subject");
  EXPECT_EQ(r.joint(elbow).limit_orientation.coeffs(), axes.coeffs());
  EXPECT_EQ(r.joint(elbow).llimit, s.joint(elbow).llimit);
  EXPECT_EQ(r.segments()[1].name, "r_forearm");
  EXPECT_EQ(r.segments()[1].joint, elbow);
  EXPECT_EQ(r.segments()[1].mass, 1.5);
  EXPECT_EQ(r.segments()[1].center_of_mass, Eigen::Vector3d(-0.2, 0.9, 0.01));
  ASSERT_EQ(r.site_count(), s.site_count() + 1);
  const SiteId extra = r.site_id("r_elbow_cluster");
  EXPECT_EQ(static_cast<std::size_t>(extra.value), s.site_count());  // after the base's own
  EXPECT_EQ(r.site(extra).joint, elbow);
  EXPECT_EQ(r.site(extra).position, Eigen::Vector3d(-0.2, 1.0, 0.05));
}

TEST(Geometry, RejectsGeometryOfAnotherSkeleton) {
  const Skeleton s = arm();
  SkeletonGeometry g = geometry_of(s);
  g.centers.pop_back();
  EXPECT_THROW((void)with_geometry(s, g, s.info()), std::invalid_argument);
  g = geometry_of(s);
  g.masses.push_back(1.0);
  EXPECT_THROW((void)with_geometry(s, g, s.info()), std::invalid_argument);
  g = geometry_of(s);
  g.extra_sites.push_back(Site{.name = "nowhere", .joint = JointId{99}});
  EXPECT_THROW((void)with_geometry(s, g, s.info()), std::invalid_argument);
  g = geometry_of(s);
  g.extra_sites.push_back(Site{.name = "r_deltoid", .joint = JointId{1}});  // a name the base has
  EXPECT_THROW((void)with_geometry(s, g, s.info()), std::invalid_argument);
}

}  // namespace
}  // namespace rameno::model
