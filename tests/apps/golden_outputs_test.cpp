// Refactoring guard: the files `rameno solve`, `calibrate`, `experiment` and `convert` write on the
// bundled trials and the real ktk and IRSST data are byte-identical to those of the version the
// golden list was made with (tests/data/golden/outputs.txt names it). Each file is compared by a
// 64-bit FNV-1a hash after masking what legitimately varies between runs and machines: timings
// (solve_seconds, frames_per_second, wall_seconds, "Wall time") and the absolute paths of the data
// and scratch folders.
//
// A change that is meant to change outputs regenerates the list with
//   RAMENO_GOLDEN_UPDATE=1 build/bin/rameno_apps_tests --gtest_filter='GoldenOutputs.*'
// and says in its commit which outputs changed and why. RAMENO_GOLDEN_CLI=PATH runs another
// rameno binary (e.g. one built from the previous commit) through the same cases.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "cli_support.hpp"

namespace fs = std::filesystem;
using rameno::clitest::slurp;
using rameno::clitest::TempDir;

namespace {

struct Case {
  std::string id;
  std::vector<std::string> commands;  ///< rameno arguments; {D} data/, {T} tests/data/, {O} this case's folder
};

const std::string kK = "{T}/c3d/ktk-wheelchair-racing";
const std::string kP = kK + "/kinematics_racing_probing_";

std::vector<Case> cases() {
  return {
      {"demo",
       {"solve {D}/trials/synthetic/ABD.tsv --model {D}/trials/synthetic/ABD.subject.x3d --markers "
        "{D}/markersets/thesis.json --chains {D}/chains/sc-ac-gh.json --protocol thesis --solver dls --start previous --rhythm 0.2 "
        "--format all --reduce-rotation 0.5 --reduce-position 0.001 --quiet -o {O}"}},
      {"recommended",
       {"solve {D}/trials/synthetic/ABD.tsv --model {D}/trials/synthetic/ABD.subject.x3d --frames 1:1400:5 "
        "--format csv,mot,bvh --quiet -o {O}"}},
      {"ccd-defaults",
       {"solve {D}/trials/synthetic/FLX.tsv --model {D}/models/rameno-humanoid.x3d --markers {D}/markersets/thesis.json "
        "--protocol thesis --start previous --frames 1:1400:7 --quiet -o {O}"}},
      {"ccd-model1-rest",
       {"solve {D}/trials/synthetic/EX.tsv --model {D}/trials/synthetic/EX.subject.x3d --markers "
        "{D}/markersets/thesis.json --stiffness {D}/joints/shoulder-model1.xml --protocol thesis --frames 80:1200:10 --start rest "
        "--threads 2 --format csv,mot,bvh --quiet -o {O}"}},
      {"ccd-averaging-limits",
       {"solve {D}/trials/synthetic/ABD.tsv --model {D}/trials/synthetic/ABD.subject.x3d --markers "
        "{D}/markersets/thesis.json --chains {D}/chains/sc-ac-gh.json --effectors averaging --limits on "
        "--limit-stage before --protocol thesis --start previous --frames 80:1200:20 --quiet -o {O}"}},
      {"jt-cleaning-excluded",
       {"solve {D}/trials/synthetic/IN.tsv --model {D}/trials/synthetic/IN.subject.x3d --markers "
        "{D}/markersets/thesis.json --protocol thesis --start previous --solver jt --fill spline --max-gap 20 --lowpass 6 --exclude-markers D "
        "--format csv,mot,sites,json --smooth=8 --quiet -o {O}"}},
      {"ktk-calibrate-solve",
       {"calibrate " + kK + "/kinematics_racing_static.c3d --markers {D}/markersets/ktk-wheelchair.json --model "
        "{D}/models/rameno-humanoid.x3d --probing " + kP + "acromion_R.c3d:AcromionR --probing " + kP +
        "medial_epicondyle_R.c3d:MedialEpicondyleR --probing " + kP + "olecrane_R.c3d:OlecraneR --probing " + kP +
        "radial_styloid_R.c3d:RadialStyloidR --probing " + kP + "ulnar_styloid_R.c3d:UlnarStyloidR -o {O}/subject.x3d",
        "solve " + kK + "/kinematics_racing_propulsion.c3d --model {O}/subject.x3d --markers "
        "{D}/markersets/ktk-wheelchair.json --protocol thesis --start previous --solver dls --frames 1:700:3 --format csv,x3d --quiet -o {O}/dls"}},
      {"experiment-9.2",
       {"experiment {D}/trials/synthetic/ABD.tsv {D}/trials/synthetic/FLX.tsv --model subject --markers "
        "{D}/markersets/thesis.json --series 9.2 --threads 2 --quiet -o {O}"}},
      {"convert-irsst",
       {"convert {T}/c3d/pyomeca-irsst-boxlift/markers_analogs.c3d {O}/boxlift.trc",
        "convert {T}/c3d/pyomeca-irsst-boxlift/markers_analogs.c3d {O}/boxlift.tsv --fill linear"}},
  };
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  if (from.empty()) return s;
  for (std::size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size())) s.replace(p, from.size(), to);
  return s;
}

