#include "rameno/ik/whole_body.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include "rameno/core/names.hpp"
#include "rameno/anatomy/isb_frames.hpp"
#include "rameno/math/rotation.hpp"

namespace rameno::ik {

namespace {

constexpr std::uint8_t kWbFree = 0, kWbFixed = 1, kWbHeld = 2;
// The least damping the LM keeps, relative to the scaled normal matrix's largest diagonal entry.
constexpr double kMinRelativeDamping = 1e-12;

// ρ(r) and the IRLS weight ρ'(r)/r of the robust loss with scale k.
double wb_loss(RobustLoss l, double r, double k) {
  switch (l) {
    case RobustLoss::huber: return r <= k ? 0.5 * r * r : k * (r - 0.5 * k);
    case RobustLoss::cauchy: return 0.5 * k * k * std::log1p((r * r) / (k * k));
    case RobustLoss::none: break;
  }
  return 0.5 * r * r;
}
double wb_irls_weight(RobustLoss l, double r, double k) {
  switch (l) {
    case RobustLoss::huber: return r <= k ? 1.0 : k / r;
    case RobustLoss::cauchy: return 1.0 / (1.0 + (r * r) / (k * k));
    case RobustLoss::none: break;
  }
  return 1.0;
}

constexpr NameTable<RobustLoss> kLossNames[] = {
    {RobustLoss::none, "none"}, {RobustLoss::huber, "huber"}, {RobustLoss::cauchy, "cauchy"}};

}  // namespace

std::string_view robust_loss_name(RobustLoss l) { return name_in(kLossNames, l); }
std::optional<RobustLoss> parse_robust_loss(std::string_view name) { return value_named(kLossNames, name); }

WholeBody::WholeBody(const model::Skeleton& s, const anatomy::DofModel& dm, const Plan& plan) {
  if (plan.chains.empty()) throw std::invalid_argument("whole-body solve: the plan has no chain");
  column_of_.assign(dm.size(), -1);
  held_.assign(plan.chains.size(), false);
  for (std::size_t c = 0; c < plan.chains.size(); ++c) {
    const Chain& chain = plan.chains[c];
    // Its markers and those of every chain below it: three coordinates each.
    std::size_t below = 0;
    for (const Chain& d : plan.chains)
      if (s.is_ancestor(chain.top, d.top)) below += d.effectors.size();
    held_[c] = chain.dofs.size() > 3 * below;
    if (held_[c]) continue;
    for (const auto d : chain.dofs) column_of_[static_cast<std::size_t>(d.value)] = 0;
  }
  for (std::size_t d = 0; d < dm.size(); ++d) {
    if (column_of_[d] < 0) continue;
    column_of_[d] = static_cast<std::int32_t>(dofs_.size());
    dofs_.push_back(anatomy::DofIndex{static_cast<std::int32_t>(d)});
    dof_joint_.push_back(dm.dofs()[d].joint);
    const std::int32_t j = dm.dofs()[d].joint.value;
    if (joints_.empty() || joints_.back() != j) joints_.push_back(j);
  }
  for (const std::int32_t j : joints_)  // pre-order: a subtree is the index range [top, subtree_end)
    if (moving_subtrees_.empty() || j >= s.subtree_end(model::JointId{moving_subtrees_.back()}).value)
      moving_subtrees_.push_back(j);
  std::vector<bool> used(plan.markers.size(), false);
  for (std::size_t c = 0; c < plan.chains.size(); ++c)
    if (!held_[c])
      for (const auto b : plan.effector_markers[c]) used[b] = true;
  column_start_.push_back(0);
  for (std::size_t b = 0; b < plan.markers.size(); ++b) {
    if (!used[b]) continue;
    markers_.push_back(b);
    site_.push_back(plan.markers[b].site);
    weight_.push_back(plan.markers[b].weight);
    const model::JointId carrier = s.site(plan.markers[b].site).joint;
    for (std::size_t k = 0; k < dofs_.size(); ++k)
      if (s.is_ancestor(dof_joint_[k], carrier)) columns_.push_back(static_cast<std::int32_t>(k));
    column_start_.push_back(columns_.size());
  }
  // The frames the solve reads: a joint, and its ancestors up to the top of its moving subtree.
  std::vector<bool> read(s.joint_count(), false);
  auto reads = [&](model::JointId j) {
    for (std::optional<model::JointId> k = j; k; k = s.joints()[static_cast<std::size_t>(k->value)].parent) {
      const bool moving = std::any_of(moving_subtrees_.begin(), moving_subtrees_.end(), [&](std::int32_t top) {
        return k->value >= top && k->value < s.subtree_end(model::JointId{top}).value;
      });
      if (!moving || read[static_cast<std::size_t>(k->value)]) break;
      read[static_cast<std::size_t>(k->value)] = true;
    }
  };
  for (const std::int32_t j : joints_) reads(model::JointId{j});
  for (const model::SiteId site : site_) reads(s.site(site).joint);
  // The rhythm's errors are relative to the thorax: only the DOFs between it and the humerus turn
  // them (the bones themselves, and the desired frames through the humerus's direction).
  if (const auto f = anatomy::isb_shoulder_frames(s)) {
    const model::JointId bones[2] = {f->clavicle, f->scapula};
    for (std::size_t k = 0; k < dofs_.size(); ++k)
      if (s.is_ancestor(dof_joint_[k], f->humerus) && !s.is_ancestor(dof_joint_[k], f->thorax)) {
        rhythm_humerus_columns_.push_back(static_cast<std::int32_t>(k));
        rhythm_column_bones_.push_back(static_cast<std::uint8_t>((s.is_ancestor(dof_joint_[k], bones[0]) ? 1 : 0) |
                                                                 (s.is_ancestor(dof_joint_[k], bones[1]) ? 2 : 0)));
      }
    rhythm_bones_ = std::array<model::JointId, 4>{f->thorax, f->clavicle, f->scapula, f->humerus};
    for (const model::JointId j : *rhythm_bones_) reads(j);
  }
  frame_joints_.reserve(static_cast<std::size_t>(std::count(read.begin(), read.end(), true)));
  for (std::size_t j = 0; j < read.size(); ++j)
    if (read[j]) frame_joints_.push_back(static_cast<std::int32_t>(j));
}

WholeBodyWorkspace::WholeBodyWorkspace(const model::Skeleton& s, const anatomy::DofModel& dm, const WholeBody& wb)
    : pose(s), fk(s) {
  const std::size_t n = wb.dofs().size(), m = wb.markers().size();
  axis.assign(n, Eigen::Vector3d::Zero());
  pivot.assign(n, Eigen::Vector3d::Zero());
  residual.assign(m, Eigen::Vector3d::Zero());
  jacobian.assign(n, Eigen::Vector3d::Zero());
  irls.assign(m, 0.0);
  q_start.assign(n, 0.0);
  q_trial.assign(dm.size(), 0.0);
  w.assign(n, 1.0);
  state.assign(n, kWbFree);
  free_columns.reserve(n);
  const auto nn = static_cast<Eigen::Index>(n);
  A.setZero(nn, nn);
  A_free.setZero(nn, nn);
  g.setZero(nn);
  y.setZero(nn);
  y_free.setZero(nn);
}

namespace {

// One frame's solve: the cost, its Gauss–Newton model and the Levenberg–Marquardt iteration.
struct WbSolve {
  const model::Skeleton& s;
  const anatomy::DofModel& dm;
  const WholeBody& wb;
  std::span<const Eigen::Vector3d> targets;
  std::span<double> q;
  const SolverOptions& common;
  const WholeBodyOptions& o;
  WholeBodyWorkspace& ws;
  const RhythmTask* rhythm;
  Eigen::Vector3d rhythm_error[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::size_t active = 0;
  double sum_sq = 0.0;

  [[nodiscard]] std::size_t n() const { return wb.dofs().size(); }
  [[nodiscard]] double& q_of(std::size_t k) const { return q[static_cast<std::size_t>(wb.dofs()[k].value)]; }
  [[nodiscard]] bool use_rhythm() const { return rhythm && o.rhythm_weight > 0.0; }

  // After the first evaluate: ws.pose holds every joint's rotation, ws.fk every joint's frame
  // (later evaluations keep those of WholeBody::frame_joints and the markers' Sites current).
  bool posed = false;

  // Forward kinematics of q; residuals, IRLS weights and the rhythm errors; returns F. Only the
  // solved DOFs change during the solve: after the first call, only their joints' rotations and the
  // frames the solve reads (WholeBody::frame_joints) are recomputed, with the same arithmetic as
  // the whole skeleton's, and the markers' Sites; ws.fk's other entries below them go stale.
  double evaluate() {
    if (!posed) {
      dm.to_pose(q, ws.pose);
      model::forward_kinematics(s, ws.pose, ws.fk);
      posed = true;
    } else {
      for (const std::int32_t j : wb.joints())
        ws.pose.joint_rotations[static_cast<std::size_t>(j)] = dm.joint_rotation(model::JointId{j}, q);
      model::forward_kinematics_joints(s, ws.pose, wb.frame_joints(), ws.fk);
      for (std::size_t m = 0; m < wb.markers().size(); ++m) {
        const model::Site& site = s.sites()[static_cast<std::size_t>(wb.site(m).value)];
        ws.fk.site_position[static_cast<std::size_t>(wb.site(m).value)] = ws.fk.point(s, site.joint, site.position);
      }
    }
    double f = 0.0;
    active = 0;
    sum_sq = 0.0;
    for (std::size_t m = 0; m < wb.markers().size(); ++m) {
      if (!targets[m].allFinite()) {
        ws.irls[m] = 0.0;
        continue;
      }
      ws.residual[m] = ws.fk.site_position[static_cast<std::size_t>(wb.site(m).value)] - targets[m];
      const double r = ws.residual[m].norm();
      const double wm = wb.weight(m) * common.position_weight;
      f += wm * wb_loss(o.loss, r, o.loss_scale_m);
      ws.irls[m] = wm * wb_irls_weight(o.loss, r, o.loss_scale_m);
      ++active;
      sum_sq += r * r;
    }
    if (o.temporal_weight > 0.0) {
      double d2 = 0.0;
      for (std::size_t k = 0; k < n(); ++k) d2 += (q_of(k) - ws.q_start[k]) * (q_of(k) - ws.q_start[k]);
      f += 0.5 * o.temporal_weight * o.temporal_weight * d2;
    }
    if (use_rhythm()) {
      const auto& fr = rhythm->frames();
      auto rot = [&](model::JointId j) -> const Eigen::Matrix3d& { return ws.fk.joint_rotation[static_cast<std::size_t>(j.value)]; };
      rhythm->errors(rot(fr.thorax), rot(fr.clavicle), rot(fr.scapula), rot(fr.humerus), rhythm_error[0], rhythm_error[1]);
      f += 0.5 * o.rhythm_weight * o.rhythm_weight * (rhythm_error[0].squaredNorm() + rhythm_error[1].squaredNorm());
    }
    return f;
  }

  // World axis and pivot of every column (§8.1.1: R = R(a3, q3) R(a2, q2) R(a1, q1)).
  void update_axes() {
    for (const std::int32_t ji : wb.joints()) {
      const model::Joint& joint = s.joints()[static_cast<std::size_t>(ji)];
      const Eigen::Matrix3d rp = joint.parent ? ws.fk.joint_rotation[static_cast<std::size_t>(joint.parent->value)]
                                              : ws.pose.root_rotation.toRotationMatrix();
      const auto& jd = dm.joint(model::JointId{ji});
      Eigen::Matrix3d running = rp;
      for (std::int32_t k = jd.count; k-- > 0;) {
        const auto d = static_cast<std::size_t>(jd.first + k);
        const std::int32_t c = wb.column_of(anatomy::DofIndex{static_cast<std::int32_t>(d)});
        if (c >= 0) {
          ws.axis[static_cast<std::size_t>(c)] = running * dm.dofs()[d].axis;
          ws.pivot[static_cast<std::size_t>(c)] = ws.fk.joint_position[static_cast<std::size_t>(ji)];
        }
        running = running * Eigen::AngleAxisd(q[d], dm.dofs()[d].axis).toRotationMatrix();
      }
    }
  }

  // A = JᵀΩJ (+ λ_t² I + σ² J_rᵀJ_r) and g = ∇F, block by block over each marker's columns: the
  // marker's Jacobian columns are computed once into ws.jacobian, then their products summed. Only
  // the upper triangle of A is formed (A(i, j), i ≤ j: a column of A is contiguous); the rest is
  // never read.
  void build_normal_equations() {
    update_axes();
    ws.A.setZero();
    ws.g.setZero();
    for (std::size_t m = 0; m < wb.markers().size(); ++m) {
      if (ws.irls[m] == 0.0) continue;
      const auto cols = wb.columns_of(m);
      const Eigen::Vector3d& p = ws.fk.site_position[static_cast<std::size_t>(wb.site(m).value)];
      const double wm = ws.irls[m];
      Eigen::Vector3d* jac = ws.jacobian.data();
      for (std::size_t a = 0; a < cols.size(); ++a) {
        const auto ka = static_cast<std::size_t>(cols[a]);
        jac[a] = ws.axis[ka].cross(p - ws.pivot[ka]);
        ws.g[cols[a]] += wm * jac[a].dot(ws.residual[m]);
      }
      for (std::size_t a = 0; a < cols.size(); ++a) {
        double* column = &ws.A(0, cols[a]);
        const Eigen::Vector3d ja = wm * jac[a];
        for (std::size_t b = 0; b <= a; ++b) column[cols[b]] += ja.dot(jac[b]);
      }
    }
    if (o.temporal_weight > 0.0) {
      const double l2 = o.temporal_weight * o.temporal_weight;
      for (std::size_t k = 0; k < n(); ++k) {
        ws.A(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(k)) += l2;
        ws.g[static_cast<Eigen::Index>(k)] += l2 * (q_of(k) - ws.q_start[k]);
      }
    }
    if (use_rhythm()) add_rhythm();
  }

  // The rhythm term's rows, e_b = log(D_b C_bᵀ) for the clavicle and the scapula (b), exactly:
  // a column turns the current bone C_b (angular velocity its axis a_k, when it lies between the
  // thorax and the bone) and, through the humerus's direction, the desired D_b (ω_D = Σ over plane
  // and elevation of the desired frame's rate times the angle's change, (∇angle)ᵀ (a_k × u));
  // de = J_l⁻¹(e) (ω_D − R ω_C), R = D Cᵀ = exp(e), J_l the left Jacobian of SO(3).
  void add_rhythm() {
    const auto& fr = rhythm->frames();
    auto rot = [&](model::JointId j) -> const Eigen::Matrix3d& { return ws.fk.joint_rotation[static_cast<std::size_t>(j.value)]; };
    RhythmTask::Rates rate;
    rhythm->rates(rot(fr.thorax), rot(fr.humerus), rate);
    const double s2 = o.rhythm_weight * o.rhythm_weight;
    const auto& cols = wb.rhythm_humerus_columns();
    const auto& bones = wb.rhythm_column_bones();
    Eigen::Vector3d* jac = ws.jacobian.data();
    for (int bone = 0; bone < 2; ++bone) {
      const Eigen::Vector3d& e = rhythm_error[bone];
      const double theta = e.norm();
      const Eigen::Matrix3d ex = math::skew(e);
      // J_l⁻¹(e) = I − ½[e]× + (1/θ² − (1 + cos θ)/(2θ sin θ)) [e]×², → 1/12 as θ → 0.
      const double c = theta < 1e-4 ? 1.0 / 12.0 + theta * theta / 720.0
                                     : 1.0 / (theta * theta) - (1.0 + std::cos(theta)) / (2.0 * theta * std::sin(theta));
      const Eigen::Matrix3d jl_inv = Eigen::Matrix3d::Identity() - 0.5 * ex + c * ex * ex;
      const Eigen::Matrix3d r = Eigen::AngleAxisd(theta, theta > 0.0 ? Eigen::Vector3d(e / theta) : Eigen::Vector3d::UnitX())
                                    .toRotationMatrix();
      const Eigen::Vector3d* desired_rate = bone == 0 ? rate.clavicle : rate.scapula;
      for (std::size_t a = 0; a < cols.size(); ++a) {
        const Eigen::Vector3d& axis = ws.axis[static_cast<std::size_t>(cols[a])];
        const Eigen::Vector3d du = axis.cross(rate.humerus_axis);
        Eigen::Vector3d omega = desired_rate[0] * rate.plane_gradient.dot(du) + desired_rate[1] * rate.elevation_gradient.dot(du);
        if (bones[a] & (1u << bone)) omega -= r * axis;
        jac[a] = jl_inv * omega;
        ws.g[cols[a]] += s2 * jac[a].dot(e);
      }
      for (std::size_t a = 0; a < cols.size(); ++a) {
        double* column = &ws.A(0, cols[a]);
        const Eigen::Vector3d ja = s2 * jac[a];
        for (std::size_t b = 0; b <= a; ++b) column[cols[b]] += ja.dot(jac[b]);
      }
    }
  }

  // Stiffness and the active set of limits: which columns move in this iteration. Returns the
  // projected, stiffness-scaled gradient's largest entry.
  double choose_free_columns() {
    ws.free_columns.clear();
    double gmax = 0.0;
    for (std::size_t k = 0; k < n(); ++k) {
      const anatomy::DofIndex d = wb.dofs()[k];
      ws.w[k] = common.stiffness ? std::clamp(dm.stiffness(d, q), 0.0, 1.0) : 1.0;
      ws.state[k] = ws.w[k] > 0.0 ? kWbFree : kWbFixed;
      const double gk = ws.g[static_cast<Eigen::Index>(k)];
      if (ws.state[k] == kWbFree && common.limits) {
        const anatomy::Range r = dm.range(d, q);
        const double v = q_of(k);
        if ((v >= r.upper && gk < 0.0) || (v <= r.lower && gk > 0.0)) ws.state[k] = kWbHeld;
      }
      if (ws.state[k] != kWbFree) continue;
      ws.free_columns.push_back(static_cast<std::int32_t>(k));
      gmax = std::max(gmax, std::abs(ws.w[k] * gk));
    }
    return gmax;
  }

  // Δq for damping μ into ws.y (by column; zero for the columns that do not move). Only the free
  // columns' system is formed, packed into the leading block of A_free, and factored there by
  // Cholesky (it is positive definite: JᵀΩJ is semidefinite and μ > 0), so that a frame whose
  // limits or stiffness hold columns solves a smaller system and nothing is allocated. Row i of
  // the factor L is stored in column i of A_free, so that the factor's inner products run over
  // contiguous memory, as Eigen's vectorised dot products (a scalar loop waits on its one running
  // sum at every step), and the back substitution by columns of Lᵀ, as vector updates.
  void damped_step(double mu) {
    const std::size_t nf = ws.free_columns.size();
    const std::int32_t* fc = ws.free_columns.data();
    double* base = ws.A_free.data();
    const auto ld = static_cast<std::size_t>(ws.A_free.rows());
    auto row = [&](std::size_t i) { return base + i * ld; };  // L(i, k) = row(i)[k], k ≤ i
    auto dot = [](const double* a, const double* b, std::size_t len) {
      const auto l = static_cast<Eigen::Index>(len);
      return Eigen::Map<const Eigen::VectorXd>(a, l).dot(Eigen::Map<const Eigen::VectorXd>(b, l));
    };
    double* y = ws.y_free.data();
    for (std::size_t a = 0; a < nf; ++a) {
      const auto ka = static_cast<std::size_t>(fc[a]);
      const double wa = ws.w[ka];
      y[a] = wa * ws.g[fc[a]];
      double* ra = row(a);
      const double* column = &ws.A(0, fc[a]);  // the upper triangle: A(fc[b], fc[a]), fc[b] ≤ fc[a]
      for (std::size_t b = 0; b <= a; ++b) ra[b] = wa * column[fc[b]] * ws.w[static_cast<std::size_t>(fc[b])];
      ra[a] += mu;
    }
    for (std::size_t j = 0; j < nf; ++j) {
      double* rj = row(j);
      const double d = rj[j] - dot(rj, rj, j);
      // Rounding can leave a pivot of an almost singular system at or below zero; μ keeps it positive.
      const double ljj = std::sqrt(d > 0.0 ? d : mu), inverse = 1.0 / ljj;
      rj[j] = ljj;
      for (std::size_t i = j + 1; i < nf; ++i) {
        double* ri = row(i);
        ri[j] = (ri[j] - dot(ri, rj, j)) * inverse;
      }
    }
    for (std::size_t i = 0; i < nf; ++i) y[i] = (y[i] - dot(row(i), y, i)) / row(i)[i];  // L z = g, in place
    for (std::size_t i = nf; i-- > 0;) {  // Lᵀ y = z, by columns of Lᵀ (rows of L: contiguous)
      y[i] /= row(i)[i];
      const auto l = static_cast<Eigen::Index>(i);
      Eigen::Map<Eigen::VectorXd>(y, l) -= y[i] * Eigen::Map<const Eigen::VectorXd>(row(i), l);
    }
    ws.y.setZero();
    for (std::size_t a = 0; a < nf; ++a) ws.y[fc[a]] = -ws.w[static_cast<std::size_t>(fc[a])] * y[a];
    const double largest = ws.y.cwiseAbs().maxCoeff();
    if (largest > o.max_step_rad) ws.y *= o.max_step_rad / largest;
  }

  // Largest diagonal entry of the scaled normal matrix over the free columns (the damping's unit).
  [[nodiscard]] double damping_unit() const {
    double d = 0.0;
    for (const auto k : ws.free_columns) {
      const auto kk = static_cast<std::size_t>(k);
      d = std::max(d, ws.w[kk] * ws.w[kk] * ws.A(k, k));
    }
    return d > 0.0 ? d : 1.0;
  }

  WholeBodyReport run() {
    WholeBodyReport rep;
    for (std::size_t k = 0; k < n(); ++k) ws.q_start[k] = q_of(k);
    double f = evaluate();
    if (active == 0) {
      rep.criterion = StopCriterion::no_data;
      return rep;
    }
    rep.criterion = StopCriterion::iterations;
    double mu = -1.0, nu = 2.0;
    bool fresh = true;  // the normal equations belong to the current q
    while (rep.iterations < common.max_iterations) {
      if (fresh) {
        build_normal_equations();
        rep.gradient = choose_free_columns();
        if (rep.gradient <= common.gradient_tolerance || ws.free_columns.empty()) {
          rep.criterion = StopCriterion::gradient;
          break;
        }
        if (mu < 0.0) mu = std::max(o.initial_damping, kMinRelativeDamping) * damping_unit();
        fresh = false;
      }
      ++rep.iterations;
      damped_step(mu);
      if (!ws.y.allFinite()) {  // a step that is not finite counts as one that does not decrease F
        mu *= nu;
        nu *= 2.0;
        if (!(mu < 1e30 * damping_unit())) {
          rep.criterion = StopCriterion::stalled;
          break;
        }
        continue;
      }
      std::copy(q.begin(), q.end(), ws.q_trial.begin());
      for (std::size_t k = 0; k < n(); ++k) {
        const auto d = static_cast<std::size_t>(wb.dofs()[k].value);
        ws.q_trial[d] += ws.y[static_cast<Eigen::Index>(k)];
      }
      double step = 0.0;
      for (std::size_t k = 0; k < n(); ++k) {
        const auto d = static_cast<std::size_t>(wb.dofs()[k].value);
        if (common.limits) dm.clamp(wb.dofs()[k], ws.q_trial);
        step = std::max(step, std::abs(ws.q_trial[d] - q[d]));
      }
      // The model's predicted decrease, ½ yᵀ(μ y − g) in the scaled variables (Nielsen).
      double predicted = 0.0;
      for (const auto k : ws.free_columns) {
        const auto kk = static_cast<std::size_t>(k);
        const double yk = ws.y[k] / ws.w[kk];
        predicted += 0.5 * yk * (mu * yk - ws.w[kk] * ws.g[k]);
      }
      std::swap_ranges(q.begin(), q.end(), ws.q_trial.begin());  // q = trial, q_trial = old
      const double f_new = evaluate();
      if (f_new < f) {
        const double decrease = f - f_new;
        const double gain = predicted > 0.0 ? decrease / predicted : 0.0;
        f = f_new;
        fresh = true;
        mu *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * gain - 1.0, 3));
        // Successes shrink μ geometrically; below about 1e-12 of the normal matrix's largest
        // diagonal entry the Cholesky factor of a (semi)singular system (a redundant chain, or a
        // DOF no marker moves) is rounding, and its step is not finite. Seen: μ at 5e-17 after 76
        // iterations of the ktk propulsion's joint solve.
        mu = std::max(mu, kMinRelativeDamping * damping_unit());
        nu = 2.0;
        if (step <= common.step_tolerance_rad) {
          rep.criterion = StopCriterion::step;
          break;
        }
        if (decrease <= common.cost_tolerance * f) {
          rep.criterion = StopCriterion::cost;
          break;
        }
      } else {
        std::swap_ranges(q.begin(), q.end(), ws.q_trial.begin());  // back to the old q
        if (step <= common.step_tolerance_rad) {
          rep.criterion = StopCriterion::step;
          f = evaluate();
          break;
        }
        mu *= nu;
        nu *= 2.0;
        if (!(mu < 1e30 * damping_unit())) {
          rep.criterion = StopCriterion::stalled;
          f = evaluate();
          break;
        }
      }
    }
    if (!fresh || rep.criterion == StopCriterion::iterations) f = evaluate();
    rep.cost = f;
    rep.active_markers = active;
    rep.marker_rms_m = active ? std::sqrt(sum_sq / static_cast<double>(active)) : 0.0;
    return rep;
  }
};

}  // namespace

