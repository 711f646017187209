// A program outside the rameno tree that uses the installed library through find_package(rameno):
// a skeleton built in code and posed, then the solve pipeline run on the bundled abduction trial
// (argv[1] = rameno's data folder, argv[2] = a scratch output folder), as a Python binding or a
// batch tool would call it.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <rameno/model/pose.hpp>
#include <rameno/model/skeleton.hpp>
#include <rameno/pipeline/solve.hpp>
#include <string>
#include <vector>

namespace {

bool forward_kinematics_works() {
  rameno::model::SkeletonBuilder b;
  rameno::model::Joint root;
  root.name = "HumanoidRoot";
  root.center = {0, 1, 0};
  b.add_joint(root);
  rameno::model::Joint elbow;
  elbow.name = "r_elbow";
  elbow.center = {0, 1.5, 0};
  b.add_joint(elbow, std::string_view("HumanoidRoot"));
  const auto skel = std::move(b).build();
  rameno::model::KinematicsWorkspace ws(skel);
  rameno::model::Pose pose(skel);
  rameno::model::forward_kinematics(skel, pose, ws);
  return skel.find_joint("humanoid_root") && ws.joint_position[1].y() == 1.5;
}

bool pipeline_works(const std::string& data, const std::string& out) {
  rameno::pipeline::SolveJob job;
  job.trial_path = data + "/trials/synthetic/ABD.tsv";
  job.model_path = data + "/trials/synthetic/ABD.subject.x3d";
  job.set_path = data + "/markersets/thesis.json";
  job.solve.frames = rameno::ik::FrameSelection::parse("1:1400:50");
  job.exports.formats = {rameno::report::ExportFormat::csv};
  job.outdir = out;
  std::vector<rameno::Warning> warnings;
  const auto outcome = rameno::pipeline::run_solve(job, warnings);
  if (!outcome.ok()) {
    std::cout << outcome.error().to_string() << "\n";
    return false;
  }
  const auto& st = outcome->report.stats;
  std::cout << "solved " << st.frames << " frames, marker RMS " << st.marker_rms_m * 1000 << " mm\n";
  return st.frames == 28 && st.marker_rms_m > 0 && st.marker_rms_m < 0.03 &&
         std::filesystem::exists(std::filesystem::path(out) / "summary.json");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cout << "usage: consumer DATA_DIR OUT_DIR\n";
    return 2;
  }
  if (forward_kinematics_works() && pipeline_works(argv[1], argv[2])) {
    std::cout << "consumer ok\n";
    return 0;
  }
  std::cout << "consumer failed\n";
  return 1;
}
