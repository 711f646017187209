#include "rameno/io/truth.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "support/test_humanoid.hpp"
#include "rameno/anatomy/defaults.hpp"
#include "rameno/math/angle.hpp"
#include "rameno/math/rotation.hpp"
#include "rameno/sim/simulate.hpp"

namespace rameno::io {
namespace {

using math::deg_to_rad;

sim::SimulatedTrial small_trial(std::size_t frames = 60) {
  const model::Skeleton s = testing::test_humanoid();
  const anatomy::DofModel dm = anatomy::default_dof_model(s);
  sim::SimulationOptions o;
  o.frames = frames;
  o.heading_rad = deg_to_rad(40);
  o.position = {0.3, 0.0, -0.2};
  o.sway_rad = deg_to_rad(2);
  return sim::simulate(s, dm, sim::MotionSource::of(sim::Motion::external_rotation), o);
}

TEST(TruthFile, PathsSitNextToTheTrial) {
  EXPECT_EQ(truth_path_for("data/trials/ABD.tsv"), "data/trials/ABD.truth.csv");
  EXPECT_EQ(subject_path_for("ABD.tsv"), "ABD.subject.x3d");
}

TEST(TruthFile, RoundTripsToThePrintedPrecision) {
  const sim::GroundTruth t = small_trial().truth;
  const std::string text = format_truth_csv(t);
  EXPECT_EQ(text.rfind("# rameno ground truth 1\n", 0), 0u);
  auto r = parse_truth_csv(text, "t.truth.csv");
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  const sim::GroundTruth& u = *r;
  EXPECT_EQ(u.frame_numbers, t.frame_numbers);
  EXPECT_EQ(u.dof_labels, t.dof_labels);
  EXPECT_EQ(u.metadata, t.metadata);
  EXPECT_TRUE(u.lab_axes == t.lab_axes);
  EXPECT_DOUBLE_EQ(u.rate_hz, t.rate_hz);
  ASSERT_EQ(u.frames.size(), t.frames.size());
  for (std::size_t f = 0; f < t.frames.size(); ++f) {
    const auto &a = t.frames[f], &b = u.frames[f];
    EXPECT_NEAR(u.times[f], t.times[f], 1e-6);
    EXPECT_LT((a.root_translation - b.root_translation).norm(), 1e-6);  // 3 decimals of mm
    EXPECT_LT(math::angle_between(a.root_rotation, b.root_rotation), 1e-7);
    EXPECT_LT(math::angle_between(a.humerothoracic_rotation, b.humerothoracic_rotation), 1e-5);
    EXPECT_NEAR(a.humerothoracic.elevation, b.humerothoracic.elevation, deg_to_rad(1e-4));
    EXPECT_NEAR(a.girdle.scapula.upward_rotation, b.girdle.scapula.upward_rotation, deg_to_rad(1e-4));
    for (std::size_t j = 0; j < 3; ++j) EXPECT_LT(math::angle_between(a.joint_rotations[j], b.joint_rotations[j]), 1e-7);
    for (std::size_t p = 0; p < sim::kTruthPointCount; ++p) EXPECT_LT((a.points[p] - b.points[p]).norm(), 1e-6);
    for (std::size_t d = 0; d < t.dof_labels.size(); ++d) EXPECT_NEAR(u.dof_angle(f, d), t.dof_angle(f, d), deg_to_rad(1e-4));
  }
  // Writing what was read gives the same text (the values are already rounded).
  EXPECT_EQ(format_truth_csv(u).substr(0, 2000), text.substr(0, 2000));
}

// The text with line `n` (1-based) replaced.
std::string with_line(std::string text, std::size_t n, const std::string& replacement) {
  std::size_t begin = 0;
  for (std::size_t i = 1; i < n; ++i) begin = text.find('\n', begin) + 1;
  const std::size_t end = text.find('\n', begin);
  return text.replace(begin, end - begin, replacement);
}

std::size_t header_line(const std::string& text) {
  std::size_t n = 1, pos = 0;
  while (text.compare(pos, 5, "frame") != 0) {
    pos = text.find('\n', pos) + 1;
    ++n;
  }
  return n;
}

std::string line_at(const std::string& text, std::size_t n) {
  std::size_t begin = 0;
  for (std::size_t i = 1; i < n; ++i) begin = text.find('\n', begin) + 1;
  return text.substr(begin, text.find('\n', begin) - begin);
}

TEST(TruthFile, ErrorsNameTheLineAndColumn) {
  const std::string good = format_truth_csv(small_trial(5).truth);
  const std::size_t h = header_line(good);
  auto expect_error = [](const std::string& text, std::size_t line, const std::string& needle) {
    auto r = parse_truth_csv(text, "bad.truth.csv");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().file, "bad.truth.csv");
    EXPECT_EQ(r.error().line, line) << r.error().to_string();
    EXPECT_NE(r.error().message.find(needle), std::string::npos) << r.error().to_string();
  };
  expect_error(with_line(good, 1, "# something else"), 1, "rameno truth file");
  expect_error(with_line(good, 3, "# lab_axes=x,x,z"), 3, "lab_axes");
  expect_error(with_line(good, 4, "# rate_hz=-3"), 4, "rate_hz");
  expect_error(with_line(good, 5, "# no equals sign"), 5, "key=value");
  // Keys the writer could not write back (found by the fuzz target: a data row glued into a key).
  expect_error(with_line(good, 5, "# bad key,1.5=2"), 5, "[A-Za-z0-9_.-]+");
  expect_error(with_line(good, 5, "# note=a\rb"), 5, "carriage return");
  std::string header = line_at(good, h);
  expect_error(with_line(good, h, header.replace(header.find("root_qw"), 7, "root_qq")), h, "root_qw");
  // A quote inside a DOF label: read, but not writable (found by truth_fuzz).
  std::string quoted = line_at(good, h);
  expect_error(with_line(good, h, quoted.insert(quoted.rfind(',') + 3, "\"")), h, "DOF label");
  std::string row = line_at(good, h + 2);
  expect_error(with_line(good, h + 2, row + ",1"), h + 2, "fields");
  std::string nan_row = row;
  nan_row.replace(nan_row.find(',', nan_row.find(',') + 1) + 1, 1, "x");
  expect_error(with_line(good, h + 2, nan_row), h + 2, "root_x_mm");
  expect_error(with_line(good, h + 2, "1" + row.substr(row.find(','))), h + 2, "increase");
  // A quaternion that is not unit: root_qw (column 6) set to 3.
  std::string q = row;
  std::size_t at = 0;
  for (int i = 0; i < 5; ++i) at = q.find(',', at) + 1;
  q.replace(at, q.find(',', at) - at, "3");
  expect_error(with_line(good, h + 2, q), h + 2, "unit quaternion");
  // Components whose squares overflow (norm infinite) are not unit either; this threw (truth_fuzz).
  q = row;
  q.replace(at, q.find(',', at) - at, "1e200");
  expect_error(with_line(good, h + 2, q), h + 2, "unit quaternion");
  expect_error(good.substr(0, good.find('\n', good.find("\nframe") + 1) + 1), h, "no data line");
  EXPECT_FALSE(parse_truth_csv(std::string("\0\0", 2), "bin").ok());
}

TEST(TruthFile, WritingRefusesUnwritableMetadata) {
  sim::GroundTruth t = small_trial(3).truth;
  t.metadata["bad key"] = "x";
  EXPECT_THROW((void)format_truth_csv(t), std::invalid_argument);
  t.metadata.erase("bad key");
  t.metadata["note"] = "two\nlines";
  EXPECT_FALSE(write_truth_csv("/nonexistent-dir/x.truth.csv", t).ok());
}

TEST(TruthFile, TruncatedOrCorruptedFilesGiveErrorsNotCrashes) {
  const std::string good = format_truth_csv(small_trial(4).truth);
  for (std::size_t n = 0; n < good.size(); n += 37) {
    auto r = parse_truth_csv(good.substr(0, n), "cut.truth.csv");
    if (!r.ok()) {
      EXPECT_FALSE(r.error().message.empty());
    }
  }
  std::string flipped = good;
  for (std::size_t i = 0; i < flipped.size(); i += 53) {
    flipped[i] = static_cast<char>(flipped[i] ^ 0x15);
    auto r = parse_truth_csv(flipped, "flipped.truth.csv");
    if (!r.ok()) {
      EXPECT_FALSE(r.error().message.empty());
    }
  }
}

}  // namespace
}  // namespace rameno::io
