#pragma once
/// \file
/// Chain files for `rameno solve --chains FILE` (docs/CHAINS.md): either explicit chains, solved in
/// the order given, or the primary bases from which the thesis's automatic planner (§7.3.5) starts.
///
///     { "chains": [ { "name": "shoulder",
///                     "joints": ["r_sternoclavicular", "r_acromioclavicular", "r_shoulder"],
///                     "effectors": ["EL", "EM", "D"] } ] }
///     { "primary_bases": ["r_sternoclavicular", "l_sternoclavicular"] }

#include <string>
#include <string_view>
#include <vector>

#include "rameno/model/chain_spec.hpp"
#include "rameno/io/result.hpp"

namespace rameno::io {

struct ChainFile {
  std::vector<model::ChainSpec> chains;        ///< explicit chains (empty = plan automatically)
  std::vector<std::string> primary_bases;   ///< joints the automatic planner starts from
};

Result<ChainFile> parse_chain_file(std::string_view json, const std::string& file);
Result<ChainFile> read_chain_file(const std::string& path);

}  // namespace rameno::io
