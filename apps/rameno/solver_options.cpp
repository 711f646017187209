#include "solver_options.hpp"

#include "command.hpp"
#include "rameno/anatomy/rhythm.hpp"
#include "rameno/math/angle.hpp"

namespace rameno::cli {

void add_solver_options(CLI::App& sub, SolverArgs& a) {
  sub.add_option("--solver", a.solver,
                 "IK method: ccd (Cyclic Coordinate Descent, thesis ch. 7), dls (damped least squares: small steps, "
                 "stiffness-weighted columns, limits as an active set), jt (Jacobian transpose); docs/SOLVERS.md")
      ->capture_default_str();
  sub.add_option("--rhythm", a.rhythm,
                 "dls: weight of the shoulder-rhythm secondary task, which moves the clavicle and scapula in the null "
                 "space towards the published regression (0 = off; e.g. 0.5)")
      ->capture_default_str();
  sub.add_option("--rhythm-model", a.rhythm_model, "The regression of --rhythm: combined, de-groot-brand, ludewig")
      ->capture_default_str();
  sub.add_option("--max-step", a.max_step_deg, "dls, jt: largest change of one DOF per iteration, degrees")
      ->capture_default_str();
  sub.add_option("--damping", a.damping, "dls: largest damping near a singularity, metres")->capture_default_str();
}

void apply_solver_options(const SolverArgs& a, ik::TrialSolveOptions& opt) {
  const auto kind = ik::parse_solver_kind(a.solver);
  if (!kind) throw UsageError("--solver must be ccd, dls or jt, not \"" + a.solver + "\"");
  if (!(a.rhythm >= 0.0)) throw UsageError("--rhythm must be a weight >= 0");
  if (a.rhythm > 0.0 && *kind != ik::SolverKind::dls)
    throw UsageError("--rhythm needs --solver dls (the secondary task lives in the null space of the DLS step)");
  const auto model = anatomy::parse_rhythm_model(a.rhythm_model);
  if (!model) throw UsageError("--rhythm-model must be combined, de-groot-brand or ludewig, not \"" + a.rhythm_model + "\"");
  if (!(a.max_step_deg > 0.0)) throw UsageError("--max-step must be a positive angle in degrees");
  if (!(a.damping >= 0.0)) throw UsageError("--damping must be >= 0 (metres)");
  opt.solver = *kind;
  opt.dls.rhythm_weight = a.rhythm;
  opt.dls.max_step_rad = math::deg_to_rad(a.max_step_deg);
  opt.dls.damping_max = a.damping;
  opt.rhythm_model = *model;
}

}  // namespace rameno::cli
