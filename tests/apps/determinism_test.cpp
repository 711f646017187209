// Determinism of `rameno solve` (docs/RELIABILITY.md): the same trial and options give byte-identical
// angles.csv, residuals.csv, motion.mot and summary.json — run twice, and with the frames solved on
// one thread or on two (--start rest: every frame from the rest pose, independent of the others, so
// the parallel solve must not depend on which thread took which frame nor in what order). Only the
// timings ("solve_seconds", "frames_per_second") may differ between runs, and between thread counts
// also the "threads" setting that records the count; the test checks that this line does say it.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <string>

#include "cli_support.hpp"

namespace fs = std::filesystem;
using rameno::clitest::cli;
using rameno::clitest::slurp;
using rameno::clitest::TempDir;

namespace determinism {

const char* const kOutputs[] = {"angles.csv", "residuals.csv", "motion.mot", "summary.json"};

// The file without the lines holding any of `keys`.
std::string without_lines(const std::string& text, std::initializer_list<const char*> keys) {
  std::istringstream in(text);
  std::string line, out;
  while (std::getline(in, line)) {
    if (std::any_of(keys.begin(), keys.end(), [&](const char* k) { return line.find(k) != std::string::npos; })) continue;
    out += line + "\n";
  }
  return out;
}

std::string masked(const fs::path& file, bool across_threads) {
  const std::string text = slurp(file);
  if (file.filename() != "summary.json") return text;
  if (across_threads) return without_lines(text, {"\"solve_seconds\"", "\"frames_per_second\"", "\"threads\""});
  return without_lines(text, {"\"solve_seconds\"", "\"frames_per_second\""});
}

void solve(const fs::path& tmp, const std::string& protocol_args, int threads, const fs::path& out) {
  const std::string trial = std::string(RAMENO_DATA_DIR) + "/trials/synthetic/ABD.tsv";
  const auto r = cli(tmp, "solve " + trial + " " + protocol_args + " --start rest --threads " + std::to_string(threads) +
                              " --format csv,mot --quiet -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : kOutputs) ASSERT_TRUE(fs::is_regular_file(out / f)) << (out / f);
  const std::string summary = slurp(out / "summary.json");
  EXPECT_NE(summary.find("\"threads\": " + std::to_string(threads)), std::string::npos)
      << "summary.json does not record --threads " << threads;
}

void expect_identical(const fs::path& a, const fs::path& b, bool across_threads) {
  for (const char* f : kOutputs) {
    const std::string x = masked(a / f, across_threads), y = masked(b / f, across_threads);
    EXPECT_GT(x.size(), 100u) << (a / f) << " is (nearly) empty";
    if (x == y) continue;
    // Where they part, for the message.
    const auto at = static_cast<std::size_t>(std::mismatch(x.begin(), x.end(), y.begin(), y.end()).first - x.begin());
    const std::size_t line = static_cast<std::size_t>(std::count(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(at), '\n')) + 1;
    ADD_FAILURE() << f << " differs between " << a.filename() << " and " << b.filename() << " from line " << line << ":\n  "
                  << x.substr(x.rfind('\n', at) == std::string::npos ? 0 : x.rfind('\n', at) + 1, 160) << "\n  "
                  << y.substr(y.rfind('\n', at) == std::string::npos ? 0 : y.rfind('\n', at) + 1, 160);
  }
}

void check_protocol(const std::string& name, const std::string& protocol_args) {
  TempDir tmp("determinism-" + name);
  const fs::path a = tmp.path / "threads1-a", b = tmp.path / "threads1-b", c = tmp.path / "threads2";
  solve(tmp.path, protocol_args, 1, a);
  solve(tmp.path, protocol_args, 1, b);
  solve(tmp.path, protocol_args, 2, c);
  if (::testing::Test::HasFatalFailure()) return;
  expect_identical(a, b, false);
  expect_identical(a, c, true);
}

}  // namespace determinism

TEST(Determinism, ThesisProtocolSameBytesTwiceAndOnOneOrTwoThreads) {
  const std::string subject = std::string(RAMENO_DATA_DIR) + "/trials/synthetic/ABD.subject.x3d";
  determinism::check_protocol("thesis", "--model " + subject + " --protocol thesis");
}

TEST(Determinism, DefaultProtocolSameBytesTwiceAndOnOneOrTwoThreads) {
  determinism::check_protocol("default", "");
}

// The masks above hide only what they name: two different solves are told apart.
TEST(Determinism, TheComparisonSeesADifferentSolve) {
  TempDir tmp("determinism-differs");
  const std::string subject = std::string(RAMENO_DATA_DIR) + "/trials/synthetic/ABD.subject.x3d";
  const fs::path a = tmp.path / "tol-a", b = tmp.path / "tol-b";
  determinism::solve(tmp.path, "--model " + subject + " --protocol thesis", 1, a);
  determinism::solve(tmp.path, "--model " + subject + " --protocol thesis --tolerance 0.05", 1, b);
  ASSERT_FALSE(::testing::Test::HasFatalFailure());
  EXPECT_NE(determinism::masked(a / "angles.csv", true), determinism::masked(b / "angles.csv", true));
  EXPECT_NE(determinism::masked(a / "summary.json", true), determinism::masked(b / "summary.json", true));
}
