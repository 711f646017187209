#include "rameno/mocap/probe.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace rameno::mocap {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Eigen::Quaterniond random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
}

// A pointer with the tip at its origin and four markers along its shaft (asymmetric, like a real one).
ProbeDefinition pointer() {
  ProbeDefinition p;
  p.name = "test-pointer";
  p.markers = {"P1", "P2", "P3", "P4"};
  p.local = {{0.002, -0.016, 0.086}, {0.002, 0.016, 0.086}, {0.002, 0.016, 0.131}, {0.0017, -0.0156, 0.175}};
  p.tip = Eigen::Vector3d::Zero();
  return p;
}

// A segment: three cluster markers and a landmark, in the segment's own frame.
const std::vector<Eigen::Vector3d> kCluster = {{0.03, 0.02, 0.05}, {-0.02, 0.04, 0.05}, {0.0, -0.03, 0.06}};
const Eigen::Vector3d kLandmark(0.01, -0.12, 0.02);

// A probing trial: the segment moves a little (the subject breathes, sways), the pointer's tip
// stays on the landmark while the pointer turns about it. Columns: C1 C2 C3 P1..P4.
MarkerTrial probing_trial(std::mt19937& rng, std::size_t frames) {
  MarkerTrial t;
  t.source_path = "probing.c3d";
  t.rate_hz = 100.0;
  t.resize(frames, 7);
  t.marker_names = {"C1", "C2", "C3", "P1", "P2", "P3", "P4"};
  const ProbeDefinition p = pointer();
  std::normal_distribution<double> small(0.0, 0.05);
  for (std::size_t f = 0; f < frames; ++f) {
    const Eigen::Quaterniond seg = Eigen::Quaterniond(Eigen::AngleAxisd(small(rng), Eigen::Vector3d::UnitY())) *
                                   Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX());
    const Eigen::Vector3d at(0.5 + 0.01 * small(rng), 1.2, -0.1);
    for (std::size_t k = 0; k < 3; ++k) t.at(f, k) = seg * kCluster[k] + at;
    const Eigen::Vector3d tip = seg * kLandmark + at;
    const Eigen::Quaterniond pr = random_rotation(rng);
    for (std::size_t k = 0; k < 4; ++k) t.at(f, 3 + k) = pr * (p.local[k] - p.tip) + tip;
  }
  return t;
}

TEST(Probe, ReconstructsTheLandmarkInTheClusterFrameExactly) {
  std::mt19937 rng(5);
  // The static trial: the segment somewhere else, still.
  MarkerTrial stat;
  stat.source_path = "static.c3d";
  stat.rate_hz = 100.0;
  stat.resize(20, 3);
  stat.marker_names = {"C1", "C2", "C3"};
  const Eigen::Quaterniond rs = random_rotation(rng);
  const Eigen::Vector3d ts(-0.3, 1.0, 0.4);
  for (std::size_t f = 0; f < 20; ++f)
    for (std::size_t k = 0; k < 3; ++k) stat.at(f, k) = rs * kCluster[k] + ts;
  const std::vector<std::size_t> cols{0, 1, 2}, frames{0, 5, 10, 19};
  const auto shape = cluster_shape(stat, cols, frames);
  ASSERT_TRUE(shape.has_value());
  EXPECT_EQ(shape->frames, 4u);

  MarkerTrial probing = probing_trial(rng, 50);
  // Gaps: one probe marker in some frames (three remain: still usable), a cluster marker in
  // others (two remain: the frame cannot count), the whole probe in one.
  for (std::size_t f = 0; f < 10; ++f) probing.at(f, 4) = Eigen::Vector3d(kNaN, kNaN, kNaN);
  for (std::size_t f = 10; f < 15; ++f) probing.at(f, 1) = Eigen::Vector3d(kNaN, kNaN, kNaN);
  for (std::size_t k = 3; k < 7; ++k) probing.at(20, k) = Eigen::Vector3d(kNaN, kNaN, kNaN);
  const std::vector<std::size_t> pcols{3, 4, 5, 6}, ccols{0, 1, 2};
  std::string why;
  const auto lm = probe_landmark(pointer(), probing, pcols, ccols, *shape, &why);
  ASSERT_TRUE(lm.has_value()) << why;
  EXPECT_EQ(lm->frames, 50u - 5u - 1u);
  // In the static trial's coordinates the landmark is where the segment's pose there puts it.
  EXPECT_LT((lm->in_cluster - (rs * kLandmark + ts)).norm(), 1e-9);
  EXPECT_LT(lm->spread_m, 1e-9);
  EXPECT_LT(lm->probe_rms_m, 1e-9);
  EXPECT_LT(lm->cluster_rms_m, 1e-9);

  // As a virtual marker of a trial in which the segment moves, it moves with the cluster.
  MarkerTrial task = probing_trial(rng, 30);
  task.at(7, 2) = Eigen::Vector3d(kNaN, kNaN, kNaN);  // two cluster markers left: a gap
  const std::size_t old_markers = task.marker_count();
  const ProbeDefinition p = pointer();
  EXPECT_EQ(add_virtual_marker(task, "LM", *shape, lm->in_cluster), 29u);
  ASSERT_EQ(task.marker_count(), old_markers + 1);
  EXPECT_EQ(task.marker_names.back(), "LM");
  EXPECT_TRUE(task.is_gap(7, old_markers));
  for (std::size_t f = 0; f < 30; ++f) {
    if (f == 7) continue;
    // The landmark keeps its distances to the cluster markers (it is a point of the segment) ...
    for (std::size_t k = 0; k < 3; ++k)
      EXPECT_NEAR((task.at(f, old_markers) - task.at(f, k)).norm(), (kLandmark - kCluster[k]).norm(), 1e-9);
    // ... and the pointer's tip, which probing_trial put on the landmark, is at its distances from
    // the pointer's markers.
    for (std::size_t k = 0; k < 4; ++k)
      EXPECT_NEAR((task.at(f, old_markers) - task.at(f, 3 + k)).norm(), (p.local[k] - p.tip).norm(), 1e-9);
  }
  EXPECT_THROW(add_virtual_marker(task, "LM", *shape, lm->in_cluster), std::invalid_argument);
}

