#pragma once
// What `rameno solve` and `rameno experiment` set up alike: the multi-effector mode, the joint
// model (--stiffness, --limits), the binding of a trial's markers to the model, and the ordering
// of a chain's end effectors (--order).
#include <string>
#include <vector>

#include "rameno/anatomy/joint_model.hpp"
#include "rameno/ik/ccd.hpp"
#include "rameno/ik/plan.hpp"
#include "rameno/io/marker_set.hpp"
#include "rameno/mocap/marker_trial.hpp"
#include "rameno/model/skeleton.hpp"

namespace rameno::cli {

/// --effectors: averaging, sequential, state, least-squares. UsageError otherwise.
ik::MultiEffector parse_mode(const std::string& s);

/// The joint model: the shoulder of the thesis (§8) or a joint description file; every other joint
/// gets the defaults of anatomy/defaults.hpp.
struct JointModelChoice {
  anatomy::BuiltJointModel built;
  std::string source;  ///< "builtin:none" or the file read
};

/// `stiffness`: none, model1, model2 or a joint description file; `limits`: auto, on, off.
/// Failure for a file that cannot be read or a model that does not fit the skeleton; UsageError
/// for a bad `limits`. Warnings go to stderr unless quiet.
JointModelChoice build_joints(const model::Skeleton& skel, const std::string& stiffness, const std::string& limits,
                              bool quiet);

/// The solver's marker bindings from a resolved marker set: tracked markers first, then the
/// `excluded` ones (reported, never used by the solver; their indices in `excluded_idx`).
/// UsageError for an excluded name that is not a marker of this trial and set.
struct BoundMarkers {
  std::vector<ik::MarkerBinding> bindings;
  std::vector<std::size_t> excluded_idx;
  std::size_t tracked = 0;
};
BoundMarkers bind_markers(const io::MarkerBinding& bound, const std::vector<std::string>& excluded);

/// Lists each chain's end effectors in the order of `keys` (those not named keep their places
/// after the named ones). UsageError for a key that is no chain's end effector.
void order_effectors(std::vector<ik::ChainSpec>& specs, const std::vector<std::string>& keys);

}  // namespace rameno::cli
