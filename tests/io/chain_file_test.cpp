#include "rameno/io/chain_file.hpp"

#include <gtest/gtest.h>

#include <string>

namespace rameno::io {
namespace {

TEST(ChainFile, ReadsTheBundledChains) {
  const auto r = read_chain_file(std::string(RAMENO_DATA_DIR) + "/chains/sc-ac-gh.json");
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  ASSERT_EQ(r->chains.size(), 4u);
  EXPECT_EQ(r->chains[1].name, "shoulder");
  EXPECT_EQ(r->chains[1].joints, (std::vector<std::string>{"r_sternoclavicular", "r_acromioclavicular", "r_shoulder"}));
}

TEST(ChainFile, WrongTypesAreErrorsNotExceptions) {
  // Found by the fuzz target (tests/fuzz/corpus/chain_file/crash_name_not_string.json): a name
  // that is a number made nlohmann::json throw out of the reader.
  const auto r = parse_chain_file(R"({ "chains": [ { "name": 5, "joints": ["a"], "effectors": ["b"] } ] })", "c.json");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().file, "c.json");
  EXPECT_NE(r.error().message.find("chain 1: \"name\" must be a string"), std::string::npos) << r.error().to_string();
  const auto unnamed = parse_chain_file(R"({ "chains": [ { "joints": ["a"], "effectors": ["b"] } ] })", "c.json");
  ASSERT_TRUE(unnamed.ok()) << unnamed.error().to_string();
  EXPECT_EQ(unnamed->chains[0].name, "chain1");
}

TEST(ChainFile, NumbersBeyondDoubleAndDeepNestingAreErrors) {
  // Found by the fuzz target (crash_number_overflow.json): nlohmann's out_of_range escaped.
  const auto big = parse_chain_file(R"({ "primary_bases": [1.5e99999] })", "c.json");
  ASSERT_FALSE(big.ok());
  EXPECT_NE(big.error().message.find("number overflow"), std::string::npos) << big.error().to_string();
  const auto deep = parse_chain_file(std::string(100000, '[') + std::string(100000, ']'), "deep.json");
  ASSERT_FALSE(deep.ok());
  EXPECT_EQ(deep.error().line, 1u);
  EXPECT_EQ(deep.error().column, 17u) << deep.error().to_string();
  EXPECT_NE(deep.error().message.find("deeper than 16"), std::string::npos) << deep.error().to_string();
}

}  // namespace
}  // namespace rameno::io
