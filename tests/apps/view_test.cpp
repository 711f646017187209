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
#include <map>
#include <set>
#include <sstream>
#include <fmt/format.h>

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

TEST_F(Export, MotNamesMoblArmsNamesTheShoulderCoordinates) {
  const fs::path trial = dir / "abd.tsv", o = dir / "mobl";
  const ShellRun r = sh(kCli + " solve " + trial.string() + " --format csv,mot --mot-names mobl-arms -o " + o.string() + " 2>&1");
  ASSERT_EQ(r.code, 0) << r.out;
  std::istringstream in(slurp(o / "motion.mot"));
  std::string line;
  while (std::getline(in, line) && line != "endheader") {}
  std::getline(in, line);
  EXPECT_EQ(line.rfind("time\troot_tx\troot_ty\troot_tz\troot_rz\troot_rx\troot_ry\telv_angle\tshoulder_elv\tshoulder_rot\t", 0), 0u)
      << line;
  EXPECT_NE(line.find("\telbow_flexion"), std::string::npos) << line;
  // angles-isb.csv's humerothoracic elevation, frame 30, is shoulder_elv's.
  std::vector<std::string> head, row;
  {
    std::istringstream h(line);
    for (std::string c; std::getline(h, c, '\t');) head.push_back(c);
  }
  for (int f = 0; f <= 30; ++f) std::getline(in, line);
  std::istringstream rs(line);
  for (std::string c; std::getline(rs, c, '\t');) row.push_back(c);
  std::istringstream isb(slurp(o / "angles-isb.csv"));
  std::string ih, ir;
  std::getline(isb, ih);
  for (int f = 0; f <= 30; ++f) std::getline(isb, ir);
  const auto cells = [](const std::string& l) {
    std::vector<std::string> v;
    std::istringstream ls(l);
    for (std::string c; std::getline(ls, c, ',');) v.push_back(c);
    return v;
  };
  const auto ihc = cells(ih), irc = cells(ir);
  const auto at = [](const std::vector<std::string>& names, const std::string& n) {
    return static_cast<std::size_t>(std::find(names.begin(), names.end(), n) - names.begin());
  };
  ASSERT_LT(at(ihc, "ht.elevation"), irc.size());
  ASSERT_LT(at(head, "shoulder_elv"), row.size());
  EXPECT_NEAR(std::stod(row[at(head, "shoulder_elv")]), std::stod(irc[at(ihc, "ht.elevation")]), 1e-4);
  // An unknown name, and the humerothoracic coordinates beside smoothed DOFs, are refused before solving.
  const ShellRun bad = sh(kCli + " solve " + trial.string() + " --format mot --mot-names opensim -o " + (dir / "bad").string() + " 2>&1");
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find("--mot-names must be rameno or mobl-arms"), std::string::npos) << bad.out;
  const ShellRun sm = sh(kCli + " solve " + trial.string() + " --format mot --mot-names mobl-arms --smooth -o " +
                         (dir / "bad").string() + " 2>&1");
  EXPECT_EQ(sm.code, 2) << sm.out;
  EXPECT_NE(sm.out.find("cannot be used with --smooth"), std::string::npos) << sm.out;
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
  EXPECT_EQ(j["plots"], 4);  // angles, marker error, per-marker residuals, iterations
  EXPECT_TRUE(j["errors"].empty()) << j["errors"].dump();
  EXPECT_TRUE(fs::exists(shot));
}

