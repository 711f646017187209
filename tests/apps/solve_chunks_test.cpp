// The warm start in chunks (--chunk-frames, ik::TrialSolveOptions::chunk_frames): the same answer
// on 1 and 2 threads, byte for byte; the same postures as one path through the trial; continuous
// curves at the seams.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "apps/cli_support.hpp"

namespace rameno::clitest {
namespace {

namespace fs = std::filesystem;

class SolveChunks : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("chunks");
    trial_ = (dir_->path / "long.tsv").string();
    ASSERT_EQ(run("simulate ABD --frames 3000 --seed 11 -o " + trial_), 0);
    const std::string common = "solve " + trial_ + " --decimals 12 --format csv,sites --quiet -o ";
    ASSERT_EQ(run(common + (dir_->path / "serial").string() + " --chunk-frames 0"), 0);
    ASSERT_EQ(run(common + (dir_->path / "one").string() + " --chunk-frames 700 --threads 1"), 0);
    ASSERT_EQ(run(common + (dir_->path / "two").string() + " --chunk-frames 700 --threads 2"), 0);
  }
  static void TearDownTestSuite() { delete dir_; }
  static fs::path at(const std::string& run_name, const char* file) { return dir_->path / run_name / file; }
  static TempDir* dir_;
  static std::string trial_;
};
TempDir* SolveChunks::dir_ = nullptr;
std::string SolveChunks::trial_;

TEST_F(SolveChunks, TheThreadCountDoesNotChangeAByte) {
  EXPECT_EQ(slurp(at("one", "angles.csv")), slurp(at("two", "angles.csv")));
  EXPECT_EQ(slurp(at("one", "residuals.csv")), slurp(at("two", "residuals.csv")));
  EXPECT_EQ(slurp(at("one", "sites.csv")), slurp(at("two", "sites.csv")));
  EXPECT_FALSE(slurp(at("one", "angles.csv")).empty());
}

TEST_F(SolveChunks, ThePosturesAreThoseOfOnePathThroughTheTrial) {
  // Every Site where one warm path puts it, to 0.1 mm (sites.csv: 1 um); the shoulder complex's
  // and the spine's angles to 0.01 deg; no DOF more than 1.2 deg away (a DOF the markers hardly
  // determine, such as the forearm's twist, keeps what its path gave it).
  const Table a = read_table(at("serial", "sites.csv")), b = read_table(at("one", "sites.csv"));
  ASSERT_EQ(a.rows.size(), 3000u);
  ASSERT_EQ(b.rows.size(), a.rows.size());
  double worst_site = 0.0;
  for (std::size_t f = 0; f < a.rows.size(); ++f)
    for (std::size_t c = 2; c + 2 < a.header.size(); c += 3) {
      const double d = std::hypot(a.rows[f][c] - b.rows[f][c], a.rows[f][c + 1] - b.rows[f][c + 1], a.rows[f][c + 2] - b.rows[f][c + 2]);
      worst_site = std::max(worst_site, d);
    }
  EXPECT_LE(worst_site, 1e-4);
  const Table s = read_table(at("serial", "angles.csv")), k = read_table(at("one", "angles.csv"));
  ASSERT_EQ(s.header, k.header);
  for (std::size_t c = 2; c < s.header.size(); ++c) {
    const std::string& name = s.header[c];
    if (std::isnan(s.rows[0][c])) continue;  // a text column
    double worst = 0.0;
    for (std::size_t f = 0; f < s.rows.size(); ++f) worst = std::max(worst, std::abs(s.rows[f][c] - k.rows[f][c]));
    const bool girdle_or_spine = name.rfind("r_sternoclavicular", 0) == 0 || name.rfind("r_acromioclavicular", 0) == 0 ||
                                 name.rfind("r_shoulder", 0) == 0 || name.rfind("v", 0) == 0;
    EXPECT_LE(worst, girdle_or_spine ? 0.01 : 1.2) << name;
  }
}

TEST_F(SolveChunks, TheCurvesAreContinuousAtTheSeams) {
  const Table k = read_table(at("one", "angles.csv"));
  for (std::size_t seam = 700; seam < 3000; seam += 700) {
    // The largest change of any angle from one frame to the next: at the seam no larger than in
    // the 30 frames before it, give or take 0.5 deg.
    auto step = [&](std::size_t f) {
      double m = 0.0;
      for (std::size_t c = 2; c < k.header.size(); ++c)
        if (!std::isnan(k.rows[f][c])) m = std::max(m, std::abs(k.rows[f][c] - k.rows[f - 1][c]));
      return m;
    };
    double before = 0.0;
    for (std::size_t f = seam - 30; f < seam; ++f) before = std::max(before, step(f));
    EXPECT_LE(step(seam), before + 0.5) << "seam at frame row " << seam;
  }
}

}  // namespace
}  // namespace rameno::clitest
