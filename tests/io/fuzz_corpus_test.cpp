// The fuzz targets' seed corpora (tests/fuzz/corpus/NAME/) as regression tests of the normal build:
// every file goes to its reader, which must return (not throw, not crash; under make sanitize also
// not read out of bounds or leak), and a failure must say why. An input that once crashed a
// reader is added to its corpus (crash_*.*), so it stays fixed here as well as in make fuzz.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "rameno/io/bvh.hpp"
#include "rameno/io/c3d.hpp"
#include "rameno/io/chain_file.hpp"
#include "rameno/io/hanim.hpp"
#include "rameno/io/joint_description.hpp"
#include "rameno/io/marker_set.hpp"
#include "rameno/io/qualisys_tsv.hpp"
#include "rameno/io/result.hpp"
#include "rameno/io/trc.hpp"
#include "rameno/io/truth.hpp"

namespace rameno::io {
namespace {

namespace fs = std::filesystem;
const fs::path kCorpus = fs::path(RAMENO_TEST_DATA_DIR) / ".." / "fuzz" / "corpus";

/// What a corpus file gave: parsed, or the error's text (empty when the message was).
struct Outcome {
  bool ok = false;
  std::string message;
};

template <class T>
Outcome outcome(const Result<T>& r) {
  return r.ok() ? Outcome{true, {}} : Outcome{false, r.error().message};
}

using Reader = std::function<Outcome(const std::string& bytes, const std::string& name)>;

struct Corpus {
  std::string name;
  Reader read;
};

const std::vector<Corpus>& corpora() {
  static const std::vector<Corpus> list = {
      {"tsv", [](const std::string& b, const std::string& n) { return outcome(parse_qualisys_tsv(b, n)); }},
      {"trc", [](const std::string& b, const std::string& n) { return outcome(parse_trc(b, n)); }},
      {"c3d", [](const std::string& b, const std::string& n) { return outcome(parse_c3d(b, {}, n)); }},
      {"x3d", [](const std::string& b, const std::string& n) { return outcome(parse_hanim(b, n)); }},
      {"vrml", [](const std::string& b, const std::string& n) { return outcome(parse_hanim(b, n)); }},
      {"bvh",
       [](const std::string& b, const std::string& n) {
         const auto r = parse_bvh(b, n);
         // The conversions the fuzz target runs after a successful read: skeleton_from_bvh may
         // refuse duplicate names (std::invalid_argument, documented), nothing else may throw.
         if (r.ok()) {
           try {
             const auto skeleton = skeleton_from_bvh(*r, 0.01);
             (void)motion_from_bvh(*r, skeleton, 0.01);
           } catch (const std::invalid_argument&) {
           }
         }
         return outcome(r);
       }},
      {"joint_legacy",
       [](const std::string& b, const std::string& n) { return outcome(parse_joint_description_legacy(b, n)); }},
      {"joint_xml", [](const std::string& b, const std::string& n) { return outcome(parse_joint_description_xml(b, n)); }},
      {"marker_set", [](const std::string& b, const std::string& n) { return outcome(parse_marker_set(b, n)); }},
      {"chain_file", [](const std::string& b, const std::string& n) { return outcome(parse_chain_file(b, n)); }},
      {"truth", [](const std::string& b, const std::string& n) { return outcome(parse_truth_csv(b, n)); }},
  };
  return list;
}

std::vector<fs::path> files_of(const std::string& corpus) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(kCorpus / corpus))
    if (e.is_regular_file()) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

class FuzzCorpus : public ::testing::TestWithParam<Corpus> {};

TEST_P(FuzzCorpus, EveryFileIsReadOrRefusedWithAMessage) {
  const Corpus& c = GetParam();
  const auto files = files_of(c.name);
  ASSERT_GE(files.size(), 3u) << "corpus " << c.name << " has fewer than 3 files";
  std::size_t parsed = 0;
  for (const auto& f : files) {
    const auto bytes = read_file_bytes(f.string());
    ASSERT_TRUE(bytes.ok()) << bytes.error().to_string();
    Outcome o;
    EXPECT_NO_THROW(o = c.read(*bytes, f.filename().string())) << f;
    if (o.ok) {
      ++parsed;
    } else {
      EXPECT_FALSE(o.message.empty()) << f << ": refused without a message";
    }
  }
  // Each corpus holds real files the reader accepts, not only broken ones (a reader that refused
  // everything would pass the loop above).
  EXPECT_GE(parsed, 1u) << "no file of corpus " << c.name << " was read";
}

INSTANTIATE_TEST_SUITE_P(Readers, FuzzCorpus, ::testing::ValuesIn(corpora()),
                         [](const ::testing::TestParamInfo<Corpus>& i) { return i.param.name; });

// Every fuzz target has its corpus and every corpus its target: a reader added to tests/fuzz
// without a corpus (or the reverse) fails here.
TEST(FuzzCorpus, EveryTargetHasACorpusAndADictionaryWhereItHasKeywords) {
  const fs::path fuzz = kCorpus.parent_path();
  std::vector<std::string> targets, dirs;
  for (const auto& e : fs::directory_iterator(fuzz)) {
    const std::string n = e.path().filename().string();
    if (n.size() > 9 && n.ends_with("_fuzz.cpp")) targets.push_back(n.substr(0, n.size() - 9));
  }
  for (const auto& e : fs::directory_iterator(kCorpus))
    if (e.is_directory()) dirs.push_back(e.path().filename().string());
  std::sort(targets.begin(), targets.end());
  std::sort(dirs.begin(), dirs.end());
  EXPECT_EQ(targets, dirs);
  EXPECT_EQ(targets.size(), corpora().size());
  for (const auto& t : targets) EXPECT_TRUE(fs::exists(fuzz / "dict" / (t + ".dict"))) << t;
}

}  // namespace
}  // namespace rameno::io
