// The outlier checks on constructed trials: a rigid cluster of four markers moving smoothly (a
// rotation and a translation, 1 mm noise) and one marker of its own, at 100 Hz; every corruption
// is made by the test, so where the suspects are is known.
#include "rameno/mocap/outliers.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace rameno::mocap {
namespace {

constexpr double kRate = 100.0;
constexpr std::size_t kFrames = 600;
// Cluster markers c0..c3 in the segment's frame (metres): distances 8–15 cm, none equidistant.
const Eigen::Vector3d kCluster[4] = {{0.0, 0.0, 0.0}, {0.10, 0.0, 0.0}, {0.0, 0.08, 0.0}, {0.03, 0.02, 0.12}};

// The segment at time t: up to ~1.3 m/s and 8 m/s² (a brisk arm motion), rotating.
Eigen::Isometry3d segment_pose(double t) {
  Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
  x.translation() = Eigen::Vector3d(0.3 * std::sin(2.0 * t), 1.2 + 0.2 * std::sin(3.0 * t), 0.1 * t);
  x.linear() = (Eigen::AngleAxisd(0.8 * std::sin(1.5 * t), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(0.4 * t, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return x;
}

MarkerTrial make_trial(double noise_m = 0.001, unsigned seed = 7) {
  MarkerTrial t;
  t.format = "synthetic";
  t.source_path = "cluster.tsv";
  t.rate_hz = kRate;
  t.marker_names = {"c0", "c1", "c2", "c3", "lone"};
  t.resize(kFrames, 5);
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, noise_m);
  for (std::size_t f = 0; f < kFrames; ++f) {
    const double time = t.times[f];
    const Eigen::Isometry3d x = segment_pose(time);
    for (std::size_t m = 0; m < 4; ++m) t.at(f, m) = x * kCluster[m] + Eigen::Vector3d(n(rng), n(rng), n(rng));
    t.at(f, 4) = Eigen::Vector3d(-0.4, 1.0 + 0.25 * std::sin(4.0 * time), 0.2 * std::cos(4.0 * time)) +
                 Eigen::Vector3d(n(rng), n(rng), n(rng));
  }
  return t;
}

const std::vector<RigidGroup> kGroups{{{"c0", "c1", "c2", "c3"}}};

// Samples that are gaps in `after` but were not in `before`.
std::vector<std::pair<std::size_t, std::size_t>> new_gaps(const MarkerTrial& before, const MarkerTrial& after) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (std::size_t f = 0; f < before.frame_count(); ++f)
    for (std::size_t m = 0; m < before.marker_count(); ++m)
      if (!before.is_gap(f, m) && after.is_gap(f, m)) out.emplace_back(f, m);
  return out;
}

OutlierReport detect(MarkerTrial& t, const OutlierOptions& o = {}, std::vector<Warning>* w = nullptr) {
  auto r = detect_outliers(t, o, kGroups, w);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().to_string());
  return r.ok() ? std::move(r).value() : OutlierReport{};
}

TEST(Outliers, ACleanTrialLosesNothing) {
  MarkerTrial t = make_trial();
  const MarkerTrial before = t;
  const OutlierReport r = detect(t);
  EXPECT_TRUE(r.runs.empty()) << format_outlier_runs(r, t);
  EXPECT_EQ(r.samples_checked, kFrames * 5);
  EXPECT_EQ(r.samples_removed, 0u);
  EXPECT_EQ(r.groups_checked, 1u);
  EXPECT_TRUE(t == before);
  // 1 mm noise at 100 Hz stays under the floor of 250 m/s² · dt² = 25 mm.
  EXPECT_DOUBLE_EQ(r.jump_threshold_m[0], 250.0 / (kRate * kRate));
}

TEST(Outliers, OneAbsurdCoordinateLosesOnlyThatMarkerInThatFrame) {
  for (double bad : {1e300, -1e300, 150.0, std::numeric_limits<double>::infinity()}) {
    MarkerTrial t = make_trial();
    t.at(200, 1).y() = bad;
    MarkerTrial expected = t;
    expected.at(200, 1) = MarkerTrial::gap();
    const OutlierReport r = detect(t);
    EXPECT_TRUE(t == expected) << "bad = " << bad;  // every other sample is kept as it was
    ASSERT_EQ(r.runs.size(), 1u) << format_outlier_runs(r, t);
    EXPECT_EQ(r.runs[0].marker, 1u);
    EXPECT_EQ(r.runs[0].first, 200u);
    EXPECT_EQ(r.runs[0].last, 200u);
    EXPECT_EQ(r.runs[0].reason, std::isfinite(bad) ? OutlierReason::absurd : OutlierReason::non_finite);
    EXPECT_EQ(r.samples_removed, 1u);
  }
}

TEST(Outliers, AHalfMissingSampleIsNonFinite) {
  MarkerTrial t = make_trial();
  t.at(10, 4).z() = std::numeric_limits<double>::quiet_NaN();
  const OutlierReport r = detect(t);
  EXPECT_EQ(r.removed(OutlierReason::non_finite), 1u);
  EXPECT_TRUE(t.at(10, 4).array().isNaN().all());
}

TEST(Outliers, AGhostPlateauIsRemovedWholeNotOnlyItsEdges) {
  MarkerTrial t = make_trial();
  const MarkerTrial clean = t;
  // 0.12 m for four frames (12 m/s at 100 Hz: below the speed bound, a jump) and 0.6 m for two
  // frames (60 m/s: faster than a human).
  for (std::size_t f = 300; f < 304; ++f) t.at(f, 4) += Eigen::Vector3d(0.0, 0.12, 0.0);
  for (std::size_t f = 450; f < 452; ++f) t.at(f, 2) += Eigen::Vector3d(0.6, 0.0, 0.0);
  const MarkerTrial before = t;
  const OutlierReport r = detect(t);
  const auto gaps = new_gaps(before, t);
  const std::vector<std::pair<std::size_t, std::size_t>> expected{{300, 4}, {301, 4}, {302, 4}, {303, 4},
                                                                  {450, 2}, {451, 2}};
  EXPECT_EQ(gaps, expected) << format_outlier_runs(r, t);
  ASSERT_EQ(r.runs.size(), 2u);
  EXPECT_EQ(r.runs[0].marker, 2u);
  EXPECT_EQ(r.runs[0].reason, OutlierReason::speed);
  EXPECT_EQ(r.runs[1].marker, 4u);
  EXPECT_EQ(r.runs[1].reason, OutlierReason::jump);
  EXPECT_EQ(r.runs[1].first, 300u);
  EXPECT_EQ(r.runs[1].last, 303u);
  // The neighbours of the plateau are untouched.
  EXPECT_TRUE(t.at(299, 4) == clean.at(299, 4));
  EXPECT_TRUE(t.at(304, 4) == clean.at(304, 4));
}

TEST(Outliers, GhostsAtTheTrialsEndsAndNextToAGapAreRemoved) {
  MarkerTrial t = make_trial();
  for (std::size_t f = 0; f < 3; ++f) t.at(f, 4) += Eigen::Vector3d(0.0, 0.0, 0.5);              // the first frames
  for (std::size_t f = kFrames - 2; f < kFrames; ++f) t.at(f, 4) += Eigen::Vector3d(0.3, 0, 0);  // the last ones
  for (std::size_t f = 200; f < 210; ++f) t.at(f, 4) = MarkerTrial::gap();
  for (std::size_t f = 210; f < 213; ++f) t.at(f, 4) += Eigen::Vector3d(-0.2, 0.1, 0.0);  // right after a gap
  const MarkerTrial before = t;
  const OutlierReport r = detect(t);
  const auto gaps = new_gaps(before, t);
  const std::vector<std::pair<std::size_t, std::size_t>> expected{
      {0, 4}, {1, 4}, {2, 4}, {210, 4}, {211, 4}, {212, 4}, {kFrames - 2, 4}, {kFrames - 1, 4}};
  EXPECT_EQ(gaps, expected) << format_outlier_runs(r, t);
}

TEST(Outliers, AStepOfTheTrueMotionIsNotAGhost) {
  // A marker that stops dead (a hand striking a table): the velocity drops from 1 m/s to 0 in one
  // frame, 100 m/s² — within what a human does. Nothing is removed.
  MarkerTrial t = make_trial();
  for (std::size_t f = 0; f < kFrames; ++f) {
    const double x = f < 300 ? 0.01 * static_cast<double>(f) : 3.0;
    t.at(f, 4) = Eigen::Vector3d(x, 1.0, 0.0);
  }
  const OutlierReport r = detect(t);
  EXPECT_EQ(r.samples_removed, 0u) << format_outlier_runs(r, t);
}

TEST(Outliers, AMarkerDriftingOffItsSegmentBreaksRigidity) {
  MarkerTrial t = make_trial();
  // c3 slides up to 8 cm away from the others (along the segment's z, which points from them to
  // it: each of its distances grows by at least 0.85 of the slide) between frames 100 and 199,
  // slowly (no jump), then back.
  for (std::size_t f = 100; f < 200; ++f) {
    const double s = std::sin(M_PI * static_cast<double>(f - 100) / 100.0);
    t.at(f, 3) += segment_pose(t.times[f]).linear() * Eigen::Vector3d(0.0, 0.0, 0.08 * s);
  }
  const MarkerTrial before = t;
  const OutlierReport r = detect(t);
  const auto gaps = new_gaps(before, t);
  ASSERT_FALSE(gaps.empty());
  for (const auto& [f, m] : gaps) {
    EXPECT_EQ(m, 3u) << "frame " << f;  // only the drifting marker, never its partners
    EXPECT_GE(f, 100u);
    EXPECT_LT(f, 200u);
  }
  // Where it is more than 3 cm off (its distances then more than 2.5 cm; the tolerance is 2 cm, the
  // pairs' noise far smaller), it is gone.
  for (std::size_t f = 100; f < 200; ++f)
    if (0.08 * std::sin(M_PI * static_cast<double>(f - 100) / 100.0) > 0.03) {
      EXPECT_TRUE(t.is_gap(f, 3)) << f;
    }
  EXPECT_EQ(r.removed(OutlierReason::rigidity), gaps.size());
}

TEST(Outliers, AGhostLongerThanTheLongestRemovedIsLeftToRigidityAndSaid) {
  MarkerTrial t = make_trial();
  for (std::size_t f = 300; f < 340; ++f) t.at(f, 1) += Eigen::Vector3d(0.0, 0.5, 0.0);  // 0.4 s
  const MarkerTrial before = t;
  std::vector<Warning> w;
  const OutlierReport r = detect(t, {}, &w);
  const auto gaps = new_gaps(before, t);
  ASSERT_EQ(gaps.size(), 40u) << format_outlier_runs(r, t);
  EXPECT_EQ(gaps.front(), std::make_pair(std::size_t{300}, std::size_t{1}));
  EXPECT_EQ(gaps.back(), std::make_pair(std::size_t{339}, std::size_t{1}));
  EXPECT_EQ(r.removed(OutlierReason::rigidity), 40u);
  ASSERT_FALSE(w.empty());
  EXPECT_NE(w[0].message.find("c1"), std::string::npos) << w[0].message;
  EXPECT_NE(w[0].message.find("faster than 15"), std::string::npos) << w[0].message;
}

TEST(Outliers, ASwappedPairIsFoundWithItsFramesAndSwappedBack) {
  MarkerTrial t = make_trial();
  const MarkerTrial clean = t;
  for (std::size_t f = 250; f < 290; ++f) std::swap(t.at(f, 0), t.at(f, 2));
  const OutlierReport r = detect(t);
  ASSERT_EQ(r.runs.size(), 1u) << format_outlier_runs(r, t);
  const OutlierRun& run = r.runs[0];
  EXPECT_EQ(run.reason, OutlierReason::swap);
  EXPECT_EQ(run.marker, 0u);
  ASSERT_TRUE(run.partner.has_value());
  EXPECT_EQ(*run.partner, 2u);
  EXPECT_EQ(run.first, 250u);
  EXPECT_EQ(run.last, 289u);
  EXPECT_TRUE(run.repaired);
  EXPECT_EQ(r.samples_swapped, 80u);
  EXPECT_EQ(r.samples_removed, 0u);
  EXPECT_TRUE(t == clean);  // swapped back exactly
}

TEST(Outliers, ASwappedPairCanBeMadeGapsOrKept) {
  MarkerTrial t = make_trial();
  for (std::size_t f = 100; f < 110; ++f) std::swap(t.at(f, 1), t.at(f, 3));
  MarkerTrial kept = t;
  OutlierOptions o;
  o.swaps = SwapAction::gap;
  const OutlierReport r = detect(t, o);
  EXPECT_EQ(r.removed(OutlierReason::swap), 20u);
  for (std::size_t f = 100; f < 110; ++f) EXPECT_TRUE(t.is_gap(f, 1) && t.is_gap(f, 3)) << f;
  EXPECT_FALSE(t.is_gap(99, 1) || t.is_gap(110, 3));

  o.swaps = SwapAction::keep;
  o.check_motion = false;
  auto k = detect_outliers(kept, o, {});  // without the group, nothing can tell
  ASSERT_TRUE(k.ok());
  EXPECT_TRUE(k->runs.empty());
  const OutlierReport rk = detect(kept, o);
  const auto swap = std::find_if(rk.runs.begin(), rk.runs.end(),
                                 [](const OutlierRun& x) { return x.reason == OutlierReason::swap; });
  ASSERT_NE(swap, rk.runs.end()) << format_outlier_runs(rk, kept);
  EXPECT_EQ(swap->first, 100u);
  EXPECT_EQ(swap->last, 109u);
  EXPECT_FALSE(swap->repaired);
  EXPECT_EQ(rk.samples_swapped, 0u);
}

TEST(Outliers, RemovedSamplesLoseTheirFilledFlag) {
  MarkerTrial t = make_trial();
  t.filled.assign(t.positions.size(), 1);
  t.at(5, 0).x() = 1e300;
  detect(t);
  EXPECT_EQ(t.filled[5 * t.marker_count() + 0], 0);
  EXPECT_EQ(t.filled[5 * t.marker_count() + 1], 1);
}

TEST(Outliers, WithoutARateOnlyTheCoordinatesAreChecked) {
  MarkerTrial t = make_trial();
  t.rate_hz = 0.0;
  for (std::size_t f = 300; f < 303; ++f) t.at(f, 4) += Eigen::Vector3d(0.0, 0.5, 0.0);
  t.at(7, 4).x() = 1e300;
  std::vector<Warning> w;
  auto r = detect_outliers(t, {}, {}, &w);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->samples_removed, 1u);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].message.find("no frame rate"), std::string::npos);
}