TEST(Probe, ANoisyPointerGivesASpreadOfTheNoise) {
  std::mt19937 rng(8);
  MarkerTrial probing = probing_trial(rng, 200);
  std::normal_distribution<double> noise(0.0, 0.0005);  // 0.5 mm per coordinate
  for (std::size_t f = 0; f < probing.frame_count(); ++f)
    for (std::size_t k = 3; k < 7; ++k) probing.at(f, k) += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
  const std::vector<std::size_t> ccols{0, 1, 2}, pcols{3, 4, 5, 6};
  ClusterShape shape;
  shape.columns = ccols;
  shape.reference = kCluster;  // the segment's own frame
  shape.frames = 1;
  const auto lm = probe_landmark(pointer(), probing, pcols, ccols, shape);
  ASSERT_TRUE(lm.has_value());
  // The tip is 9-18 cm from the markers, so marker noise is amplified; averaged over 200 frames
  // the estimate is still within a millimetre.
  EXPECT_LT((lm->in_cluster - kLandmark).norm(), 0.001);
  EXPECT_GT(lm->spread_m, 0.0002);
  EXPECT_GT(lm->probe_rms_m, 0.0001);
  EXPECT_LT(lm->cluster_rms_m, 1e-9);
}

TEST(Probe, RefusesWhatCannotBeReconstructed) {
  std::mt19937 rng(9);
  MarkerTrial probing = probing_trial(rng, 5);
  std::string why;
  // Two cluster markers are not a cluster.
  const std::vector<std::size_t> two{0, 1}, all{0, 1, 2, 3, 4};
  EXPECT_FALSE(cluster_shape(probing, two, all, &why).has_value());
  EXPECT_NE(why.find("three or more"), std::string::npos) << why;
  // No frame shows every cluster marker.
  for (std::size_t f = 0; f < 5; ++f) probing.at(f, f % 3) = Eigen::Vector3d(kNaN, kNaN, kNaN);
  const std::vector<std::size_t> ccols{0, 1, 2}, pcols{3, 4, 5, 6};
  EXPECT_FALSE(cluster_shape(probing, ccols, all, &why).has_value());
  EXPECT_NE(why.find("C1, C2, C3"), std::string::npos) << why;
  // No frame with three probe markers and three cluster markers.
  ClusterShape shape;
  shape.columns = ccols;
  shape.reference = kCluster;
  const auto lm = probe_landmark(pointer(), probing, pcols, ccols, shape, &why);
  EXPECT_FALSE(lm.has_value());
  EXPECT_NE(why.find("probing.c3d"), std::string::npos) << why;
}

}  // namespace
}  // namespace rameno::mocap
