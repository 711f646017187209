#include "solver_options.hpp"

#include "command.hpp"
#include "rameno/anatomy/rhythm.hpp"
#include "rameno/math/angle.hpp"

namespace rameno::cli {

void add_solver_options(CLI::App& sub, SolverArgs& a) {
  sub.add_option("--solver", a.solver,
                 "IK method: ccd (Cyclic Coordinate Descent, thesis ch. 7), dls (damped least squares: small steps, "
                 "stiffness-weighted columns, limits as an active set), jt (Jacobian transpose), lm (every chain at once: "
                 "whole-body Levenberg-Marquardt to the least-squares optimum); docs/SOLVERS.md")
      ->capture_default_str();
  sub.add_option("--convergence", a.convergence,
                 "When a frame's solve stops, converged: optimality (at the least-squares optimum of the marker "
                 "errors: the gradient, the step or the relative decrease of the error vanished) or tolerance (the "
                 "thesis's test: every end effector within --tolerance, else on to --max-iterations). lm's joint "
                 "solve always stops on optimality; docs/SOLVERS.md")
      ->capture_default_str();
  sub.add_option("--rhythm", a.rhythm,
                 "Weight of the published shoulder rhythm where the markers leave the girdle underdetermined (0 = off). "
                 "lm: the rhythm term, W x 5 cm of marker error per radian away from the regression (default 1); dls: "
                 "the null-space task that moves the clavicle and scapula towards it (default 0.2); ccd, jt and "
                 "--protocol thesis: 0");
  sub.add_option("--rhythm-model", a.rhythm_model, "The regression of --rhythm: combined, de-groot-brand, ludewig, ludewig-planes")
      ->capture_default_str();
  sub.add_option("--max-step", a.max_step_deg, "dls, jt: largest change of one DOF per iteration, degrees")
      ->capture_default_str();
  sub.add_option("--damping", a.damping, "dls: largest damping near a singularity, metres")->capture_default_str();
  sub.add_option("--loss", a.loss,
                 "lm: loss of each marker's distance: none (least squares), huber or cauchy (an outlying marker "
                 "pulls less)")
      ->capture_default_str();
  sub.add_option("--loss-scale", a.loss_scale, "lm: distance where --loss departs from least squares, metres")
      ->capture_default_str();
  sub.add_option("--temporal-weight", a.temporal_weight,
                 "lm: pull toward the previous frame's angles, metres of marker error per radian (0 = off)")
      ->capture_default_str();
}

void apply_solver_options(const SolverArgs& a, ik::TrialSolveOptions& opt) {
  const auto kind = ik::parse_solver_kind(a.solver);
  if (!kind) throw UsageError("--solver must be ccd, dls, jt or lm, not \"" + a.solver + "\"");
  const auto convergence = ik::parse_convergence(a.convergence);
  if (!convergence) throw UsageError("--convergence must be optimality or tolerance, not \"" + a.convergence + "\"");
  if (!(a.rhythm >= 0.0)) throw UsageError("--rhythm must be a weight >= 0");
  if (a.rhythm > 0.0 && *kind != ik::SolverKind::dls && *kind != ik::SolverKind::lm)
    throw UsageError("--rhythm needs --solver dls or lm (the CCD and transpose steps have no place for it)");
  const auto loss = ik::parse_robust_loss(a.loss);
  if (!loss) throw UsageError("--loss must be none, huber or cauchy, not \"" + a.loss + "\"");
  if (!(a.loss_scale > 0.0)) throw UsageError("--loss-scale must be a positive distance in metres");
  if (!(a.temporal_weight >= 0.0)) throw UsageError("--temporal-weight must be >= 0 (metres per radian)");
  const auto model = anatomy::parse_rhythm_model(a.rhythm_model);
  if (!model) throw UsageError("--rhythm-model must be combined, de-groot-brand, ludewig or ludewig-planes, not \"" + a.rhythm_model + "\"");
  if (!(a.max_step_deg > 0.0)) throw UsageError("--max-step must be a positive angle in degrees");
  if (!(a.damping >= 0.0)) throw UsageError("--damping must be >= 0 (metres)");
  opt.solver = *kind;
  opt.common.convergence = *convergence;
  opt.dls.rhythm_weight = a.rhythm;
  opt.dls.max_step_rad = math::deg_to_rad(a.max_step_deg);
  opt.dls.damping_max = a.damping;
  opt.rhythm_model = *model;
  opt.lm.loss = *loss;
  opt.lm.loss_scale_m = a.loss_scale;
  opt.lm.temporal_weight = a.temporal_weight;
  if (*kind == ik::SolverKind::lm) {
    opt.lm.rhythm_weight = a.rhythm * ik::kRhythmMetresPerRadian;
    opt.dls.rhythm_weight = 0.0;  // the warm start's chains run without the null-space task
  }
}

}  // namespace rameno::cli
