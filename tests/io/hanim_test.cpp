#include "rameno/io/hanim.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <unistd.h>

namespace rameno::io {
namespace {

using ::testing::HasSubstr;
using model::JointId;
using model::Skeleton;

const std::string kData = RAMENO_TEST_DATA_DIR "/hanim/";
const std::string kLoa3 = kData + "HAnim1SpecificationLOA3Invisible.x3d";

Skeleton must_read(const std::string& path, std::vector<Warning>* warnings = nullptr, const HanimReadOptions& options = {}) {
  auto r = read_hanim(path, options, warnings);
  if (!r) ADD_FAILURE() << r.error().to_string();
  return r ? std::move(r).value() : Skeleton{};
}

Skeleton must_parse(const std::string& text, const std::string& name, std::vector<Warning>* warnings = nullptr) {
  auto r = parse_hanim(text, name, {}, warnings);
  if (!r) ADD_FAILURE() << r.error().to_string();
  return r ? std::move(r).value() : Skeleton{};
}

bool has_warning(const std::vector<Warning>& ws, const std::string& part) {
  for (const auto& w : ws)
    if (w.message.find(part) != std::string::npos) return true;
  return false;
}

std::string parent_name(const Skeleton& s, const std::string& joint) {
  const auto& j = s.joint(s.joint_id(joint));
  return j.parent ? s.joint(*j.parent).name : std::string();
}

// ---------------------------------------------------------------------------------------------
// The Web3D / NPS LOA 3 humanoid (X3D 3.3 XML, H-Anim 1 joint names with an ISO root name)

TEST(HanimLoa3, LoadsAllJointsAndSites) {
  std::vector<Warning> warnings;
  const Skeleton s = must_read(kLoa3, &warnings);
  // 94 HAnimJoint and 94 HAnimSegment elements with DEF, 109 HAnimSite with DEF (95 in the
  // skeleton, 14 in the humanoid's viewpoints), counted in the file.
  EXPECT_EQ(s.joint_count(), 94u);
  EXPECT_EQ(s.segments().size(), 94u);
  EXPECT_EQ(s.site_count(), 109u);
  EXPECT_EQ(s.joint(s.root()).name, "humanoid_root");
  EXPECT_EQ(s.find_joint("HumanoidRoot"), s.root());
  EXPECT_EQ(s.info().name, "humanoid");
  EXPECT_EQ(s.info().version, "2.0");
  EXPECT_EQ(s.info().info.at("authorEmail"), "HAnim@web3D.org");
  EXPECT_EQ(s.info().info.at("height"), "1.7504");
  EXPECT_EQ(s.info().info.at("authorName"), "Matthew T. Beitler Joe D. Williams Don Brutzman");
  EXPECT_EQ(s.info().info.size(), 7u);
  // X3D 3.3 has no loa field and the info names none: all 24 vertebrae are there, so LOA 3.
  EXPECT_EQ(s.info().loa, 3);
  EXPECT_TRUE(has_warning(warnings, "inferred LOA 3"));
}

TEST(HanimLoa3, RightArmChainByParents) {
  const Skeleton s = must_read(kLoa3);
  EXPECT_EQ(parent_name(s, "r_sternoclavicular"), "vt1");
  EXPECT_EQ(parent_name(s, "r_acromioclavicular"), "r_sternoclavicular");
  EXPECT_EQ(parent_name(s, "r_shoulder"), "r_acromioclavicular");
  EXPECT_EQ(parent_name(s, "r_elbow"), "r_shoulder");
  EXPECT_EQ(parent_name(s, "r_wrist"), "r_elbow");
  EXPECT_EQ(s.find_joint("r_radiocarpal"), s.find_joint("r_wrist"));
  const auto chain = s.path_to_root(s.joint_id("r_wrist"), s.joint_id("vt1"));
  ASSERT_EQ(chain.size(), 5u);
  EXPECT_EQ(s.joint(chain.back()).name, "r_sternoclavicular");
}

TEST(HanimLoa3, AcromioclavicularCentreIsCloseToTheSternoclavicular) {
  // Thesis §7.1: the standard's shoulder-girdle centres are not anatomical. From the file:
  // SC (-0.082, 1.4488, -0.0353), AC (-0.0962, 1.4269, -0.0424); by hand the difference is
  // (-0.0142, -0.0219, -0.0071) m: 1.42 cm lateral and sqrt(0.00073166) = 2.705 cm in all,
  // where a clavicle is about 15 cm long (thesis §8.2).
  const Skeleton s = must_read(kLoa3);
  const Eigen::Vector3d sc = s.joint(s.joint_id("r_sternoclavicular")).center;
  const Eigen::Vector3d ac = s.joint(s.joint_id("r_acromioclavicular")).center;
  EXPECT_EQ(sc, Eigen::Vector3d(-0.082, 1.4488, -0.0353));
  EXPECT_EQ(ac, Eigen::Vector3d(-0.0962, 1.4269, -0.0424));
  EXPECT_NEAR(std::abs(ac.x() - sc.x()), 0.0142, 1e-12);
  EXPECT_NEAR((ac - sc).norm(), std::sqrt(0.00073166), 1e-12);
  EXPECT_LT((ac - sc).norm(), 0.03);
}

TEST(HanimLoa3, SitesAreInHumanoidCoordinates) {
  const Skeleton s = must_read(kLoa3);
  const auto& acromion = s.site(s.site_id("r_acromion_pt"));
  EXPECT_EQ(acromion.position, Eigen::Vector3d(-0.1905, 1.4791, -0.0431));
  EXPECT_EQ(s.joint(acromion.joint).name, "r_sternoclavicular");
  ASSERT_TRUE(acromion.segment.has_value());
  EXPECT_EQ(s.segment(*acromion.segment).name, "r_clavicle");
  // A camera mount of the humanoid's viewpoints field: carried by the root, on no segment.
  const auto& front = s.site(s.site_id("front_view"));
  EXPECT_EQ(front.position, Eigen::Vector3d(0, 0.85, 2.58));
  EXPECT_EQ(front.joint, s.root());
  EXPECT_FALSE(front.segment.has_value());
  // r_eyeball_site_view sits in the skeleton and is USE'd again in viewpoints: read once, where
  // the skeleton puts it.
  const auto& eye = s.site(s.site_id("r_eyeball_site_view"));
  EXPECT_EQ(s.joint(eye.joint).name, "r_eyeball_joint");
  EXPECT_EQ(eye.position, Eigen::Vector3d(-0.034, 1.64, 0.05));
}

TEST(HanimLoa3, ViewpointSitesCanBeLeftOut) {
  HanimReadOptions options;
  options.viewpoint_sites = false;
  const Skeleton s = must_read(kLoa3, nullptr, options);
  EXPECT_EQ(s.site_count(), 95u);
  EXPECT_FALSE(s.find_site("front_view").has_value());
}

TEST(HanimLoa3, RoundTripThroughX3d) {
  const Skeleton s = must_read(kLoa3);
  const std::string x3d = format_hanim_x3d(s);
  EXPECT_THAT(x3d, HasSubstr("version='4.0'"));
  EXPECT_THAT(x3d, HasSubstr("<component level='1' name='HAnim'/>"));
  EXPECT_THAT(x3d, HasSubstr("containerField='skeleton'"));
  EXPECT_THAT(x3d, HasSubstr("DEF='hanim_r_acromioclavicular'"));
  EXPECT_THAT(x3d, HasSubstr("loa='3'"));
  std::vector<Warning> warnings;
  const Skeleton back = must_parse(x3d, "loa3-written.x3d", &warnings);
  EXPECT_TRUE(back == s);
  EXPECT_TRUE(warnings.empty()) << warnings.front().to_string();
  // Writing again gives the same text: the order is canonical.
  EXPECT_EQ(format_hanim_x3d(back), x3d);
}

// ---------------------------------------------------------------------------------------------
// The thesis-style VRML97 fixture (H-Anim 1.1 PROTOs)

TEST(HanimVrml, ReadsTheThesisStyleModel) {
  std::vector<Warning> warnings;
  const Skeleton s = must_read(kData + "thesis_arm.wrl", &warnings);
  ASSERT_EQ(s.joint_count(), 13u);
  EXPECT_EQ(s.segments().size(), 12u);
  EXPECT_EQ(s.site_count(), 14u);  // 13 marker and landmark sites + front_view
  EXPECT_EQ(s.info().name, "thesis_arm");
  EXPECT_EQ(s.info().version, "1.1");
  EXPECT_EQ(s.info().info.at("copyright"), "CC0");
  EXPECT_EQ(s.info().info.at("height"), "1.75");
  // Pre-order, children in file order.
  const char* order[] = {"HumanoidRoot", "sacroiliac", "r_hip", "r_knee", "r_ankle", "vl5", "vt1", "skullbase",
                         "r_sternoclavicular", "r_acromioclavicular", "r_shoulder", "r_elbow", "r_wrist"};
  for (std::size_t i = 0; i < 13; ++i) EXPECT_EQ(s.joints()[i].name, order[i]);
  EXPECT_EQ(parent_name(s, "r_sternoclavicular"), "vt1");
  EXPECT_EQ(parent_name(s, "skullbase"), "vt1");
  EXPECT_EQ(parent_name(s, "r_wrist"), "r_elbow");

  const auto& sc = s.joint(s.joint_id("r_sternoclavicular"));
  EXPECT_EQ(sc.center, Eigen::Vector3d(-0.082, 1.4488, -0.0353));
  // SPEC §7 SC limits, written in radians in the file.
  const double deg = M_PI / 180.0;
  ASSERT_EQ(sc.llimit.size(), 3u);
  EXPECT_NEAR(sc.llimit[0], -30 * deg, 1e-15);
  EXPECT_NEAR(sc.llimit[1], -15 * deg, 1e-15);
  EXPECT_NEAR(sc.llimit[2], -45 * deg, 1e-15);
  EXPECT_EQ(sc.ulimit, (std::vector<double>{0, 45 * deg, 15 * deg}));
  EXPECT_EQ(sc.stiffness, (std::array<double, 3>{0.1, 0.2, 0.3}));
  // limitOrientation 0.2 0.9 -0.3 0.35: the axis is normalised (|axis| = 0.96954...).
  const Eigen::Vector3d axis = Eigen::Vector3d(0.2, 0.9, -0.3).normalized();
  const Eigen::Quaterniond expected(Eigen::AngleAxisd(0.35, axis));
  EXPECT_LT(sc.limit_orientation.angularDistance(expected), 1e-14);
  EXPECT_NEAR(sc.limit_orientation.norm(), 1.0, 1e-15);

  const auto& clavicle = s.segment(*s.find_segment("r_clavicle"));
  EXPECT_EQ(clavicle.mass, 0.156);
  EXPECT_EQ(clavicle.center_of_mass, Eigen::Vector3d(-0.14, 1.46, -0.03));
  EXPECT_EQ(s.joint(clavicle.joint).name, "r_sternoclavicular");

  // Marker sites carried by the joints the thesis's IK chains use (SPEC §11).
  const auto carried_by = [&](const char* site) { return s.joint(s.site(s.site_id(site)).joint).name; };
  EXPECT_EQ(carried_by("r_acromion"), "r_sternoclavicular");
  EXPECT_EQ(carried_by("r_trigonum_spinae"), "r_acromioclavicular");
  EXPECT_EQ(carried_by("r_angulus_inferior"), "r_acromioclavicular");
  EXPECT_EQ(carried_by("r_deltoid"), "r_shoulder");
  EXPECT_EQ(carried_by("r_elbow_lat"), "r_shoulder");
  EXPECT_EQ(carried_by("r_wrist_rad"), "r_elbow");
  EXPECT_EQ(carried_by("r_hand"), "r_wrist");
  EXPECT_EQ(carried_by("vt1"), "vt1");
  EXPECT_EQ(s.site(s.site_id("r_hand")).position, Eigen::Vector3d(-0.2, 0.79, -0.03));  // commas are white space
  EXPECT_EQ(s.site(s.site_id("front_view")).joint, s.root());

  // Canonical order: the root's viewpoint site first, then by joint and segment.
  EXPECT_EQ(s.sites().front().name, "front_view");
  EXPECT_EQ(s.sites()[1].name, "r_pelvis");
  EXPECT_EQ(s.sites().back().name, "r_hand");

  EXPECT_TRUE(has_warning(warnings, "PROTO instance Marker is not an H-Anim node"));
  EXPECT_TRUE(has_warning(warnings, "FancyUnknownNode"));
  // Only part of LOA 1 is there (no left limbs): the root alone is recognisable, LOA 0.
  EXPECT_EQ(s.info().loa, 0);
  EXPECT_TRUE(has_warning(warnings, "inferred LOA 0"));
}

TEST(HanimVrml, RoundTripThroughX3d) {
  const Skeleton s = must_read(kData + "thesis_arm.wrl");
  const std::string x3d = format_hanim_x3d(s);
  // A site and a joint share the name vt1, a site and a segment the name r_hand: DEFs differ.
  EXPECT_THAT(x3d, HasSubstr("DEF='hanim_vt1'"));
  EXPECT_THAT(x3d, HasSubstr("DEF='hanim_vt1_2'"));
  EXPECT_THAT(x3d, HasSubstr("DEF='hanim_r_hand_2'"));
  const Skeleton back = must_parse(x3d, "thesis_arm.x3d");
  EXPECT_TRUE(back == s);
  EXPECT_EQ(back.joint(back.joint_id("r_sternoclavicular")).limit_orientation.coeffs(),
            s.joint(s.joint_id("r_sternoclavicular")).limit_orientation.coeffs());
}

TEST(HanimVrml, RestTransformsAreFoldedIntoTheHumanoidFrame) {
  std::vector<Warning> warnings;
  const Skeleton s = must_read(kData + "rest_transforms.wrl", &warnings);
  const auto near = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return (a - b).norm() < 1e-15; };
  // Joint "shifted": pivot = translation (0, 0.5, 0) + center (0.1, 0.2, 0.3).
  EXPECT_TRUE(near(s.joint(s.joint_id("shifted")).center, {0.1, 0.7, 0.3}));
  // Its children are moved by the translation only: (0, 0.1, 0) + (0, 0.5, 0).
  EXPECT_TRUE(near(s.site(s.site_id("shifted_tip")).position, {0, 0.6, 0}));
  // A Transform inside the segment adds (0.01, 0, 0).
  EXPECT_TRUE(near(s.site(s.site_id("in_transform")).position, {0.01, 0.6, 0}));
  EXPECT_TRUE(near(s.segment(*s.find_segment("shifted_segment")).center_of_mass, {0, 0.7, 0}));
  // Joint "turned": +90 deg about z through (0, 1, 0) maps (1, 1, 0) to (0, 2, 0).
  EXPECT_TRUE(near(s.joint(s.joint_id("turned")).center, {0, 1, 0}));
  EXPECT_TRUE(near(s.joint(s.joint_id("turned_child")).center, {0, 2, 0}));
  EXPECT_TRUE(near(s.site(s.site_id("turned_site")).position, {0, 2, 0}));
  EXPECT_TRUE(has_warning(warnings, "Joint 'turned' has a rotation or scale at rest"));
  EXPECT_FALSE(has_warning(warnings, "Joint 'shifted' has a rotation"));
}

TEST(HanimClassic, ReadsIsoNamesAndTheLoaInfoEntry) {
  std::vector<Warning> warnings;
  const Skeleton s = must_read(kData + "classic.x3dv", &warnings);
  EXPECT_EQ(s.joint_count(), 5u);
  EXPECT_EQ(s.find_joint("HumanoidRoot"), s.root());
  EXPECT_EQ(s.find_joint("r_ankle"), s.find_joint("r_talocrural"));
  EXPECT_EQ(s.find_joint("r_wrist"), s.find_joint("r_radiocarpal"));
  EXPECT_EQ(parent_name(s, "r_talocrural"), "r_knee");
  EXPECT_EQ(s.info().loa, 1);  // from info "loa=1"; not inferred
  EXPECT_FALSE(has_warning(warnings, "inferred"));
  EXPECT_EQ(s.info().translation, Eigen::Vector3d(0.5, 0, -1));
  EXPECT_EQ(s.site(s.site_id("r_lateral_malleolus")).position, Eigen::Vector3d(-0.1006, 0.0658, -0.1075));
  const Skeleton back = must_parse(format_hanim_x3d(s), "classic.x3d");
  EXPECT_TRUE(back == s);
}

TEST(HanimVrml, HierarchyFromTheJointsListWhenNoSkeletonField) {
  // Early H-Anim 1.x files leave humanoidBody empty and only list the joints.
  const std::string text = R"(#VRML V2.0 utf8
DEF r Joint { name "HumanoidRoot" center 0 0.8 0 children [ DEF k Joint { name "vl5" center 0 1 0 } ] }
Humanoid { joints [ USE k USE r ] }
)";
  std::vector<Warning> warnings;
  const Skeleton s = must_parse(text, "listed.wrl", &warnings);
  ASSERT_EQ(s.joint_count(), 2u);
  EXPECT_EQ(s.joint(s.root()).name, "HumanoidRoot");
  EXPECT_EQ(parent_name(s, "vl5"), "HumanoidRoot");
  EXPECT_TRUE(has_warning(warnings, "hierarchy is taken from the joints it lists"));
}

