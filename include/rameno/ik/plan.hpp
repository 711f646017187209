#pragma once
/// \file
/// The hierarchy of kinematic chains (thesis §7.3.5, SPEC §11) and how markers drive it.
///
/// A plan is: the root placement (which markers place the humanoid, §7.3.2), then a sequence of
/// chains solved in order, each from the posture its ancestors reached. It is built automatically
/// from the skeleton and the measured markers by the thesis's depth-first search with two LIFO
/// stacks, from one or several primary bases, or given explicitly.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "rameno/anatomy/dof_model.hpp"
#include "rameno/ik/chain.hpp"
#include "rameno/mocap/binding.hpp"
#include "rameno/model/chain_spec.hpp"
#include "rameno/model/skeleton.hpp"

namespace rameno::ik {

/// A trial marker bound to a model Site: the one binding type of mocap/binding.hpp.
using mocap::BoundMarker;
using model::ChainSpec;

enum class PlacementMethod {
  rigid,          ///< least-squares rigid registration of every root marker (default)
  robust,         ///< the same, dropping a root marker that disagrees with the others (mocap::register_rigid_robust)
  thesis_pelvis,  ///< the thesis's pelvis triangle r_pelvis, l_pelvis, sacrum_cra (§7.3.2)
  none,           ///< keep the model where it stands (the root is placed by the caller)
};

struct RootPlacementPlan {
  PlacementMethod method = PlacementMethod::rigid;
  std::vector<std::size_t> bindings;  ///< indices into Plan::markers
};

struct Plan {
  std::vector<BoundMarker> markers;
  RootPlacementPlan placement;
  std::vector<Chain> chains;
  /// For each chain, for each of its effectors, the index into `markers` that gives its target.
  std::vector<std::vector<std::size_t>> effector_markers;
};

/// The thesis's algorithm (§7.3.5): depth-first from each primary base with a stack of potential
/// effector joints and a stack of their bases; a joint carrying a measured (non-root) marker closes
/// a chain of the joints from it up to, not including, the current base, and becomes the base of
/// the chains below it. Joints without DOFs are skipped. Primary bases default to the root.
/// A joint carrying only root markers is a base too, closing no chain: the placement fits those
/// markers' Sites where the rest pose has them, so the joints above it stay at rest. With the
/// thorax markers as root (the ISB and IRSST sets) the spine is then not bent to fit the clavicle:
/// on the IRSST box lift it was, and XIPH ended 109 mm RMS from its Site.
std::vector<ChainSpec> plan_chains(const model::Skeleton& s, const anatomy::DofModel& dm,
                                   const std::vector<BoundMarker>& markers,
                                   const std::vector<model::JointId>& primary_bases = {});

/// Turns chain specs into a Plan; effectors are looked up among the bindings by label or marker
/// name. Throws std::invalid_argument with a message naming what is unknown.
Plan make_plan(const model::Skeleton& s, const anatomy::DofModel& dm, std::vector<BoundMarker> markers,
               const std::vector<ChainSpec>& chains, PlacementMethod placement,
               const std::vector<std::string>& marker_names);

}  // namespace rameno::ik
