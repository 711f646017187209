// `rameno solve --format …` and `rameno view`, run as a user would, and the pages and animations
// they write, looked at in real browsers: the viewer in Debian's headless Chromium, the X3D and
// VRML files in the X_ITE X3D browser, the BVH in Blender. The browser checks skip when Chromium,
// Node.js or the viewer's npm packages are absent; the Blender check when Blender is. Screenshots
// are kept in <build>/test-artefacts/.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <pugixml.hpp>
#include <sstream>

#include "rameno/anatomy/defaults.hpp"
#include "rameno/io/hanim.hpp"
#include "rameno/io/qualisys_tsv.hpp"
#include "rameno/math/rotation.hpp"
#include "rameno/math/slerp.hpp"
#include "rameno/model/pose.hpp"
#include "cli_support.hpp"

extern char** environ;

namespace fs = std::filesystem;
using rameno::clitest::slurp;

namespace {

struct ShellRun {
  int code = -1;
  std::string out;
};

// Runs a shell command, capturing stdout (stderr goes to the test log).
ShellRun sh(const std::string& cmd) {
  ShellRun r;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t k;
  while ((k = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, k);
  const int status = ::pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

const std::string kCli = RAMENO_CLI;
const std::string kModel = std::string(RAMENO_DATA_DIR) + "/models/rameno-humanoid.x3d";
const fs::path kViewerScripts = fs::path(RAMENO_DATA_DIR).parent_path() / "viewer" / "scripts";
// The viewer's npm packages live in the build tree (viewer/CMakeLists.txt); tests run there.
const fs::path kModules = fs::current_path() / "viewer" / "node_modules";

// An ABD-like trial made by forward kinematics of the default humanoid: the subject turns and
// walks while abducting the right arm to 86° and back. Qualisys TSV, +Z up, millimetres, 50 Hz.
fs::path synthetic_trial(const fs::path& dir, std::size_t frames = 60) {
  using namespace rameno;
  const model::Skeleton s = io::read_hanim(kModel).value();
  const anatomy::DofModel dm = anatomy::default_dof_model(s);
  const auto t = clitest::fk_trial(s, dm, clitest::kThesisRightArm, frames, 50,
                                   [&](double u, std::vector<double>& q, Eigen::Vector3d& root, Eigen::Quaterniond& turn) {
                                     clitest::dof_angle(s, dm, q, "r_shoulder", "z") = -1.5 * std::sin(std::numbers::pi * u);
                                     clitest::dof_angle(s, dm, q, "r_elbow", "x") = 0.4 * u;
                                     root = Eigen::Vector3d(0.3 * u, 0.0, 0.5 - u);
                                     turn = Eigen::AngleAxisd(0.6 * u, Eigen::Vector3d::UnitY());
                                   });
  const fs::path p = dir / "abd.tsv";
  EXPECT_TRUE(io::write_qualisys_tsv(p.string(), t).ok());
  return p;
}

// One solve for all the tests: every format, keys reduced.
class Export : public ::testing::Test {
 protected:
  static inline fs::path dir, out;
  static inline std::string solve_output;
  static void SetUpTestSuite() {
    dir = fs::temp_directory_path() / ("rameno-view-test-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    out = dir / "out";
    const fs::path trial = synthetic_trial(dir);
    const ShellRun r = sh(kCli + " solve " + trial.string() + " --start previous --tolerance 0.002 --format all" +
                     " --reduce-rotation 0.5 --reduce-position 0.001 -o " + out.string() + " 2>&1");
    solve_output = r.out;
    ASSERT_EQ(r.code, 0) << r.out;
  }
  static void TearDownTestSuite() { fs::remove_all(dir); }

  static fs::path artefacts() {
    const fs::path a = fs::current_path() / "test-artefacts";
    fs::create_directories(a);
    return a;
  }
  static std::string browser_skip_reason() {
    if (!fs::exists("/usr/bin/chromium")) return "Debian's chromium is not installed";
    if (sh("node --version >/dev/null 2>&1").code != 0) return "node is not installed";
    if (!fs::exists(kModules / "playwright-core")) return "the viewer's npm packages are not installed in " + kModules.string();
    return {};
  }
  // Runs a browser script and returns its JSON; skips on exit 77.
  static nlohmann::json script(const std::string& name, const std::string& arguments, bool* skipped) {
    const ShellRun r = sh("node " + (kViewerScripts / name).string() + " --modules " + kModules.string() + " " + arguments);
    *skipped = r.code == 77;
    const std::size_t brace = r.out.rfind("\n{");
    const std::string line = brace == std::string::npos ? r.out : r.out.substr(brace + 1);
    EXPECT_TRUE(r.code == 0 || r.code == 77) << r.out;
    try {
      return nlohmann::json::parse(line);
    } catch (...) {
      ADD_FAILURE() << "not JSON: " << r.out;
      return {};
    }
  }
};

TEST_F(Export, SolveWritesEveryFormatAndReportsTheKeyReduction) {
  for (const char* f : {"angles.csv", "residuals.csv", "summary.json", "motion.mot", "motion.x3d", "motion.wrl",
                        "motion.bvh", "motion.json", "sites.csv"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  EXPECT_NE(solve_output.find("key reduction: rotations"), std::string::npos) << solve_output;
  EXPECT_NE(solve_output.find("wrote " + (out / "motion.x3d").string()), std::string::npos) << solve_output;
  // Bad options are refused before any solving.
  EXPECT_EQ(sh(kCli + " solve x.tsv --format csv,fbx -o " + (dir / "bad").string() + " 2>/dev/null").code, 2);
  EXPECT_EQ(sh(kCli + " solve x.tsv --x3d-motion gif -o " + (dir / "bad").string() + " 2>/dev/null").code, 2);
}

TEST_F(Export, SmoothOptionTakesAnOptionalCutOff) {
  const fs::path trial = dir / "abd.tsv";
  const ShellRun r = sh(kCli + " solve " + trial.string() + " --format bvh --smooth -o " + (dir / "s6").string() + " 2>&1");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("smoothing: 6 Hz"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir / "s6" / "angles.csv"));  // csv was not asked for
  const ShellRun r2 = sh(kCli + " solve " + trial.string() + " --format bvh --smooth=4 -o " + (dir / "s4").string() + " 2>&1");
  ASSERT_EQ(r2.code, 0) << r2.out;
  EXPECT_NE(r2.out.find("smoothing: 4 Hz"), std::string::npos) << r2.out;
  // 50 Hz frames cannot be low-passed at 30 Hz: bad usage, found before solving (docs/EXPORT.md).
  const ShellRun r3 = sh(kCli + " solve " + trial.string() + " --format bvh --smooth=30 -o " + (dir / "s30").string() + " 2>&1");
  EXPECT_EQ(r3.code, 2) << r3.out;
  EXPECT_NE(r3.out.find("below half the rate of the solved frames"), std::string::npos) << r3.out;
  EXPECT_EQ(r3.out.find(" converged"), std::string::npos) << r3.out;  // nothing was solved
}

TEST_F(Export, ViewWritesOneSelfContainedPage) {
  const ShellRun r = sh(kCli + " view " + out.string() + " 2>&1");
  if (r.code != 0 && r.out.find("was not built") != std::string::npos) GTEST_SKIP() << r.out;
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string page = slurp(out / "view.html");
  EXPECT_NE(page.find("<script type=\"application/json\" id=\"rameno-motion\">{"), std::string::npos);
  EXPECT_EQ(page.find("<!--RAMENO-MOTION-->"), std::string::npos);
  // Self-contained: nothing loaded from anywhere.
  EXPECT_EQ(page.find("<script src="), std::string::npos);
  EXPECT_EQ(page.find("<link "), std::string::npos);
  // A folder without motion.json is told what to do.
  fs::create_directories(dir / "empty");
  const ShellRun e = sh(kCli + " view " + (dir / "empty").string() + " 2>&1");
  EXPECT_EQ(e.code, 1);
  EXPECT_NE(e.out.find("--format"), std::string::npos) << e.out;
}

TEST_F(Export, ViewServesThePageOnLoopback) {
  if (sh(kCli + " view " + out.string() + " >/dev/null 2>&1").code != 0) GTEST_SKIP() << "the viewer template is not built";
  int pipefd[2];
  ASSERT_EQ(::pipe(pipefd), 0);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, pipefd[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&fa, pipefd[0]);
  const std::string o = out.string();
  std::vector<char*> argv{const_cast<char*>(kCli.c_str()), const_cast<char*>("view"), const_cast<char*>(o.c_str()),
                          const_cast<char*>("--serve"), const_cast<char*>("--port"), const_cast<char*>("0"), nullptr};
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, kCli.c_str(), &fa, nullptr, argv.data(), environ), 0);
  ::close(pipefd[1]);
  // Read until the "serving http://127.0.0.1:PORT/" line.
  std::string said;
  char c;
  while (said.find("serving http://127.0.0.1:") == std::string::npos || said.back() != '\n') {
    if (::read(pipefd[0], &c, 1) != 1) break;
    said += c;
  }
  const std::size_t at = said.find("127.0.0.1:");
  ASSERT_NE(at, std::string::npos) << said;
  const int port = std::stoi(said.substr(at + 10));
  const auto get = [&](const std::string& path) {
    const int s = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    std::string reply;
    if (::connect(s, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0) {
      const std::string req = "GET " + path + " HTTP/1.0\r\nHost: 127.0.0.1\r\n\r\n";
      (void)::send(s, req.data(), req.size(), 0);
      char buf[65536];
      ssize_t k;
      while ((k = ::recv(s, buf, sizeof buf, 0)) > 0) reply.append(buf, static_cast<std::size_t>(k));
    }
    ::close(s);
    return reply;
  };
  const std::string page = get("/");
  const std::string missing = get("/etc/passwd");
  ::kill(pid, SIGTERM);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ::close(pipefd[0]);
  posix_spawn_file_actions_destroy(&fa);
  EXPECT_EQ(page.rfind("HTTP/1.0 200 OK\r\n", 0), 0u) << page.substr(0, 200);
  EXPECT_NE(page.find("id=\"rameno-motion\""), std::string::npos);
  EXPECT_EQ(page.size() - page.find("\r\n\r\n") - 4, fs::file_size(out / "view.html"));
  EXPECT_EQ(missing.rfind("HTTP/1.0 404", 0), 0u) << missing.substr(0, 100);
}

TEST_F(Export, ViewerPageShowsTheSolveInHeadlessChromium) {
  if (const auto why = browser_skip_reason(); !why.empty()) GTEST_SKIP() << why;
  if (sh(kCli + " view " + out.string() + " >/dev/null 2>&1").code != 0) GTEST_SKIP() << "the viewer template is not built";
  const fs::path shot = artefacts() / "viewer-frame-40.png";
  bool skipped = false;
  const auto j = script("shoot-view.mjs", "--page " + (out / "view.html").string() + " --frame 40 --out " + shot.string(), &skipped);
  if (skipped) GTEST_SKIP() << j.dump();
  ASSERT_FALSE(j.contains("failed")) << j.dump();
  // The page reports the frame it was sent to: the 41st solved frame, number 41 in a 1-based trial.
  EXPECT_EQ(j["index"], 40);
  EXPECT_EQ(j["reported"], j["expected"]);
  EXPECT_EQ(j["expected"], 41);
  // The 3-D canvas is not blank: a good share of it is drawn, in many colours, and frame 40 (arm
  // raised) looks different from frame 0 (arm down).
  const auto& c = j["canvas"];
  EXPECT_GT(c["nonBackground"].get<double>(), 0.01 * c["pixels"].get<double>()) << c.dump();
  EXPECT_GT(c["distinct"].get<int>(), 50) << c.dump();
  EXPECT_GT(c["differing"].get<int>(), 200) << c.dump();
  EXPECT_EQ(j["plots"], 3);
  EXPECT_TRUE(j["errors"].empty()) << j["errors"].dump();
  EXPECT_TRUE(fs::exists(shot));
}

// Interpolates the OrientationInterpolator `def` of an X3D file at fraction u, as a browser must.
Eigen::Quaterniond interpolate(const fs::path& x3d, const std::string& def, double u) {
  pugi::xml_document doc;
  EXPECT_TRUE(doc.load_file(x3d.c_str()));
  const auto n = doc.child("X3D").child("Scene").find_child_by_attribute("OrientationInterpolator", "DEF", def.c_str());
  EXPECT_TRUE(n) << def;
  const auto nums = [](std::string s) {
    std::replace(s.begin(), s.end(), ',', ' ');
    std::istringstream in(s);
    std::vector<double> v;
    for (double x; in >> x;) v.push_back(x);
    return v;
  };
  const auto k = nums(n.attribute("key").value()), kv = nums(n.attribute("keyValue").value());
  std::size_t i = 0;
  while (i + 2 < k.size() && k[i + 1] < u) ++i;
  const auto q = [&](std::size_t m) {
    return rameno::math::quat_from_axis_angle(Eigen::Vector3d(kv[4 * m], kv[4 * m + 1], kv[4 * m + 2]), kv[4 * m + 3]);
  };
  return rameno::math::slerp(q(i), q(i + 1), std::clamp((u - k[i]) / (k[i + 1] - k[i]), 0.0, 1.0));
}

Eigen::Quaterniond rotation_of(const nlohmann::json& r) {
  return rameno::math::quat_from_axis_angle(Eigen::Vector3d(r[0], r[1], r[2]), r[3].get<double>());
}

TEST_F(Export, X3dPlaysInTheXiteBrowser) {
  if (const auto why = browser_skip_reason(); !why.empty()) GTEST_SKIP() << why;
  bool skipped = false;
  const fs::path prefix = artefacts() / "x_ite-motion-x3d";
  const auto j = script("shoot-x3d.mjs", "--x3d " + (out / "motion.x3d").string() + " --at 0.1,0.5 --out " + prefix.string(), &skipped);
  if (skipped) GTEST_SKIP() << j.dump();
  ASSERT_FALSE(j.contains("failed")) << j.dump();
  // Valid for X_ITE: every node type and field known, every ROUTE made.
  EXPECT_TRUE(j["unknown"].empty()) << j["unknown"].dump();
  const std::string text = slurp(out / "motion.x3d");
  std::size_t routes = 0;
  for (std::size_t p = 0; (p = text.find("<ROUTE ", p)) != std::string::npos; ++p) ++routes;
  EXPECT_EQ(j["routes"], routes);
  for (const auto& m : j["messages"]) EXPECT_EQ(m.get<std::string>().find("error"), std::string::npos) << m;
  // Two different moments, two different pictures.
  EXPECT_GT(j["stats"]["differing"].get<int>(), 200) << j["stats"].dump();
  EXPECT_GT(j["stats"]["nonBackground"].get<double>(), 0.005 * j["stats"]["pixels"].get<double>());
  // X_ITE's r_shoulder rotation at each moment is the file's keys interpolated, and the arm moved.
  const auto& s = j["samples"];
  ASSERT_EQ(s.size(), 2u);
  for (const auto& sample : s) {
    const Eigen::Quaterniond want = interpolate(out / "motion.x3d", "rameno_turn_r_shoulder", sample["fraction"]);
    EXPECT_LT(rameno::math::angle_between(rotation_of(sample["rotation"]), want), 1e-4) << sample.dump();
  }
  EXPECT_GT(rameno::math::angle_between(rotation_of(s[0]["rotation"]), rotation_of(s[1]["rotation"])), 0.5);
}

TEST_F(Export, HanimMotionAndVrmlPlayInTheXiteBrowser) {
  if (const auto why = browser_skip_reason(); !why.empty()) GTEST_SKIP() << why;
  const fs::path trial = dir / "abd.tsv";
  const ShellRun r = sh(kCli + " solve " + trial.string() + " --start previous --tolerance 0.002 --format x3d --x3d-motion hanim -o " +
                   (dir / "hanim").string() + " 2>&1");
  ASSERT_EQ(r.code, 0) << r.out;
  bool skipped = false;
  const auto j = script("shoot-x3d.mjs", "--x3d " + (dir / "hanim" / "motion.x3d").string() + " --hanim --at 5,30 --out " +
                                             (artefacts() / "x_ite-hanim-motion").string(),
                        &skipped);
  if (skipped) GTEST_SKIP() << j.dump();
  ASSERT_FALSE(j.contains("failed")) << j.dump();
  EXPECT_TRUE(j["unknown"].empty()) << j["unknown"].dump();
  EXPECT_GT(j["stats"]["differing"].get<int>(), 200) << j["stats"].dump();
  // Frame 30 of the HAnimMotion: r_shoulder from its Z, X, Y channels (degrees), R = Rz Rx Ry.
  pugi::xml_document doc;
  ASSERT_TRUE(doc.load_file((dir / "hanim" / "motion.x3d").c_str()));
  const auto motion = doc.find_node([](pugi::xml_node n) { return std::string(n.name()) == "HAnimMotion"; });
  std::istringstream jn(motion.attribute("joints").value());
  std::vector<std::string> joints{std::istream_iterator<std::string>(jn), {}};
  std::string vs = motion.attribute("values").value();
  std::istringstream vin(vs);
  std::vector<double> v{std::istream_iterator<double>(vin), {}};
  const std::size_t per = 6 + 3 * (joints.size() - 1);
  const std::size_t col = 6 + 3 * static_cast<std::size_t>(std::find(joints.begin(), joints.end(), "r_shoulder") - joints.begin() - 1);
  const double d = std::numbers::pi / 180.0;
  const double* row = v.data() + 30 * per + col;
  const Eigen::Quaterniond want = Eigen::AngleAxisd(row[0] * d, Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(row[1] * d, Eigen::Vector3d::UnitX()) *
                                  Eigen::AngleAxisd(row[2] * d, Eigen::Vector3d::UnitY());
  EXPECT_LT(rameno::math::angle_between(rotation_of(j["samples"][1]["rotation"]), want), 1e-4) << j["samples"].dump();
  // The root follows its position channels (the root joint's translation field).
  const double* root = v.data() + 30 * per;
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(j["samples"][1]["root"][static_cast<std::size_t>(k)].get<double>(), root[k], 1e-5);

  // The VRML97 file, H-Anim 1.1 PROTOs and all, in the same browser.
  const auto w = script("shoot-x3d.mjs", "--x3d " + (out / "motion.wrl").string() + " --at 0.1,0.5 --out " +
                                             (artefacts() / "x_ite-motion-wrl").string(),
                        &skipped);
  ASSERT_FALSE(w.contains("failed")) << w.dump();
  std::size_t routes = 0;
  const std::string wrl = slurp(out / "motion.wrl");
  for (std::size_t p = 0; (p = wrl.find("\nROUTE ", p)) != std::string::npos; ++p) ++routes;
  EXPECT_EQ(w["routes"], routes);
  EXPECT_GT(w["stats"]["differing"].get<int>(), 200) << w["stats"].dump();
}

TEST_F(Export, BlenderImportsTheBvh) {
  if (sh("command -v blender >/dev/null 2>&1").code != 0) GTEST_SKIP() << "Blender is not installed (optional, docs/EXPORT.md)";
  const fs::path bvh = out / "motion.bvh";
  // Debian's Blender 3.4 runs on Python 3.11, where its BVH importer's open(…, 'rU') fails (the
  // 'U' mode was removed in 3.11): the script drops the 'U' before importing.
  const std::string py =
      "import builtins\n"
      "_open = builtins.open\n"
      "builtins.open = lambda f, mode='r', *a, **k: _open(f, mode.replace('U', ''), *a, **k)\n"
      "import bpy\n"
      "bpy.ops.wm.read_factory_settings(use_empty=True)\n"
      "bpy.ops.import_anim.bvh(filepath=r'" + bvh.string() + "')\n"
      "arm = [o for o in bpy.data.objects if o.type == 'ARMATURE'][0]\n"
      "r = arm.animation_data.action.frame_range\n"
      "print('RAMENO-BLENDER', len(arm.data.bones), int(round(r[1] - r[0])) + 1)\n";
  std::ofstream(dir / "import.py") << py;
  const ShellRun r = sh("blender --background --factory-startup --python " + (dir / "import.py").string() + " 2>&1");
  const std::size_t at = r.out.find("RAMENO-BLENDER ");
  ASSERT_NE(at, std::string::npos) << r.out;
  std::istringstream in(r.out.substr(at + 15));
  int bones = 0, frames = 0;
  in >> bones >> frames;
  const rameno::model::Skeleton s = rameno::io::read_hanim(kModel).value();
  EXPECT_EQ(bones, static_cast<int>(s.joint_count()));
  EXPECT_EQ(frames, 60);
}

}  // namespace