TEST(HanimVrml, ReportsWhatItDropsOrAmends) {
  const std::string text = R"(#VRML V2.0 utf8
Humanoid {
  name "first"
  info [ "loa=2" "noequals" "loa=2" ]
  translation 1 0 0
  center 0 1 0
  rotation 0 0 1 1.5707963267948966
  humanoidBody [
    Joint {
      name "HumanoidRoot"
      stiffness [ 0.5 0.25 ]
      children [
        Segment { children [ Site { translation 0 1 0 } Site { name "kept" } ] }
      ]
    }
  ]
  joints [ Joint { name "orphan" } ]
}
Humanoid { name "second" humanoidBody [ Joint { name "HumanoidRoot" } ] }
)";
  std::vector<Warning> warnings;
  const Skeleton s = must_parse(text, "amended.wrl", &warnings);
  EXPECT_EQ(s.info().name, "first");
  EXPECT_TRUE(has_warning(warnings, "only the first, Humanoid 'first', is read"));
  EXPECT_EQ(s.info().loa, 2);
  EXPECT_TRUE(has_warning(warnings, "info entry \"noequals\" is not key=value"));
  EXPECT_TRUE(has_warning(warnings, "info key loa is given twice"));
  // Rotation by +90 deg about z about center (0, 1, 0), then translation (1, 0, 0):
  // t + c - R c = (1, 0, 0) + (0, 1, 0) - (-1, 0, 0) = (2, 1, 0).
  EXPECT_LT((s.info().translation - Eigen::Vector3d(2, 1, 0)).norm(), 1e-15);
  EXPECT_TRUE(has_warning(warnings, "folded into the translation"));
  EXPECT_EQ(s.joint(s.root()).stiffness, (std::array<double, 3>{0.5, 0.25, 0.0}));
  EXPECT_TRUE(has_warning(warnings, "stiffness has 2 values"));
  EXPECT_EQ(s.site_count(), 1u);
  EXPECT_TRUE(has_warning(warnings, "Site without a name is skipped"));
  EXPECT_TRUE(has_warning(warnings, "Joint 'orphan' is listed in the humanoid's joints but is not part of its skeleton"));
}