// A lab's solve, two of them, for the viewer's lab features (docs/VIEWER.md): the ABD-like trial
// with an extra marker on the model Site r_radial_styloid that the marker set does not track, a
// 5-frame gap in r_elbow_lat (gap-filled by the default cleaning), every root marker missing for
// 12 frames (longer than the cleaning fills: those frames cannot be placed and fail), and
// r_wrist_uln held out (--exclude-markers). A: the default solve, jumps flagged above 100 deg/s;
// B: the thesis's protocol. The
// page of A compared with B is loaded once in headless Chromium.
class View : public Export {
 protected:
  static inline fs::path a, b, lab_trial;
  static inline nlohmann::json page, motion_a, motion_b;
  static inline bool skipped = false;
  static inline std::string skip_reason;
  static void SetUpTestSuite() {
    dir = fs::temp_directory_path() / ("rameno-view-lab-test-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    using namespace rameno;
    const model::Skeleton s = io::read_hanim(kModel).value();
    const anatomy::DofModel dm = anatomy::default_dof_model(s);
    std::vector<std::string> sites = clitest::kThesisRightArm;
    sites.push_back("r_radial_styloid");
    auto t = clitest::fk_trial(s, dm, sites, 60, 50,
                               [&](double u, std::vector<double>& q, Eigen::Vector3d& root, Eigen::Quaterniond& turn) {
                                 clitest::dof_angle(s, dm, q, "r_shoulder", "z") = -1.5 * std::sin(std::numbers::pi * u);
                                 clitest::dof_angle(s, dm, q, "r_elbow", "z") = 0.8 * u;
                                 root = Eigen::Vector3d(0.3 * u, 0.0, 0.5 - u);
                                 turn = Eigen::AngleAxisd(0.6 * u, Eigen::Vector3d::UnitY());
                               });
    const auto col = [&](const char* name) { return *t.find_marker(name); };
    for (std::size_t f = 20; f < 25; ++f) t.at(f, col("r_elbow_lat")) = mocap::MarkerTrial::gap();
    for (std::size_t f = 40; f < 52; ++f)
      for (const char* m : {"r_pelvis", "l_pelvis", "sacrum_cra", "vt1"}) t.at(f, col(m)) = mocap::MarkerTrial::gap();
    lab_trial = dir / "lab.tsv";
    ASSERT_TRUE(io::write_qualisys_tsv(lab_trial.string(), t).ok());
    a = dir / "lab-a";
    b = dir / "lab-b";
    const ShellRun ra = sh(kCli + " solve " + lab_trial.string() + " --exclude-markers r_wrist_uln --max-angular-velocity 100 --format csv,json -o " +
                           a.string() + " 2>&1");
    ASSERT_EQ(ra.code, 0) << ra.out;
    const ShellRun rb = sh(kCli + " solve " + lab_trial.string() + " --protocol thesis --format csv,json -o " + b.string() + " 2>&1");
    ASSERT_EQ(rb.code, 0) << rb.out;
    motion_a = nlohmann::json::parse(slurp(a / "motion.json"));
    motion_b = nlohmann::json::parse(slurp(b / "motion.json"));
    if (skip_reason = browser_skip_reason(); !skip_reason.empty()) return;
    const ShellRun v = sh(kCli + " view " + a.string() + " --compare " + b.string() + " 2>&1");
    if (v.code != 0 && v.out.find("was not built") != std::string::npos) {
      skip_reason = v.out;
      return;
    }
    ASSERT_EQ(v.code, 0) << v.out;
    // The screenshots are kept for people to look at: <build>/viewer-shots/lab-*.png.
    const fs::path shots = fs::current_path() / "viewer-shots";
    page = script("shoot-view.mjs", "--page " + (a / "view.html").string() + " --frame 30 --out " +
                                        (artefacts() / "viewer-lab-frame-30.png").string() + " --shots " + shots.string() +
                                        " --prefix lab",
                  &skipped);
    if (skipped) skip_reason = page.dump();
  }

  void SetUp() override {
    if (!skip_reason.empty()) GTEST_SKIP() << skip_reason;
    ASSERT_FALSE(page.contains("failed")) << page.dump();
    ASSERT_TRUE(page["errors"].empty()) << page["errors"].dump();
  }

  // A CSV file as rows of cells by column name.
  static std::vector<std::map<std::string, std::string>> read_csv(const fs::path& p) {
    std::istringstream in(slurp(p));
    std::string line;
    std::vector<std::string> head;
    std::vector<std::map<std::string, std::string>> rows;
    const auto cells = [](const std::string& l) {
      std::vector<std::string> out;
      std::string cell;
      std::istringstream ls(l);
      while (std::getline(ls, cell, ',')) out.push_back(cell);
      if (!l.empty() && l.back() == ',') out.emplace_back();
      return out;
    };
    if (std::getline(in, line)) head = cells(line);
    while (std::getline(in, line)) {
      const auto c = cells(line);
      std::map<std::string, std::string> row;
      for (std::size_t i = 0; i < head.size() && i < c.size(); ++i) row[head[i]] = c[i];
      rows.push_back(row);
    }
    return rows;
  }
  static std::string two(double v) { return fmt::format("{:.2f}", v); }
  // The index of a plot in a state, and of a series in it.
  static const nlohmann::json& plot(const nlohmann::json& state, const std::string& id) {
    for (const auto& p : state["plots"])
      if (p["id"] == id) return p;
    static const nlohmann::json none;
    ADD_FAILURE() << "no plot " << id << " in " << state.dump();
    return none;
  }
  static std::size_t series_index(const nlohmann::json& p, const std::string& name) {
    const auto& names = p["names"];
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return i;
    ADD_FAILURE() << "no series " << name << " in " << p.dump();
    return 0;
  }
};

TEST_F(View, ReadoutAndPlotsShowTheSameFrameAtLoadAndAlways) {
  // At load (nothing touched), at frame 30, and after the mouse hovered the error plot elsewhere and
  // left: every plot's legend is on the read-out's frame, and its values are that frame's.
  for (const char* when : {"atLoad", "atFrame", "afterHover"}) {
    const auto& st = page[when];
    const int f = st["frame"];
    EXPECT_EQ(f, std::string(when) == "atLoad" ? 0 : 30) << when;
    EXPECT_EQ(st["readout"], motion_a["frames"][static_cast<std::size_t>(f)]) << when;
    ASSERT_EQ(st["plots"].size(), 4u) << when;
    for (const auto& p : st["plots"]) {
      EXPECT_EQ(p["legendIdx"], f) << when << " " << p["id"];
      EXPECT_EQ(p["cursorIdx"], f) << when << " " << p["id"];
    }
    const auto& err = plot(st, "plot-error");
    const auto& rms = motion_a["errors"]["rms_mm"][static_cast<std::size_t>(f)];
    EXPECT_EQ(err["legendValues"][series_index(err, "A RMS")], rms.is_null() ? "–" : two(rms.get<double>())) << when;
    const auto& it = plot(st, "plot-iterations");
    EXPECT_EQ(it["legendValues"][series_index(it, "A iterations")], two(motion_a["iterations"][static_cast<std::size_t>(f)].get<double>()))
        << when;
  }
}

TEST_F(View, SummaryHeaderNamesTheSolveAsSummaryJsonDoes) {
  ASSERT_EQ(page["summary"].size(), 2u);  // A and the compared B
  for (const auto& [k, dirp] : {std::pair<std::size_t, fs::path>{0, a}, {1, b}}) {
    const auto sj = nlohmann::json::parse(slurp(dirp / "summary.json"));
    const auto& h = page["summary"][k];
    EXPECT_EQ(h["trial"], "lab");
    const std::string solver = h["solver"];
    EXPECT_EQ(solver.rfind(k == 0 ? "lm (recommended" : "ccd (thesis", 0), 0u) << solver;
    EXPECT_NE(h["model"].get<std::string>().find("rameno-humanoid"), std::string::npos) << h.dump();
    EXPECT_NE(h["marker set"].get<std::string>().find("thesis.json"), std::string::npos) << h.dump();
    const std::size_t frames = 60;
    const auto& conv = sj["convergence"];
    EXPECT_EQ(h["converged"], fmt::format("{} of {}", conv["converged"].get<std::size_t>(), frames)) << sj["convergence"].dump();
    EXPECT_EQ(h["failed frames"], std::to_string(conv["failed"].get<std::size_t>()));
    EXPECT_EQ(h["marker RMS"].get<std::string>().rfind(fmt::format("{:.1f} mm", conv["marker_rms_m"].get<double>() * 1000.0), 0), 0u)
        << h.dump() << conv.dump();
  }
  // The failed frames are the 12 without any root marker (at least those).
  EXPECT_GE(std::stoi(page["summary"][0]["failed frames"].get<std::string>()), 12);
}

TEST_F(View, TimelineMarksTheFramesAnglesCsvFlags) {
  // The marks, expanded to frames, are exactly the frames angles.csv's quality column flags.
  const auto rows = read_csv(a / "angles.csv");
  ASSERT_EQ(rows.size(), 60u);
  std::set<int> failed, filled;
  for (std::size_t f = 0; f < rows.size(); ++f) {
    const std::string q = rows[f].at("quality");
    if (q.find("not_converged") != std::string::npos) failed.insert(static_cast<int>(f));
    if (q.find("filled") != std::string::npos) filled.insert(static_cast<int>(f));
  }
  const auto expand = [](const nlohmann::json& runs) {
    std::set<int> frames;
    for (const auto& r : runs)
      for (int f = r[0]; f <= r[1].get<int>(); ++f) frames.insert(f);
    return frames;
  };
  const auto& marks = page["atLoad"]["marks"];
  EXPECT_EQ(expand(marks["failed"]), failed);
  EXPECT_EQ(expand(marks["filled"]), filled);
  for (int f = 40; f < 52; ++f) EXPECT_TRUE(failed.count(f)) << f;
  // motion.json's flags are angles.csv's, jumps beyond A's --max-angular-velocity 100 included.
  std::size_t jumps = 0;
  for (std::size_t f = 0; f < rows.size(); ++f) {
    EXPECT_EQ(motion_a["quality"][f], rows[f].at("quality")) << f;
    jumps += rows[f].at("quality").find("jump") != std::string::npos;
  }
  EXPECT_GT(jumps, 0u);
  for (int f = 20; f < 25; ++f) EXPECT_TRUE(filled.count(f)) << f;
}

TEST_F(View, AngleListNamesTheIsbAnglesAndPlotsTheHumerothoracicAndScapulothoracicOnes) {
  const auto& list = page["angleList"];
  std::map<std::string, bool> selected;
  for (const auto& o : list) selected[o["text"]] = o["selected"];
  for (const char* name : {"humerothoracic plane of elevation (ht.plane_of_elevation)", "humerothoracic elevation (ht.elevation)",
                           "humerothoracic axial rotation (ht.axial_rotation)",
                           "scapulothoracic internal rotation (st.internal_rotation)",
                           "scapulothoracic upward rotation (st.upward_rotation)",
                           "scapulothoracic posterior tilt (st.posterior_tilt)"}) {
    ASSERT_TRUE(selected.count(name)) << name;
    EXPECT_TRUE(selected[name]) << name;
  }
  for (const char* name : {"glenohumeral elevation (gh.elevation)", "sternoclavicular retraction (sc.retraction)",
                           "acromioclavicular Y (1st of Y–X–Z) (ac.y)", "r_shoulder.z"}) {
    ASSERT_TRUE(selected.count(name)) << name;
    EXPECT_FALSE(selected[name]) << name;
  }
  // The plotted values at frame 30 are angles-isb.csv's (A) — and B's for B's dashed curves.
  for (const auto& [prefix, dirp] : {std::pair<std::string, fs::path>{"A ", a}, {"B ", b}}) {
    const auto isb = read_csv(dirp / "angles-isb.csv");
    const auto& p = plot(page["atFrame"], "plot-angles");
    for (const char* c : {"ht.elevation", "st.upward_rotation"}) {
      const std::string cell = isb.at(30).at(c);
      const std::string shown = p["legendValues"][series_index(p, prefix + c)];
      if (cell.empty())
        EXPECT_EQ(shown, "–") << prefix << c;
      else
        EXPECT_EQ(shown, two(std::stod(cell))) << prefix << c;
    }
  }
}

TEST_F(View, HeldOutAndUntrackedMarkersAreDrawnInTheirOwnColours) {
  const auto& st = page["atFrame"];
  ASSERT_EQ(st["heldOut"].size(), 1u);
  EXPECT_EQ(st["heldOut"][0]["name"], "r_wrist_uln");
  ASSERT_EQ(st["untracked"].size(), 1u);
  const auto& u = st["untracked"][0];
  EXPECT_EQ(u["name"], "r_radial_styloid");
  EXPECT_TRUE(u["visible"]);
  const std::set<int> colours{st["markerColour"].get<int>(), st["heldOut"][0]["colour"].get<int>(), u["colour"].get<int>()};
  EXPECT_EQ(colours.size(), 3u) << st.dump();
  // The untracked marker is drawn where it was measured, with a line from it to its model Site:
  // the trial was made by forward kinematics, so the solved Site is within a few mm of it.
  const auto& pos = motion_a["untracked"]["positions"];
  const auto site = motion_a["untracked"]["sites"][0].get<int>();
  EXPECT_EQ(motion_a["skeleton"]["sites"][static_cast<std::size_t>(site)]["name"], "r_radial_styloid");
  double line = 0.0;
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_NEAR(u["position"][k].get<double>(), pos[30 * 3 + k].get<double>(), 1e-6);
    EXPECT_NEAR(u["line"][k].get<double>(), pos[30 * 3 + k].get<double>(), 1e-6);
    line += std::pow(u["line"][k + 3].get<double>() - u["line"][k].get<double>(), 2);
  }
  EXPECT_LT(std::sqrt(line), 0.03);
  // The held-out marker is where it was measured too.
  const auto& mk = motion_a["markers"];
  const std::size_t nm = mk["names"].size();
  const auto k = static_cast<std::size_t>(std::find(mk["names"].begin(), mk["names"].end(), "r_wrist_uln") - mk["names"].begin());
  for (std::size_t c = 0; c < 3; ++c)
    EXPECT_NEAR(st["heldOut"][0]["position"][c].get<double>(), mk["positions"][(30 * nm + k) * 3 + c].get<double>(), 1e-6);
}

