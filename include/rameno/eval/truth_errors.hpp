#pragma once
/// \file
/// Errors of a solved trial against its known truth (synthetic trials, sim/simulate.hpp; SPEC
/// §14). What the markers determine — the humerus relative to the thorax — is compared with what
/// they do not: how the motion splits between SC, AC and GH and where the scapula is (TS, AI), the
/// research question of the thesis (§9.3). The solving model may differ from the subject (a
/// mismatched model): joint rotations are compared as rotations (parent frames, model axes at rest),
/// humerothoracic and girdle orientations in each model's own ISB frames, positions in the world.
///
/// Units: radians and metres. Each RMS is over the compared frames (the solved frames the truth
/// has).

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "rameno/anatomy/dof_model.hpp"
#include "rameno/ik/trial_solver.hpp"
#include "rameno/sim/ground_truth.hpp"
#include "rameno/mocap/marker_trial.hpp"
#include "rameno/model/skeleton.hpp"

namespace rameno::eval {

/// RMS and maximum of an error over frames.
struct ErrorStats {
  double rms = 0.0;
  double max = 0.0;
  std::size_t count = 0;
};

struct DofError {
  std::string label;   ///< "r_shoulder.x", as in angles.csv
  ErrorStats error;    ///< solved angle minus the true one, radians, as the solving DOF model reads it
};

struct TruthErrors {
  std::size_t frames = 0;                 ///< frames compared
  /// Geodesic angle between the solved and the true ISB humerothoracic rotation; nullopt when the
  /// solving model lacks the ISB landmarks (anatomy/isb_frames.hpp).
  std::optional<ErrorStats> humerothoracic;
  std::optional<ErrorStats> scapula_orientation;   ///< ISB scapula relative to the thorax
  std::optional<ErrorStats> clavicle_orientation;  ///< ISB clavicle relative to the thorax
  /// Geodesic angle of each joint rotation error, sim::kTruthJoints order (SC, AC, GH); nullopt
  /// for a joint the solving model lacks.
  std::array<std::optional<ErrorStats>, 3> joints;
  /// Distances of the solved Sites r_trigonum_spinae and r_angulus_inferior and of the GH centre
  /// from their true positions (metres); nullopt when the model lacks them.
  std::optional<ErrorStats> ts, ai, gh_centre;
  /// Placement of the humanoid: distance of the root joint's centre from where the true placement
  /// puts it, and the angle between the two rotations.
  ErrorStats root_position, root_rotation;
  /// The SC, AC and GH DOFs of the solving model with three DOFs per joint: the true joint rotation
  /// decomposed in that model's terms, nearest to the solved angles.
  std::vector<DofError> dofs;
};

/// Compares `solution` (solved with skeleton `s` and DOF model `dm` on `trial`) with `truth`. Frames
/// are matched by frame number; the truth's positions are taken to the trial's model space through
/// both lab-axes mappings, so a trial read with other --axes still compares.
[[nodiscard]] TruthErrors compare_with_truth(const model::Skeleton& s, const anatomy::DofModel& dm,
                                             const mocap::MarkerTrial& trial, const ik::TrialSolution& solution,
                                             const sim::GroundTruth& truth);

}  // namespace rameno::eval