TEST(HanimX3d, ReadsX3d4LoaAndRootWithoutContainerField) {
  const std::string text = R"(<?xml version="1.0" encoding="UTF-8"?>
<X3D profile='Immersive' version='4.0'>
  <Scene>
    <Transform translation='5 0 0'>
      <HAnimHumanoid name='x3d4' version='2.0' loa='2' info='"loa=3"'>
        <HAnimJoint DEF='r' name='humanoid_root' center='0 0.9 0'>
          <HAnimSite name='on_the_joint' translation='0 0.95 0.1'/>
        </HAnimJoint>
        <HAnimJoint USE='r' containerField='joints'/>
      </HAnimHumanoid>
    </Transform>
  </Scene>
</X3D>
)";
  std::vector<Warning> warnings;
  const Skeleton s = must_parse(text, "x3d4.x3d", &warnings);
  EXPECT_EQ(s.info().loa, 2);  // the loa field wins over the info entry
  EXPECT_TRUE(has_warning(warnings, "disagrees with its loa field 2"));
  EXPECT_TRUE(has_warning(warnings, "no containerField='skeleton'"));
  ASSERT_EQ(s.site_count(), 1u);
  EXPECT_FALSE(s.sites()[0].segment.has_value());
  EXPECT_EQ(s.sites()[0].position, Eigen::Vector3d(0, 0.95, 0.1));  // humanoid frame: the Transform outside is not model space
  EXPECT_TRUE(must_parse(format_hanim_x3d(s), "x3d4-again.x3d") == s);
}