WholeBodyReport solve_whole_body(const model::Skeleton& s, const anatomy::DofModel& dm, const WholeBody& wb,
                                 std::span<const Eigen::Vector3d> targets, const Eigen::Quaterniond& root_rotation,
                                 const Eigen::Vector3d& root_translation, std::span<double> q,
                                 const SolverOptions& common, const WholeBodyOptions& options, WholeBodyWorkspace& ws,
                                 const RhythmTask* rhythm) {
  if (targets.size() != wb.markers().size())
    throw std::invalid_argument("solve_whole_body: " + std::to_string(targets.size()) + " targets for " +
                                std::to_string(wb.markers().size()) + " markers");
  if (q.size() != dm.size())
    throw std::invalid_argument("solve_whole_body: q has " + std::to_string(q.size()) + " angles, the model " +
                                std::to_string(dm.size()) + " DOFs");
  if (ws.axis.size() != wb.dofs().size() || ws.residual.size() != wb.markers().size() || ws.q_trial.size() != q.size())
    throw std::invalid_argument("solve_whole_body: the workspace was sized for another problem");
  if (!(options.loss_scale_m > 0.0) || !(options.max_step_rad > 0.0))
    throw std::invalid_argument("solve_whole_body: the loss scale and the step cap must be positive");
  if (rhythm && options.rhythm_weight > 0.0) {
    const anatomy::IsbShoulderFrames& f = rhythm->frames();
    if (!wb.rhythm_bones() || *wb.rhythm_bones() != std::array<model::JointId, 4>{f.thorax, f.clavicle, f.scapula, f.humerus})
      throw std::invalid_argument("solve_whole_body: the rhythm's bones are not the skeleton's ISB shoulder (anatomy::isb_shoulder_frames)");
  }
  ws.pose.root_rotation = root_rotation;
  ws.pose.root_translation = root_translation;
  WbSolve solve{s, dm, wb, targets, q, common, options, ws, rhythm};
  return solve.run();
}

}  // namespace rameno::ik
