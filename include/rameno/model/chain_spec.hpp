#pragma once
/// \file
/// A kinematic chain described by names (chain files, docs/CHAINS.md; the experiment protocol):
/// the joints it moves and the markers whose Sites are its end effectors. ik::make_plan turns it
/// into a Chain of a given skeleton and DOF model.

#include <string>
#include <vector>

namespace rameno::model {

struct ChainSpec {
  std::string name;
  std::vector<std::string> joints;     ///< joint names, any order
  std::vector<std::string> effectors;  ///< marker names or short names
};

}  // namespace rameno::model