TEST(HanimX3d, ReadsH_Anim11PrototypesInXml) {
  // The X3D XML encoding of an H-Anim 1.1 model: ProtoInstances with fieldValues.
  const std::string text = R"(<?xml version="1.0" encoding="UTF-8"?>
<X3D profile='Immersive' version='3.0'>
  <Scene>
    <ProtoDeclare name='Joint'><ProtoInterface/><ProtoBody><Group/></ProtoBody></ProtoDeclare>
    <ProtoInstance name='Humanoid'>
      <fieldValue name='name' value='proto_humanoid'/>
      <fieldValue name='info' value='"authorName=someone"'/>
      <fieldValue name='humanoidBody'>
        <ProtoInstance name='Joint' DEF='root'>
          <fieldValue name='name' value='HumanoidRoot'/>
          <fieldValue name='center' value='0 1 0'/>
          <fieldValue name='children'>
            <ProtoInstance name='Segment'>
              <fieldValue name='name' value='sacrum'/>
              <fieldValue name='mass' value='3.5'/>
              <fieldValue name='children'>
                <ProtoInstance name='Site'>
                  <fieldValue name='name' value='tip'/>
                  <fieldValue name='translation' value='0 1.1 0'/>
                </ProtoInstance>
              </fieldValue>
            </ProtoInstance>
          </fieldValue>
        </ProtoInstance>
      </fieldValue>
    </ProtoInstance>
  </Scene>
</X3D>
)";
  const Skeleton s = must_parse(text, "protos.x3d");
  EXPECT_EQ(s.info().name, "proto_humanoid");
  EXPECT_EQ(s.info().info.at("authorName"), "someone");
  ASSERT_EQ(s.joint_count(), 1u);
  EXPECT_EQ(s.joint(s.root()).center, Eigen::Vector3d(0, 1, 0));
  EXPECT_EQ(s.segment(*s.find_segment("sacrum")).mass, 3.5);
  EXPECT_EQ(s.site(s.site_id("tip")).position, Eigen::Vector3d(0, 1.1, 0));
}

