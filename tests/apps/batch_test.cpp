// rameno batch: 20 trials, one corrupted: 19 solved, 1 reported, exit 1; a second run skips the 19;
// each trial's results are those of `rameno solve` on it alone; manifests with errors are refused.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "apps/cli_support.hpp"

namespace rameno::clitest {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const char* const kMotions[] = {"ABD", "FLX", "EX", "IN"};

fs::path bundled(const std::string& m) { return fs::path(RAMENO_DATA_DIR) / "trials" / "synthetic" / (m + ".tsv"); }

// 20 copies of the bundled trials (5 of each motion) in dir/trials, copy 3 of ABD cut short and
// broken; a CSV manifest solving frames 1:200 of each with the DLS solver.
fs::path make_batch(const fs::path& dir) {
  fs::create_directories(dir / "trials");
  std::string manifest = "trial,options\n";
  for (int i = 1; i <= 5; ++i)
    for (const char* m : kMotions) {
      const std::string name = std::string(m) + "-" + std::to_string(i) + ".tsv";
      fs::copy_file(bundled(m), dir / "trials" / name);
      manifest += "trials/" + name + ",\"--frames 1:200 --solver dls\"\n";
    }
  const fs::path broken = dir / "trials" / "ABD-3.tsv";
  const std::string text = slurp(broken).substr(0, 4000) + "\nnot a number\n";
  std::ofstream(broken, std::ios::binary) << text;
  std::ofstream(dir / "manifest.csv") << manifest;
  return dir / "manifest.csv";
}

nlohmann::json read_json(const fs::path& p) { return nlohmann::json::parse(slurp(p)); }

TEST(BatchCli, NineteenSolvedOneReportedThenTheNineteenSkipped) {
  TempDir tmp("batch");
  const fs::path manifest = make_batch(tmp.path);
  const fs::path out = tmp.path / "out";
  const CliResult first = cli(tmp.path, "batch " + manifest.string() + " -o " + out.string() + " --jobs 2");
  EXPECT_EQ(first.code, 1) << first.err;
  EXPECT_THAT(first.out, HasSubstr("20 trials: 19 solved, 0 skipped"));
  EXPECT_THAT(first.err, HasSubstr("ABD-3"));
  EXPECT_THAT(first.err, HasSubstr("1 of 20 trials failed"));

  const auto table = read_json(out / "batch.json");
  EXPECT_EQ(table["solved"], 19);
  EXPECT_EQ(table["failed"], 1);
  ASSERT_EQ(table["results"].size(), 20u);
  for (const auto& r : table["results"]) {
    if (r["name"] == "ABD-3") {
      EXPECT_EQ(r["status"], "failed");
      // The reader's error, with the file and line.
      EXPECT_THAT(r["error"].get<std::string>(), HasSubstr("ABD-3.tsv:"));
      EXPECT_FALSE(fs::exists(out / "ABD-3" / "angles.csv"));
    } else {
      EXPECT_EQ(r["status"], "solved") << r["name"];
      EXPECT_EQ(r["frames"], 200);
      EXPECT_TRUE(fs::exists(out / r["name"].get<std::string>() / "angles.csv"));
    }
  }
  const std::string csv = slurp(out / "batch.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 21);  // header + 20 trials
  EXPECT_THAT(csv, HasSubstr("ABD-3,"));

  // A solved trial's results are those of `rameno solve` on it alone, with the same options.
  ASSERT_EQ(run("solve " + (tmp.path / "trials" / "FLX-2.tsv").string() + " --frames 1:200 --solver dls -o " +
                (tmp.path / "alone").string()),
            0);
  EXPECT_EQ(slurp(out / "FLX-2" / "angles.csv"), slurp(tmp.path / "alone" / "angles.csv"));
  EXPECT_EQ(slurp(out / "FLX-2" / "residuals.csv"), slurp(tmp.path / "alone" / "residuals.csv"));

  // Again: the 19 are done and skipped (their files untouched), the broken one fails again.
  const auto before = fs::last_write_time(out / "FLX-2" / "angles.csv");
  const CliResult second = cli(tmp.path, "batch " + manifest.string() + " -o " + out.string());
  EXPECT_EQ(second.code, 1);
  EXPECT_THAT(second.out, HasSubstr("20 trials: 0 solved, 19 skipped"));
  EXPECT_EQ(fs::last_write_time(out / "FLX-2" / "angles.csv"), before);
  EXPECT_EQ(read_json(out / "batch.json")["skipped"], 19);

  // Repaired, only it is solved; --force solves all.
  fs::copy_file(bundled("ABD"), tmp.path / "trials" / "ABD-3.tsv", fs::copy_options::overwrite_existing);
  const CliResult third = cli(tmp.path, "batch " + manifest.string() + " -o " + out.string());
  EXPECT_EQ(third.code, 0) << third.err;
  EXPECT_THAT(third.out, HasSubstr("20 trials: 1 solved, 19 skipped (done before; --force solves them again), 0 failed"));
  const CliResult forced = cli(tmp.path, "batch " + manifest.string() + " -o " + out.string() + " --force --quiet");
  EXPECT_EQ(forced.code, 0);
  EXPECT_THAT(forced.out, HasSubstr("20 trials: 20 solved, 0 skipped"));
}

TEST(BatchCli, AChangedRequestIsSolvedAgain) {
  TempDir tmp("batch-changed");
  const fs::path out = tmp.path / "out";
  std::ofstream(tmp.path / "m.json") << R"([{"trial": ")" << bundled("FLX").string()
                                     << R"(", "name": "flx", "options": ["--frames", "1:50"]}])";
  ASSERT_EQ(cli(tmp.path, "batch " + (tmp.path / "m.json").string() + " -o " + out.string()).code, 0);
  EXPECT_EQ(read_json(out / "batch.json")["results"][0]["frames"], 50);
  std::ofstream(tmp.path / "m.json") << R"([{"trial": ")" << bundled("FLX").string()
                                     << R"(", "name": "flx", "options": "--frames 1:80"}])";
  const CliResult again = cli(tmp.path, "batch " + (tmp.path / "m.json").string() + " -o " + out.string());
  EXPECT_EQ(again.code, 0);
  EXPECT_THAT(again.out, HasSubstr("1 solved, 0 skipped"));
  EXPECT_EQ(read_json(out / "batch.json")["results"][0]["frames"], 80);
}

