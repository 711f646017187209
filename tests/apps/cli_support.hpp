#pragma once
/// \file
/// What the end-to-end tests of the command-line tool share: running `rameno` (RAMENO_CLI) as a
/// user would, reading the files it wrote, a scratch folder per test, and trials made by forward
/// kinematics of a model (exact markers: whatever a solve gets wrong is the solver's).

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <limits>
#include <stdexcept>
#include <vector>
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

/// A CSV file's header and rows; a cell that is not a number (text, empty) reads as NaN.
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  /// The column named `name`; throws std::out_of_range when there is none.
  [[nodiscard]] std::size_t column(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    throw std::out_of_range("no column " + name);
  }
};
inline Table read_table(const std::filesystem::path& p) {
  Table t;
  std::istringstream in(slurp(p));
  std::string line, cell;
  if (std::getline(in, line)) {
    std::istringstream h(line);
    while (std::getline(h, cell, ',')) t.header.push_back(cell);
  }
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::istringstream r(line);
    std::vector<double> row;
    while (std::getline(r, cell, ',')) {
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      row.push_back(!cell.empty() && end && *end == '\0' ? v : std::numeric_limits<double>::quiet_NaN());
    }
    t.rows.push_back(std::move(row));
  }
  return t;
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
