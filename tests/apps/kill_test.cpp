// A killed `rameno solve` or `rameno convert` never leaves a partial output (docs/RELIABILITY.md):
// the tool is started as a child process on a long simulated trial and SIGKILLed at random moments
// (a seeded generator, spread over the whole run, 50 kills in all), and after each kill every
// output path is either absent or a complete file — byte for byte the one an uninterrupted run
// writes, and it parses: angles.csv and residuals.csv with one row a frame, summary.json as JSON,
// the converted marker file read back with every frame. The only other files a kill may leave are
// write_file_atomic's hidden temporaries (".NAME.tmp.PID.RANDOM"), which the next run writing
// into the folder removes.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "cli_support.hpp"
#include "rameno/io/marker_file.hpp"

namespace fs = std::filesystem;
using rameno::clitest::cli;
using rameno::clitest::slurp;
using rameno::clitest::TempDir;

namespace kill_test {

constexpr int kFrames = 2000;

// Starts `rameno ARGS...` (no shell, so the kill reaches the tool itself), output to /dev/null.
pid_t spawn(const std::vector<std::string>& args) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv;
    static std::string exe = RAMENO_CLI;
    argv.push_back(exe.data());
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    std::freopen("/dev/null", "w", stdout);
    std::freopen("/dev/null", "w", stderr);
    ::execv(RAMENO_CLI, argv.data());
    ::_exit(127);
  }
  return pid;
}

// Runs to the end; returns the wall time, fails the test when the tool fails.
double run_whole(const std::vector<std::string>& args) {
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = spawn(args);
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "rameno " << args.front() << " failed";
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Starts it and kills it after `seconds` (or finds it finished). True if the kill landed.
bool run_and_kill(const std::vector<std::string>& args, double seconds) {
  const pid_t pid = spawn(args);
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
}

bool is_temporary_of(const std::string& name, const std::vector<std::string>& outputs) {
  return std::any_of(outputs.begin(), outputs.end(),
                     [&](const std::string& o) { return name.rfind("." + o + ".tmp.", 0) == 0; });
}

// The folder's files that are neither an output nor a temporary of one (there should be none),
// and how many temporaries there are.
std::pair<std::vector<std::string>, int> strays(const fs::path& dir, const std::vector<std::string>& outputs) {
  std::vector<std::string> other;
  int temporaries = 0;
  if (!fs::exists(dir)) return {other, 0};
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (std::find(outputs.begin(), outputs.end(), name) != outputs.end()) continue;
    if (is_temporary_of(name, outputs)) ++temporaries;
    else other.push_back(name);
  }
  return {other, temporaries};
}

std::size_t lines(const std::string& text) { return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')); }

std::string without_timings(const std::string& json_text) {
  auto j = nlohmann::json::parse(json_text);
  j.erase("solve_seconds");
  j.erase("frames_per_second");
  return j.dump();
}

struct LongTrial {
  TempDir tmp{"kill"};
  fs::path trial = tmp.path / "long.tsv";
  LongTrial() {
    const auto r = cli(tmp.path, "simulate ABD --frames " + std::to_string(kill_test::kFrames) + " --quiet -o " + trial.string());
    EXPECT_EQ(r.code, 0) << r.err;
  }
};

}  // namespace kill_test