TEST_F(View, PlotsExportAsPngAndCsv) {
  const auto& png = page["downloads"]["png"];
  EXPECT_EQ(png["name"], "lab-plot-angles.png");
  EXPECT_EQ(png["head"], nlohmann::json::parse("[137,80,78,71,13,10,26,10]"));  // the PNG signature
  EXPECT_GT(png["bytes"].get<int>(), 2000);
  const auto& csv = page["downloads"]["csv"];
  EXPECT_EQ(csv["name"], "lab-plot-angles.csv");
  const fs::path saved = dir / "angles-plot.csv";
  std::ofstream(saved) << csv["text"].get<std::string>();
  const auto rows = read_csv(saved);
  const auto isb = read_csv(a / "angles-isb.csv");
  ASSERT_EQ(rows.size(), 60u);
  for (std::size_t f = 0; f < rows.size(); ++f) {
    EXPECT_EQ(rows[f].at("frame"), isb[f].at("frame"));
    const std::string want = isb[f].at("ht.elevation"), got = rows[f].at("A ht.elevation");
    if (want.empty())
      EXPECT_EQ(got, "") << f;
    else
      EXPECT_NEAR(std::stod(got), std::stod(want), 1e-4) << f;
  }
}

TEST_F(View, ComparedSolveIsOverlaidDashedAndGhosted) {
  const auto& st = page["atFrame"];
  ASSERT_TRUE(st["ghost"].is_object()) << st.dump();
  EXPECT_TRUE(st["ghost"]["visible"]);
  EXPECT_LT(st["ghost"]["opacity"].get<double>(), 0.5);
  EXPECT_EQ(st["ghost"]["frame"], 30);  // the same trial: frame numbers match one for one
  for (const char* id : {"plot-angles", "plot-error", "plot-iterations"}) {
    const auto& p = plot(st, id);
    std::size_t as = 0, bs = 0;
    for (const auto& n : p["names"]) {
      const std::string name = n;
      as += name.rfind("A ", 0) == 0;
      bs += name.rfind("B ", 0) == 0;
    }
    EXPECT_GT(as, 0u) << id;
    EXPECT_EQ(as, bs) << p.dump();
  }
  const auto& err = plot(st, "plot-error");
  const auto& rms_b = motion_b["errors"]["rms_mm"][30];
  EXPECT_EQ(err["legendValues"][series_index(err, "B RMS")], rms_b.is_null() ? "–" : two(rms_b.get<double>()));
  // A folder to compare with that holds no motion.json is refused, naming it.
  fs::create_directories(dir / "nojson");
  const ShellRun r = sh(kCli + " view " + a.string() + " --compare " + (dir / "nojson").string() + " 2>&1");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find((dir / "nojson").string() + " holds no motion.json"), std::string::npos) << r.out;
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