TEST(HanimX3d, DefsInsideScriptFieldsCanBeUsedLater) {
  const std::string text = R"(<X3D><Scene>
  <Script DEF='S'><field name='target' type='SFNode' accessType='initializeOnly'>
    <HAnimJoint DEF='j' name='humanoid_root' center='0 1 0'/></field></Script>
  <HAnimHumanoid><HAnimJoint USE='j' containerField='skeleton'/></HAnimHumanoid>
</Scene></X3D>)";
  const Skeleton s = must_parse(text, "script.x3d");
  EXPECT_EQ(s.joint(s.root()).center, Eigen::Vector3d(0, 1, 0));
}

// ---------------------------------------------------------------------------------------------
// Writer

TEST(HanimWriter, RotationsRoundTripBitForBit) {
  // 200 joints with arbitrary limit orientations (axes not normalised, angles on every branch,
  // from tiny to beyond 2 pi) and a humanoid rotation: read, write, read gives the same bits.
  std::mt19937_64 rng(19774);
  std::uniform_real_distribution<double> unit(-1, 1), angle(-13, 13);
  std::string text = "#VRML V2.0 utf8\nHumanoid { rotation 0.3 -0.4 0.5 2.2 humanoidBody [ Joint { name \"HumanoidRoot\" children [\n";
  for (int i = 0; i < 200; ++i) {
    double a = angle(rng);
    if (i % 5 == 0) a *= 1e-6;
    if (i == 1) a = 1e9;  // far beyond any branch the writer would choose
    char line[256];
    std::snprintf(line, sizeof line, "Joint { name \"j%d\" limitOrientation %.17g %.17g %.17g %.17g }\n", i, unit(rng), unit(rng),
                  unit(rng), a);
    text += line;
  }
  text += "] } ] }\n";
  const Skeleton s = must_parse(text, "rotations.wrl");
  ASSERT_EQ(s.joint_count(), 201u);
  const Skeleton back = must_parse(format_hanim_x3d(s), "rotations.x3d");
  ASSERT_EQ(back.joint_count(), 201u);
  for (std::size_t i = 0; i < s.joint_count(); ++i)
    EXPECT_EQ(back.joints()[i].limit_orientation.coeffs(), s.joints()[i].limit_orientation.coeffs()) << s.joints()[i].name;
  EXPECT_EQ(back.info().rotation.coeffs(), s.info().rotation.coeffs());
  EXPECT_TRUE(back == s);
  // The rotation as read is the file's, within rounding of the axis-angle written.
  const auto& j1 = s.joint(s.joint_id("j1"));
  EXPECT_NEAR(std::abs(j1.limit_orientation.w()), std::abs(std::cos(0.5e9)), 1e-9);
  const Eigen::Quaterniond hr(Eigen::AngleAxisd(2.2, Eigen::Vector3d(0.3, -0.4, 0.5).normalized()));
  EXPECT_LT(s.info().rotation.angularDistance(hr), 1e-14);
}