// What may differ between two runs of the same version: timings and where the folders are.
std::string masked(const std::string& text, const std::string& out_dir) {
  static const char* kVarying[] = {"\"solve_seconds\"", "\"frames_per_second\"", "\"wall_seconds\"", "Wall time:"};
  std::istringstream in(text);
  std::string line, out;
  while (std::getline(in, line)) {
    if (std::any_of(std::begin(kVarying), std::end(kVarying), [&](const char* k) { return line.find(k) != std::string::npos; }))
      continue;
    out += line + "\n";
  }
  out = replace_all(out, out_dir, "{O}");
  out = replace_all(out, RAMENO_TEST_DATA_DIR, "{T}");
  return replace_all(out, RAMENO_DATA_DIR, "{D}");
}

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

std::string hex(std::uint64_t v) {
  static const char* d = "0123456789abcdef";
  std::string s(16, '0');
  for (int i = 15; i >= 0; --i, v >>= 4) s[static_cast<std::size_t>(i)] = d[v & 15];
  return s;
}

fs::path golden_file() { return fs::path(RAMENO_TEST_DATA_DIR) / "golden" / "outputs.txt"; }

// "case/relative/path hash" for every file the cases write, sorted.
std::map<std::string, std::string> run_cases(const fs::path& scratch, std::string* failures) {
  const char* cli_env = std::getenv("RAMENO_GOLDEN_CLI");
  const std::string cli = cli_env && *cli_env ? cli_env : RAMENO_CLI;
  std::map<std::string, std::string> hashes;
  for (const Case& c : cases()) {
    const fs::path dir = scratch / c.id;
    fs::create_directories(dir);
    for (std::string args : c.commands) {
      args = replace_all(replace_all(replace_all(args, "{D}", RAMENO_DATA_DIR), "{T}", RAMENO_TEST_DATA_DIR), "{O}",
                         dir.string());
      const std::string log = (scratch / (c.id + ".log")).string();
      const int status = std::system((cli + " " + args + " >" + log + " 2>&1").c_str());
      if (status != 0) *failures += c.id + ": rameno " + args + " failed:\n" + slurp(log) + "\n";
    }
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
      if (!e.is_regular_file()) continue;
      const std::string rel = c.id + "/" + fs::relative(e.path(), dir).generic_string();
      hashes[rel] = hex(fnv1a(masked(slurp(e.path()), dir.string())));
    }
  }
  return hashes;
}

TEST(GoldenOutputs, EveryOutputFileIsByteIdenticalToTheGoldenList) {
  TempDir scratch("golden");
  std::string failures;
  const auto got = run_cases(scratch.path, &failures);
  ASSERT_TRUE(failures.empty()) << failures;
  ASSERT_GT(got.size(), 20u) << "the cases wrote too few files";

  if (const char* up = std::getenv("RAMENO_GOLDEN_UPDATE"); up && std::string(up) == "1") {
    std::string text =
        "# rameno golden outputs: case/file FNV-1a-64 of the masked contents (tests/apps/golden_outputs_test.cpp).\n";
    for (const auto& [k, v] : got) text += k + " " + v + "\n";
    fs::create_directories(golden_file().parent_path());
    std::ofstream(golden_file(), std::ios::binary) << text;
    GTEST_SKIP() << "wrote " << golden_file() << " (" << got.size() << " files)";
  }

  std::map<std::string, std::string> want;
  std::istringstream in(slurp(golden_file()));
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    const auto sp = line.rfind(' ');
    want[line.substr(0, sp)] = line.substr(sp + 1);
  }
  ASSERT_FALSE(want.empty()) << "cannot read " << golden_file();
  for (const auto& [file, hash] : want) {
    const auto it = got.find(file);
    if (it == got.end()) ADD_FAILURE() << file << " is no longer written";
    else EXPECT_EQ(it->second, hash) << file << " differs from the golden list";
  }
  for (const auto& [file, hash] : got)
    if (!want.count(file)) ADD_FAILURE() << file << " is written but not in the golden list";
}

}  // namespace
