#pragma once
// A reduced humanoid for the tests of the shoulder-rhythm, simulation and truth code, independent
// of the io module: the default model's right-shoulder landmarks, thesis markers and joint centres
// (docs/MODEL.md tables, mm -> m), a five-joint spine and a head for the stature.
#include <string_view>

#include "rameno/model/skeleton.hpp"

namespace rameno::testing {

inline model::Skeleton test_humanoid() {
  using model::Joint;
  using model::Site;
  auto mm = [](double x, double y, double z) { return Eigen::Vector3d(x * 1e-3, y * 1e-3, z * 1e-3); };
  model::SkeletonBuilder b;
  model::HumanoidInfo info;
  info.name = "test_humanoid";
  info.version = "2.0";
  info.info["height"] = "1.75";
  b.info(info);
  auto joint = [&](const char* name, Eigen::Vector3d c, const char* parent) {
    Joint j;
    j.name = name;
    j.center = c;
    if (parent) b.add_joint(j, std::string_view(parent));
    else b.add_joint(j);
  };
  auto site = [&](const char* name, Eigen::Vector3d p, const char* joint_name) {
    Site s;
    s.name = name;
    s.position = p;
    b.add_site(s, joint_name);
  };
  joint("HumanoidRoot", mm(0, 899.4, -80.4), nullptr);
  joint("vl5", mm(0, 1010.7, -101.8), "HumanoidRoot");
  joint("vl1", mm(0, 1156.9, -90.4), "vl5");
  joint("vt8", mm(0, 1288.2, -128.7), "vl1");
  joint("vt1", mm(0, 1457.3, -104.8), "vt8");
  joint("vc7", mm(0, 1480.3, -95.8), "vt1");
  joint("skullbase", mm(0, 1600.0, -77.4), "vc7");
  joint("r_sternoclavicular", mm(-25.0, 1441.2, -43.6), "vt1");
  joint("r_acromioclavicular", mm(-164.6, 1460.0, -95.2), "r_sternoclavicular");
  joint("r_shoulder", mm(-182.0, 1429.6, -97.9), "r_acromioclavicular");
  joint("r_elbow", mm(-182.0, 1146.4, -97.9), "r_shoulder");
  joint("r_wrist", mm(-182.0, 876.1, -97.9), "r_elbow");

  site("sacrum_cra", mm(0, 1025.1, -179.4), "HumanoidRoot");
  site("r_pelvis", mm(-122.5, 972.9, -16.5), "HumanoidRoot");
  site("l_pelvis", mm(122.5, 972.9, -16.5), "HumanoidRoot");
  site("t8_spinous", mm(0, 1275.9, -210.1), "vt8");
  site("vt1", mm(0, 1468.8, -190.3), "vt1");
  site("incisura_jugularis", mm(0, 1434.1, -33.3), "vt1");
  site("processus_xiphoideus", mm(0, 1262.5, 29.2), "vt1");
  site("c7_spinous", mm(0, 1480.3, -162.7), "vc7");
  site("skull_tip", mm(0, 1750.0, -67.4), "skullbase");
  site("r_sternoclavicular_site", mm(-25.0, 1441.8, -28.6), "r_sternoclavicular");
  site("r_acromioclavicular_site", mm(-167.5, 1464.9, -100.9), "r_acromioclavicular");
  site("r_angulus_acromialis", mm(-202.1, 1460.4, -113.8), "r_acromioclavicular");
  site("r_trigonum_spinae", mm(-79.6, 1444.7, -189.8), "r_acromioclavicular");
  site("r_angulus_inferior", mm(-100.2, 1321.6, -197.6), "r_acromioclavicular");
  site("r_acromion", mm(-194.0, 1471.3, -99.2), "r_acromioclavicular");
  site("r_glenohumeral_site", mm(-182.0, 1429.6, -97.9), "r_shoulder");
  site("r_deltoid", mm(-209.0, 1316.3, -97.9), "r_shoulder");
  site("r_humerus_lateral_epicondyle", mm(-215.0, 1146.4, -97.9), "r_shoulder");
  site("r_humerus_medial_epicondyle", mm(-149.0, 1146.4, -97.9), "r_shoulder");
  site("r_elbow_lat", mm(-225.0, 1146.4, -97.9), "r_shoulder");
  site("r_elbow_med", mm(-139.0, 1146.4, -97.9), "r_shoulder");
  site("r_radial_styloid", mm(-182.0, 871.1, -69.9), "r_elbow");
  site("r_ulnar_styloid", mm(-182.0, 881.1, -125.9), "r_elbow");
  site("r_wrist_rad", mm(-182.0, 871.1, -59.9), "r_elbow");
  site("r_wrist_uln", mm(-182.0, 881.1, -135.9), "r_elbow");
  site("r_hand", mm(-197.3, 789.6, -92.5), "r_wrist");
  return std::move(b).build();
}

}  // namespace rameno::testing
