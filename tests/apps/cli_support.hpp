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
#include <Eigen/Geometry>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "rameno/anatomy/dof_model.hpp"
#include "rameno/mocap/lab_axes.hpp"
#include "rameno/mocap/marker_trial.hpp"
#include "rameno/model/pose.hpp"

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

/// The thesis's right-arm marker set (§7.2.1): pelvis triangle, vt1, acromion, deltoid, epicondyles,
/// styloids, hand.
inline const std::vector<std::string> kThesisRightArm = {"r_pelvis",    "l_pelvis",    "sacrum_cra",  "vt1",
                                                         "r_acromion",  "r_deltoid",   "r_elbow_lat", "r_elbow_med",
                                                         "r_wrist_rad", "r_wrist_uln", "r_hand"};

/// The DOF angles (radians, zero on entry) and the root's placement at u = f / (frames − 1).
using FkMotion = std::function<void(double u, std::vector<double>& q, Eigen::Vector3d& root_translation,
                                    Eigen::Quaterniond& root_rotation)>;

/// A trial whose markers are the model's Sites `sites` posed by `motion`, frame by frame: no noise,
/// no gaps; +Z up as Qualisys writes it.
inline mocap::MarkerTrial fk_trial(const model::Skeleton& s, const anatomy::DofModel& dm, const std::vector<std::string>& sites,
                                   std::size_t frames, double rate_hz, const FkMotion& motion) {
  mocap::MarkerTrial t;
  t.rate_hz = rate_hz;
  t.marker_names = sites;
  t.resize(frames, sites.size());
  t.lab_axes = mocap::LabAxes::z_up();
  model::Pose pose(s);
  model::KinematicsWorkspace fk(s);
  std::vector<double> q;
  for (std::size_t f = 0; f < frames; ++f) {
    const double u = frames > 1 ? static_cast<double>(f) / static_cast<double>(frames - 1) : 0.0;
    q.assign(dm.size(), 0.0);
    Eigen::Vector3d root = Eigen::Vector3d::Zero();
    Eigen::Quaterniond turn = Eigen::Quaterniond::Identity();
    motion(u, q, root, turn);
    dm.to_pose(q, pose);
    pose.root_translation = root;
    pose.root_rotation = turn;
    model::forward_kinematics(s, pose, fk);
    for (std::size_t m = 0; m < sites.size(); ++m) t.at(f, m) = fk.site_position[static_cast<std::size_t>(s.site_id(sites[m]).value)];
  }
  return t;
}

/// q[dof (joint, axis)] in a motion.
inline double& dof_angle(const model::Skeleton& s, const anatomy::DofModel& dm, std::vector<double>& q, const char* joint,
                         const char* axis) {
  return q[static_cast<std::size_t>(dm.find(s, joint, axis)->value)];
}

}  // namespace rameno::clitest
