// The messages of issue 21 ("Messages"): each names the user's path and the cause, with the exit
// code of README.md's "Exit codes" (0 success, 1 a file or data error, 2 bad usage).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "cli_support.hpp"

namespace fs = std::filesystem;

namespace rameno::messages_test {
namespace {

using clitest::cli;
using clitest::CliResult;
using clitest::TempDir;

const std::string kAbd = std::string(RAMENO_DATA_DIR) + "/trials/synthetic/ABD.tsv";

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// A folder with a plain file "afile" in it: an output path below it cannot be created.
struct WithAFile {
  TempDir dir{"messages"};
  fs::path afile = dir.path / "afile";
  WithAFile() { std::ofstream(afile) << "not a folder\n"; }
};

TEST(Messages, CalibrateIntoAFolderThatIsAFileNamesTheOutputAndTheFile) {
  WithAFile w;
  const std::string out = (w.afile / "x.subject.x3d").string();
  const CliResult r = cli(w.dir.path, "calibrate " + kAbd + " -o " + out);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_TRUE(has(r.err, out + ": cannot write the file: " + w.afile.string() + " is a file, not a folder")) << r.err;
  EXPECT_FALSE(has(r.err, ".tmp")) << r.err;  // never the name of a temporary
  EXPECT_FALSE(has(r.out, "scale factors")) << "refused before calibrating: " << r.out;
}

TEST(Messages, ExperimentIntoAFolderThatIsAFileIsRefusedBeforeTheExperiment) {
  WithAFile w;
  const std::string out = (w.afile / "frames").string();
  const CliResult r = cli(w.dir.path, "experiment " + kAbd + " --series 9.1 -o " + out);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_TRUE(has(r.err, out + ": cannot create the output folder: " + w.afile.string() + " is a file, not a folder"))
      << r.err;
  EXPECT_FALSE(has(r.err, "filesystem error")) << r.err;
  EXPECT_FALSE(has(r.err + r.out, "9.1 EM")) << "no series was run: " << r.err;
}

TEST(Messages, SolveIntoAFolderThatIsAFileIsRefusedBeforeSolving) {
  WithAFile w;
  const std::string out = (w.afile / "out").string();
  const CliResult r = cli(w.dir.path, "solve " + kAbd + " -o " + out);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_TRUE(has(r.err, out + ": cannot create the output folder: " + w.afile.string() + " is a file, not a folder"))
      << r.err;
  EXPECT_FALSE(has(r.out, "solved")) << r.out;
}

TEST(Messages, SmoothAboveHalfTheFrameRateIsAUsageErrorBeforeSolving) {
  TempDir dir("messages-smooth");
  const fs::path out = dir.path / "out";
  const CliResult r = cli(dir.path, "solve " + kAbd + " --smooth=500 --format csv,mot -o " + out.string());
  EXPECT_EQ(r.code, 2) << r.err;  // docs/EXPORT.md: bad values are refused before anything is solved
  EXPECT_TRUE(has(r.err, "--smooth=500: the cut-off must be below half the rate of the solved frames of " + kAbd))
      << r.err;
  EXPECT_TRUE(has(r.err, "200 Hz, so below 100 Hz")) << r.err;
  EXPECT_FALSE(has(r.out, "solved")) << r.out;
  EXPECT_FALSE(fs::exists(out));  // nothing written, not even the folder
  // Every 4th frame: the rate of the solved frames is 50 Hz, so 30 Hz is refused too.
  const CliResult s = cli(dir.path, "solve " + kAbd + " --frames 1:400:4 --smooth=30 -o " + out.string());
  EXPECT_EQ(s.code, 2) << s.err;
  EXPECT_TRUE(has(s.err, "50 Hz, one frame in 4 of 200 Hz")) << s.err;
}

TEST(Messages, ViewOfAMissingFolderSaysItDoesNotExist) {
  TempDir dir("messages-view");
  const std::string missing = (dir.path / "nofolder").string();
  const CliResult r = cli(dir.path, "view " + missing);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_TRUE(has(r.err, missing + ": no such folder")) << r.err;
  EXPECT_FALSE(has(r.err, "is not a folder")) << r.err;
  // A file where the folder should be is said to be one.
  const fs::path file = dir.path / "afile";
  std::ofstream(file) << "x\n";
  const CliResult f = cli(dir.path, "view " + file.string());
  EXPECT_EQ(f.code, 1) << f.err;
  EXPECT_TRUE(has(f.err, file.string() + " is a file, not a folder")) << f.err;
}

TEST(Messages, AFolderNamedLikeABundledSetDoesNotHideIt) {
  TempDir dir("messages-shadow");
  // An output folder called "thesis" in the working directory, as `-o thesis` leaves one.
  fs::create_directories(dir.path / "thesis" / "frames");
  const std::string trial = (dir.path / "ABD.tsv").string();
  ASSERT_EQ(cli(dir.path, "simulate ABD --frames 20 --quiet -o " + trial).code, 0);
  // Run from that directory, where "thesis" names the folder as well as the bundled set.
  auto in_dir = [&](const std::string& args) {
    const std::string e = (dir.path / "stderr").string();
    const int status = std::system(("cd '" + dir.path.string() + "' && " + std::string(RAMENO_CLI) + " " + args +
                                    " > /dev/null 2> '" + e + "'")
                                       .c_str());
    return CliResult{WIFEXITED(status) ? WEXITSTATUS(status) : -1, "", rameno::clitest::slurp(e)};
  };
  const CliResult r = in_dir("solve ABD.tsv --markers thesis -o out");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(has(r.err, "is a folder")) << r.err;
  EXPECT_TRUE(fs::exists(dir.path / "out" / "angles.csv"));
  // A folder with a name that is not bundled is still named as the folder it is.
  fs::create_directories(dir.path / "mylab");
  const CliResult m = in_dir("solve ABD.tsv --markers mylab -o out2");
  EXPECT_NE(m.code, 0);
  EXPECT_TRUE(has(m.err, "is a folder, expected a file")) << m.err;
}

TEST(Messages, ConvertWithNegativeDecimalsIsAUsageError) {
  TempDir dir("messages-decimals");
  for (const char* ext : {".trc", ".tsv"}) {
    const std::string out = (dir.path / (std::string("x") + ext)).string();
    const CliResult r = cli(dir.path, "convert " + kAbd + " " + out + " --decimals -1");
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_TRUE(has(r.err, "--decimals -1: ")) << r.err;
    EXPECT_TRUE(has(r.err, "(writing " + out + ")")) << r.err;
    EXPECT_FALSE(fs::exists(out)) << out;
  }
  // In range it is honoured, not ignored.
  const std::string two = (dir.path / "two.tsv").string();
  ASSERT_EQ(cli(dir.path, "convert " + kAbd + " " + two + " --decimals 2").code, 0);
  const std::string text = clitest::slurp(two);
  const std::size_t last = text.rfind('\n', text.size() - 2);
  const std::string line = text.substr(last + 1);
  const std::size_t dot = line.find('.', line.find('\t', line.find('\t') + 1));  // past Frame and Time
  ASSERT_NE(dot, std::string::npos) << line;
  EXPECT_TRUE(std::isdigit(static_cast<unsigned char>(line[dot + 2])) && !std::isdigit(static_cast<unsigned char>(line[dot + 3])))
      << line;
}

}  // namespace
}  // namespace rameno::messages_test