TEST(KillTest, AKilledSolveLeavesEachOutputAbsentOrComplete) {
  kill_test::LongTrial fx;
  ASSERT_FALSE(HasFailure());
  const std::vector<std::string> outputs = {"angles.csv", "angles-isb.csv", "residuals.csv", "summary.json", "motion.mot"};
  auto args = [&](const fs::path& out) {
    return std::vector<std::string>{"solve", fx.trial.string(), "--model", (fx.tmp.path / "long.subject.x3d").string(),
                                    "--protocol", "thesis", "--start", "rest", "--format", "csv,mot", "--quiet",
                                    "-o", out.string()};
  };
  const fs::path ref = fx.tmp.path / "reference";
  const double seconds = kill_test::run_whole(args(ref));
  ASSERT_FALSE(HasFailure());
  std::vector<std::string> expected;
  for (const auto& o : outputs) expected.push_back(slurp(ref / o));
  ASSERT_EQ(kill_test::lines(expected[0]), kill_test::kFrames + 1u);

  std::mt19937 rng(20261222);
  std::uniform_real_distribution<double> when(0.0, seconds);
  int killed = 0, complete = 0, absent = 0;
  std::vector<fs::path> with_temporaries;
  for (int k = 0; k < 25; ++k) {
    const fs::path out = fx.tmp.path / ("killed-" + std::to_string(k));
    killed += kill_test::run_and_kill(args(out), when(rng));
    for (std::size_t i = 0; i < outputs.size(); ++i) {
      const fs::path p = out / outputs[i];
      if (!fs::exists(p)) {
        ++absent;
        continue;
      }
      ++complete;
      const std::string text = slurp(p);
      if (outputs[i] == "summary.json") {
        ASSERT_TRUE(nlohmann::json::accept(text)) << p << " is not JSON (" << text.size() << " bytes)";
        EXPECT_EQ(kill_test::without_timings(text), kill_test::without_timings(expected[i])) << p;
        EXPECT_EQ(nlohmann::json::parse(text)["frames"], kill_test::kFrames) << p;
      } else {
        if (outputs[i] != "motion.mot") {
          EXPECT_EQ(kill_test::lines(text), kill_test::kFrames + 1u) << p << ": a row a frame and the header";
        }
        EXPECT_TRUE(text == expected[i]) << p << " differs from an uninterrupted run's (" << text.size() << " of "
                                     << expected[i].size() << " bytes)";
      }
    }
    const auto [other, temporaries] = kill_test::strays(out, outputs);
    EXPECT_TRUE(other.empty()) << out << " holds " << other.front();
    if (temporaries > 0) with_temporaries.push_back(out);
  }
  EXPECT_GE(killed, 10) << "most kills should land before the solve ends";
  EXPECT_GT(absent, 0);
  // A run to the end in a folder where a kill left temporaries removes them.
  for (std::size_t i = 0; i < std::min<std::size_t>(with_temporaries.size(), 2); ++i) {
    kill_test::run_whole(args(with_temporaries[i]));
    EXPECT_EQ(kill_test::strays(with_temporaries[i], outputs).second, 0) << with_temporaries[i];
  }
  std::cout << "solve: " << killed << " of 25 killed over " << seconds << " s; " << complete << " outputs complete, "
            << absent << " absent; " << with_temporaries.size() << " folders with temporaries left\n";
}

TEST(KillTest, AKilledConvertLeavesTheOutputAbsentOrComplete) {
  kill_test::LongTrial fx;
  ASSERT_FALSE(HasFailure());
  const std::vector<std::string> formats = {"c3d", "trc", "tsv"};
  std::vector<std::string> expected;
  double seconds = 0.0;
  for (const auto& f : formats) {
    // The same file name as the killed runs' (a TRC header names its file).
    const fs::path ref = fx.tmp.path / ("reference-" + f) / ("converted." + f);
    fs::create_directories(ref.parent_path());
    seconds = std::max(seconds, kill_test::run_whole({"convert", fx.trial.string(), ref.string(), "--quiet"}));
    expected.push_back(slurp(ref));
    const auto back = rameno::io::read_marker_file(ref.string());
    ASSERT_TRUE(back) << back.error().message;
    ASSERT_EQ(back->frame_count(), static_cast<std::size_t>(kill_test::kFrames));
  }
  ASSERT_FALSE(HasFailure());

  std::mt19937 rng(20261223);
  std::uniform_real_distribution<double> when(0.0, seconds);
  int killed = 0, complete = 0;
  std::vector<fs::path> with_temporaries;
  for (int k = 0; k < 25; ++k) {
    const std::size_t f = static_cast<std::size_t>(k) % formats.size();
    const std::string name = "converted." + formats[f];
    const fs::path dir = fx.tmp.path / ("killed-" + std::to_string(k));
    fs::create_directories(dir);
    killed += kill_test::run_and_kill({"convert", fx.trial.string(), (dir / name).string(), "--quiet"}, when(rng));
    if (fs::exists(dir / name)) {
      ++complete;
      const auto back = rameno::io::read_marker_file((dir / name).string());
      ASSERT_TRUE(back) << (dir / name) << ": " << back.error().message;
      EXPECT_EQ(back->frame_count(), static_cast<std::size_t>(kill_test::kFrames)) << (dir / name);
      EXPECT_TRUE(slurp(dir / name) == expected[f]) << (dir / name) << " differs from an uninterrupted run's";
    }
    const auto [other, temporaries] = kill_test::strays(dir, {name});
    EXPECT_TRUE(other.empty()) << dir << " holds " << other.front();
    if (temporaries > 0) with_temporaries.push_back(dir / name);
  }
  EXPECT_GE(killed, 10) << "most kills should land before the conversion ends";
  for (std::size_t i = 0; i < std::min<std::size_t>(with_temporaries.size(), 2); ++i) {
    kill_test::run_whole({"convert", fx.trial.string(), with_temporaries[i].string(), "--quiet"});
    EXPECT_EQ(kill_test::strays(with_temporaries[i].parent_path(), {with_temporaries[i].filename().string()}).second, 0);
  }
  std::cout << "convert: " << killed << " of 25 killed over " << seconds << " s; " << complete << " outputs complete; "
            << with_temporaries.size() << " folders with temporaries left\n";
}