TEST(HanimWriter, EscapesNamesAndInfo) {
  model::SkeletonBuilder b;
  model::HumanoidInfo info;
  info.name = "Ann's \"model\" <v2> & co";
  info.version = "2.0";
  info.loa = 1;
  info.info["note"] = "a \"quoted\" back\\slash, tab\there";
  info.info["empty"] = "";
  b.info(info);
  b.add_joint(model::Joint{.name = "humanoid_root", .center = {0, 0.9, 0}});
  b.add_joint(model::Joint{.name = "a b", .center = {0, 1, 0}}, std::string_view("humanoid_root"));
  b.add_joint(model::Joint{.name = "a_b", .center = {0, 1.1, 0}}, std::string_view("a b"));
  b.add_joint(model::Joint{.name = "9lives", .center = {1e-300, -0.0, 123456789.125}}, std::string_view("a_b"));
  b.add_segment(model::Segment{.name = "", .mass = 0.5}, "a b");
  b.add_site(model::Site{.name = "tip&<'>", .segment = model::SegmentId{0}, .position = {0.1, 0.2, 0.3}}, "a b");
  const Skeleton s = std::move(b).build();
  const std::string x3d = format_hanim_x3d(s);
  EXPECT_THAT(x3d, HasSubstr("DEF='hanim_a_b'"));
  EXPECT_THAT(x3d, HasSubstr("DEF='hanim_a_b_2'"));
  EXPECT_THAT(x3d, HasSubstr("DEF='hanim_9lives'"));
  EXPECT_THAT(x3d, HasSubstr("DEF='hanim_segment_0'"));
  const Skeleton back = must_parse(x3d, "escaped.x3d");
  EXPECT_TRUE(back == s);
  EXPECT_EQ(back.info().info.at("note"), "a \"quoted\" back\\slash, tab\there");
  EXPECT_EQ(back.info().name, info.name);

  HanimWriteOptions no_prefix;
  no_prefix.def_prefix = "";
  no_prefix.reference_lists = false;
  const std::string bare = format_hanim_x3d(s, no_prefix);
  EXPECT_THAT(bare, HasSubstr("DEF='_9lives'"));  // an XML ID cannot start with a digit
  EXPECT_THAT(bare, ::testing::Not(HasSubstr("containerField='joints'")));
  EXPECT_TRUE(must_parse(bare, "bare.x3d") == s);
}