TEST(Outliers, BadOptionsAndUnknownGroupMarkersAreArgumentErrors) {
  MarkerTrial t = make_trial();
  OutlierOptions o;
  o.max_speed_m_s = -1.0;
  auto r = detect_outliers(t, o);
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(r.error().argument);
  const std::vector<RigidGroup> bad{{{"c0", "c1", "nope"}}};
  auto g = detect_outliers(t, {}, bad);
  ASSERT_FALSE(g.ok());
  EXPECT_TRUE(g.error().argument);
  EXPECT_NE(g.error().message.find("\"nope\""), std::string::npos);
}

TEST(Outliers, TheSummaryAndTheRunsSayWhatWasFound) {
  MarkerTrial t = make_trial();
  t.at(42, 4).x() = 1e300;
  const OutlierReport r = detect(t);
  EXPECT_EQ(format_outlier_summary(r), "outliers: 1 of 3000 samples made gaps (absurd 1)\n");
  const std::string runs = format_outlier_runs(r, t);
  EXPECT_NE(runs.find("lone"), std::string::npos);
  EXPECT_NE(runs.find("frame 43 "), std::string::npos) << runs;  // the file's numbering, 1-based
  EXPECT_NE(runs.find("absurd"), std::string::npos);
}

}  // namespace
}  // namespace rameno::mocap
