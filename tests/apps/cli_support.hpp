#pragma once
/// \file
/// What the end-to-end tests of the command-line tool share: running `rameno` (RAMENO_CLI) as a
/// user would, reading the files it wrote, a scratch folder per test, and trials made by forward
/// kinematics of a model (exact markers: whatever a solve gets wrong is the solver's).

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "support/fk_trial.hpp"

namespace rameno::clitest {

/// The whole file, bytes as they are ("" when it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Runs `rameno ARGS`, stdout and stderr together into *out; returns the exit code (-1 if it did
/// not exit normally).
inline int run(const std::string& args, std::string* out = nullptr) {
  const std::string cmd = std::string(RAMENO_CLI) + " " + args + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return -1;
  std::string text;
  char buf[4096];
  std::size_t k;
  while ((k = std::fread(buf, 1, sizeof buf, p)) > 0) text.append(buf, k);
  const int status = ::pclose(p);
  if (out) *out = text;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

struct CliResult {
  int code = -1;
  std::string out, err;
};

/// Runs `rameno ARGS` with stdout and stderr kept apart (in files under `dir`).
inline CliResult cli(const std::filesystem::path& dir, const std::string& args) {
  const std::string o = (dir / "stdout").string(), e = (dir / "stderr").string();
  const int status = std::system((std::string(RAMENO_CLI) + " " + args + " >" + o + " 2>" + e).c_str());
  return CliResult{WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(o), slurp(e)};
}

/// A fresh folder in the system's temporary directory, removed with its contents at scope end.
struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& name)
      : path(std::filesystem::temp_directory_path() / ("rameno-" + name + "-" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

using rameno::testing::dof_angle;
using rameno::testing::fk_trial;
using rameno::testing::FkMotion;
using rameno::testing::kThesisRightArm;

}  // namespace rameno::clitest
