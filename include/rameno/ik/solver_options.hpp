#pragma once
/// \file
/// The settings every chain solver reads (CCD, ik/ccd.hpp; damped least squares and the Jacobian
/// transpose, ik/dls.hpp): when a chain counts as solved, how long to try, and which parts of the
/// DOF model constrain it. What is one solver's own lives in CcdOptions or DlsOptions, so that a
/// trial solved by either method is judged by the same tolerance and iteration cap (thesis §7.3,
/// §9: the experiment series compares solvers at the thesis's 2 cm and 1000 iterations).

namespace rameno::ik {

struct SolverOptions {
  double tolerance_m = 0.02;          ///< every active effector within this distance (thesis: 2 cm)
  int max_iterations = 1000;          ///< cap (thesis: 1000)
  bool limits = true;                 ///< apply the DofModel's limits
  /// CCD: scale each increment by the DofModel's stiffness; DLS: weight each column by it.
  bool stiffness = true;
  double position_weight = 1.0;       ///< w_p
  /// w_o (optical markers have no orientation: 0); orientation terms only when > 0 and a target has one.
  double orientation_weight = 0.0;
};

}  // namespace rameno::ik