TEST(HanimWriter, RefusesInconsistentSkeletons) {
  model::SkeletonBuilder b;
  b.add_joint(model::Joint{.name = "humanoid_root"});
  b.add_joint(model::Joint{.name = "sacroiliac"}, std::string_view("humanoid_root"));
  b.add_segment(model::Segment{.name = "pelvis"}, "sacroiliac");
  // The site claims the pelvis but is carried by the root.
  b.add_site(model::Site{.name = "odd", .segment = model::SegmentId{0}}, "humanoid_root");
  const Skeleton s = std::move(b).build();
  const auto reason = hanim_unwritable_reason(s);
  ASSERT_TRUE(reason.has_value());
  EXPECT_THAT(*reason, HasSubstr("odd"));
  EXPECT_THROW((void)format_hanim_x3d(s), std::invalid_argument);
  EXPECT_FALSE(hanim_unwritable_reason(must_read(kData + "thesis_arm.wrl")).has_value());

  model::SkeletonBuilder c;
  c.add_joint(model::Joint{.name = std::string("bad\x01name")});
  EXPECT_TRUE(hanim_unwritable_reason(std::move(c).build()).has_value());
}

TEST(HanimWriter, WritesFilesAtomicallyAndNeverOverAnInput) {
  const Skeleton s = must_read(kData + "classic.x3dv");
  const auto dir = std::filesystem::temp_directory_path() / ("rameno_hanim_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string out = (dir / "classic.x3d").string();
  EXPECT_TRUE(write_hanim_x3d(out, s).ok());
  EXPECT_TRUE(must_read(out) == s);
  const auto refused = write_hanim_x3d(out, s, {}, {out});
  ASSERT_FALSE(refused.ok());
  EXPECT_THAT(refused.error().to_string(), HasSubstr("refusing"));
  std::filesystem::remove_all(dir);
}

TEST(HanimSyntax, IsDetectedFromContent) {
  EXPECT_EQ(detect_hanim_syntax("#VRML V2.0 utf8\n"), HanimSyntax::vrml97);
  EXPECT_EQ(detect_hanim_syntax("\xEF\xBB\xBF#VRML V2.0 utf8\n"), HanimSyntax::vrml97);
  EXPECT_EQ(detect_hanim_syntax("#X3D V3.3 utf8\n"), HanimSyntax::x3d_classic);
  EXPECT_EQ(detect_hanim_syntax("#X3D V4.0 utf8\n"), HanimSyntax::x3d_classic);
  EXPECT_EQ(detect_hanim_syntax("  \n<?xml version='1.0'?><X3D/>"), HanimSyntax::x3d_xml);
  EXPECT_EQ(detect_hanim_syntax("<X3D/>"), HanimSyntax::x3d_xml);
  EXPECT_FALSE(detect_hanim_syntax("#VRML V1.0 ascii\n").has_value());
  EXPECT_FALSE(detect_hanim_syntax("HIERARCHY\nROOT Hips\n").has_value());
  EXPECT_FALSE(detect_hanim_syntax("").has_value());
}

}  // namespace
}  // namespace rameno::io