TEST(BatchCli, AStaticTrialInTheManifestCalibratesFirst) {
  TempDir tmp("batch-static");
  ASSERT_EQ(run("simulate STATIC --frames 40 -o " + (tmp.path / "static.tsv").string()), 0);
  std::ofstream(tmp.path / "m.csv") << "name,trial,static,options\nsubj,"
                                    << bundled("ABD").string() << ",static.tsv,--frames 1:30\n";
  const CliResult r = cli(tmp.path, "batch " + (tmp.path / "m.csv").string() + " -o " + (tmp.path / "out").string());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(tmp.path / "out" / "subj" / "subject.x3d"));
  const auto summary = read_json(tmp.path / "out" / "subj" / "summary.json");
  EXPECT_THAT(summary["settings"]["model"].get<std::string>(), HasSubstr("subject.x3d"));
}

TEST(BatchCli, ManifestErrorsNameTheFileAndLine) {
  TempDir tmp("batch-bad");
  std::ofstream(tmp.path / "cols.csv") << "trial,speed\nA.tsv,1\n";
  CliResult r = cli(tmp.path, "batch " + (tmp.path / "cols.csv").string() + " -o " + (tmp.path / "o").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.err, HasSubstr("cols.csv:1: unknown column \"speed\""));
  std::ofstream(tmp.path / "quote.csv") << "trial,options\nA.tsv,\"--frames 1:2\n";
  r = cli(tmp.path, "batch " + (tmp.path / "quote.csv").string() + " -o " + (tmp.path / "o").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.err, HasSubstr("quote.csv:2: a quoted field is not closed"));
  std::ofstream(tmp.path / "bad.json") << R"([{"trial": 3}])";
  r = cli(tmp.path, "batch " + (tmp.path / "bad.json").string() + " -o " + (tmp.path / "o").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.err, HasSubstr("trial 1: \"trial\" must be a string"));
  std::ofstream(tmp.path / "opts.csv") << "trial,options\n" << bundled("ABD").string() << ",--solver nope\n";
  r = cli(tmp.path, "batch " + (tmp.path / "opts.csv").string() + " -o " + (tmp.path / "o").string());
  EXPECT_EQ(r.code, 1);  // a trial's bad options fail that trial, reported in the table
  EXPECT_THAT(slurp(tmp.path / "o" / "batch.csv"), HasSubstr("--solver must be ccd, dls, jt or lm"));
}

}  // namespace
}  // namespace rameno::clitest
