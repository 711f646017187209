#include "rameno/ik/dls.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <sstream>

#include "rameno/math/angle.hpp"

namespace rameno::ik {

std::optional<SolverKind> parse_solver_kind(std::string_view name) {
  if (name == "ccd") return SolverKind::ccd;
  if (name == "dls") return SolverKind::dls;
  if (name == "jt") return SolverKind::jt;
  if (name == "lm") return SolverKind::lm;
  return std::nullopt;
}

std::string_view solver_kind_name(SolverKind kind) {
  switch (kind) {
    case SolverKind::ccd: return "ccd";
    case SolverKind::dls: return "dls";
    case SolverKind::jt: return "jt";
    case SolverKind::lm: return "lm";
  }
  return "ccd";
}

namespace {

// The subject's own rest girdle and rest arm direction, from which the rhythm's changes are
// counted (as sim/simulate.cpp does, so a solve and a simulation agree on what "the rhythm" is).
anatomy::ShoulderRhythm make_rhythm(const anatomy::IsbShoulderFrames& f, anatomy::RhythmModel model) {
  const Eigen::Matrix3d t0t = f.thorax_rest.transpose();
  anatomy::GirdleAngles rest;
  rest.clavicle = anatomy::clavicle_angles(t0t * f.clavicle_rest);
  rest.scapula = anatomy::scapula_angles(t0t * f.scapula_rest);
  const anatomy::HumerothoracicAngles dir = anatomy::humerus_direction_angles((t0t * f.humerus_rest).col(1));
  return anatomy::ShoulderRhythm(model, rest, dir.plane_of_elevation, dir.elevation);
}

}  // namespace

RhythmTask::RhythmTask(const anatomy::IsbShoulderFrames& frames, anatomy::RhythmModel model)
    : frames_(frames), rhythm_(make_rhythm(frames, model)) {}

RhythmTask::RhythmTask(const anatomy::IsbShoulderFrames& frames, const anatomy::IsbShoulderFrames& rest,
                       anatomy::RhythmModel model)
    : frames_(frames), rhythm_(make_rhythm(rest, model)) {}

namespace {

// The recorded rest rotation of `joint` in its parent (identity when the model records none).
Eigen::Matrix3d recorded_rest(const model::Skeleton& s, model::JointId joint) {
  const std::string key = std::string(kRestPostureInfo) + s.joint(joint).name;
  const auto it = s.info().info.find(key);
  if (it == s.info().info.end()) return Eigen::Matrix3d::Identity();
  std::istringstream in(it->second);
  Eigen::Vector3d axis;
  double angle = 0.0;
  std::string rest;
  if (!(in >> axis.x() >> axis.y() >> axis.z() >> angle) || (in >> rest) || !axis.allFinite() || !std::isfinite(angle) ||
      axis.norm() < 1e-9)
    throw std::invalid_argument("model " + s.info().name + ": Humanoid info " + key + "=\"" + it->second +
                                "\" is not a rotation (expected \"x y z angle\": an axis and radians)");
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

}  // namespace

RhythmTask RhythmTask::for_skeleton(const model::Skeleton& s, anatomy::RhythmModel model) {
  std::string why;
  const auto f = anatomy::isb_shoulder_frames(s, &why);
  if (!f) throw std::invalid_argument("the shoulder-rhythm task needs the model's ISB shoulder frames: " + why);
  // The segments' orientations in the recorded posture, relative to the thorax: each joint's rest
  // rotation composed down the chain thorax -> SC -> AC -> GH.
  const Eigen::Matrix3d sc = recorded_rest(s, f->clavicle);
  const Eigen::Matrix3d ac = sc * recorded_rest(s, f->scapula);
  const Eigen::Matrix3d gh = ac * recorded_rest(s, f->humerus);
  anatomy::IsbShoulderFrames rest = *f;
  rest.clavicle_rest = sc * f->clavicle_rest;
  rest.scapula_rest = ac * f->scapula_rest;
  rest.humerus_rest = gh * f->humerus_rest;
  return RhythmTask(*f, rest, model);
}

void RhythmTask::desired(const Eigen::Matrix3d& thorax_world, const Eigen::Matrix3d& humerus_world,
                         Eigen::Matrix3d& clavicle_isb_world, Eigen::Matrix3d& scapula_isb_world) const {
  const Eigen::Matrix3d thorax_isb = thorax_world * frames_.thorax_rest;
  const Eigen::Matrix3d h_rel = thorax_isb.transpose() * (humerus_world * frames_.humerus_rest);
  const anatomy::HumerothoracicAngles dir = anatomy::humerus_direction_angles(h_rel.col(1));
  const anatomy::GirdleAngles g = rhythm_(dir.plane_of_elevation, dir.elevation);
  clavicle_isb_world = thorax_isb * anatomy::clavicle_rotation(g.clavicle);
  scapula_isb_world = thorax_isb * anatomy::scapula_rotation(g.scapula);
}

namespace {
constexpr double kOverheadReach = 0.17364817766693033;  // sin 10°
}  // namespace

void RhythmTask::rates(const Eigen::Matrix3d& thorax_world, const Eigen::Matrix3d& humerus_world, Rates& out) const {
  const Eigen::Matrix3d thorax_isb = thorax_world * frames_.thorax_rest;
  out.humerus_axis = humerus_world * frames_.humerus_rest.col(1);
  // The direction towards the elbow in the thorax, d = −Tᵀu: plane = atan2(dx, dz), elevation =
  // atan2(h, −dy) with h = |(dx, dz)| (anatomy::humerus_direction_angles).
  const Eigen::Vector3d d = -(thorax_isb.transpose() * out.humerus_axis);
  const double h2 = d.x() * d.x() + d.z() * d.z(), h = std::sqrt(h2), n2 = h2 + d.y() * d.y();
  Eigen::Vector3d dplane = Eigen::Vector3d::Zero(), delev(0.0, h / n2, 0.0);
  if (h > 1e-12) {
    // Overhead (the arm within 10° of the thorax's axis, above the head) the plane of elevation
    // loses its meaning while the rhythms still weigh it fully: its gradient, 1/h, is capped there
    // (the step's direction, not F, is what this changes). With the arm down the rhythms fade the
    // plane in with sin² of the elevation, which cancels the 1/h.
    const double reach = d.y() > 0.0 ? std::max(h, kOverheadReach) : h;
    dplane = Eigen::Vector3d(d.z(), 0.0, -d.x()) / (h * reach);
    delev.x() = -d.y() * d.x() / (h * n2);
    delev.z() = -d.y() * d.z() / (h * n2);
  }
  out.plane_gradient = -(thorax_isb * dplane);  // ∂/∂u = −T ∂/∂d
  out.elevation_gradient = -(thorax_isb * delev);
  const double plane = std::atan2(d.x(), d.z()), elevation = std::atan2(h, -d.y());
  // The girdle angles' rates by central differences of the rhythm; the frames' angular velocities
  // from them by the Euler kinematics of R = R_Y(α) R_X(β) R_Z(γ): ω = α' y + β' R_Y x + γ' R_Y R_X z
  // (clavicle: α = −retraction, β = −elevation, γ = posterior rotation; scapula: α = internal
  // rotation, β = −upward rotation, γ = posterior tilt; anatomy/rhythm.hpp).
  constexpr double kStep = 1e-6;
  const anatomy::GirdleAngles g = rhythm_(plane, elevation);
  auto axes = [&](double alpha, double beta, Eigen::Vector3d (&out)[3]) {
    const double ca = std::cos(alpha), sa = std::sin(alpha), cb = std::cos(beta), sb = std::sin(beta);
    out[0] = thorax_isb.col(1);
    out[1] = thorax_isb * Eigen::Vector3d(ca, 0.0, -sa);                 // R_Y(α) x
    out[2] = thorax_isb * Eigen::Vector3d(sa * cb, -sb, ca * cb);         // R_Y(α) R_X(β) z
  };
  Eigen::Vector3d clavicle_axes[3], scapula_axes[3];
  axes(-g.clavicle.retraction, -g.clavicle.elevation, clavicle_axes);
  axes(g.scapula.internal_rotation, -g.scapula.upward_rotation, scapula_axes);
  // The rhythms take the plane within 180° of the scapular plane; a difference across that cut
  // (behind the body, on the other side) is taken on one side of it.
  const double from_cut = math::kPi - std::abs(math::wrap_angle(plane - anatomy::kScapularPlane));
  const bool one_sided = from_cut < kStep;
  const double toward = math::wrap_angle(plane - anatomy::kScapularPlane) > 0.0 ? -1.0 : 1.0;  // into the range
  for (int k = 0; k < 2; ++k) {
    double up_p = plane, down_p = plane, span = 2.0 * kStep;
    if (k == 0 && one_sided) {
      up_p = plane + toward * kStep;  // "up" is the side inside the range; the rate is then signed by toward
      span = toward * kStep;
    } else if (k == 0) {
      up_p = plane + kStep;
      down_p = plane - kStep;
    }
    const double de = k == 1 ? kStep : 0.0;
    const anatomy::GirdleAngles up = rhythm_(up_p, elevation + de), down = rhythm_(down_p, elevation - de);
    const double inv = 1.0 / span;
    out.clavicle[k] = clavicle_axes[0] * (-(up.clavicle.retraction - down.clavicle.retraction) * inv) +
                      clavicle_axes[1] * (-(up.clavicle.elevation - down.clavicle.elevation) * inv) +
                      clavicle_axes[2] * ((up.clavicle.posterior_rotation - down.clavicle.posterior_rotation) * inv);
    out.scapula[k] = scapula_axes[0] * ((up.scapula.internal_rotation - down.scapula.internal_rotation) * inv) +
                     scapula_axes[1] * (-(up.scapula.upward_rotation - down.scapula.upward_rotation) * inv) +
                     scapula_axes[2] * ((up.scapula.posterior_tilt - down.scapula.posterior_tilt) * inv);
  }
}

void RhythmTask::errors(const Eigen::Matrix3d& thorax_world, const Eigen::Matrix3d& sc_world, const Eigen::Matrix3d& ac_world,
                        const Eigen::Matrix3d& gh_world, Eigen::Vector3d& clavicle_error, Eigen::Vector3d& scapula_error) const {
  Eigen::Matrix3d c, sc;
  desired(thorax_world, gh_world, c, sc);
  clavicle_error = orientation_error(c, sc_world * frames_.clavicle_rest);
  scapula_error = orientation_error(sc, ac_world * frames_.scapula_rest);
}

void DlsWorkspace::resize(const model::Skeleton& s, const anatomy::DofModel& dm) {
  frames.resize(s, dm);
  const std::size_t n = dm.size();
  jacobian.assign(static_cast<std::size_t>(kMaxGram) * n, 0.0);
  weighted.assign(static_cast<std::size_t>(kMaxGram) * n, 0.0);
  w.assign(n, 0.0);
  dq.assign(n, 0.0);
  dy.assign(n, 0.0);
  z.assign(n, 0.0);
  tmp_n.assign(n, 0.0);
  q_old.assign(n, 0.0);
  state.assign(n, 0);
  e.setZero(kMaxGram);
  e_left.setZero(kMaxGram);
  e_full.setZero(kMaxGram);
  tmp_m.setZero(kMaxGram);
  coef.setZero(kMaxGram);
  gram.setZero(kMaxGram, kMaxGram);
  eigen = std::make_unique<Eigen::SelfAdjointEigenSolver<Gram>>(kMaxGram);
}

DlsWorkspace::DlsWorkspace(const DlsWorkspace& o)
    : frames(o.frames), jacobian(o.jacobian), weighted(o.weighted), w(o.w), dq(o.dq), dy(o.dy), z(o.z), tmp_n(o.tmp_n),
      q_old(o.q_old), state(o.state), e(o.e), e_left(o.e_left), tmp_m(o.tmp_m), coef(o.coef),
      e_full(o.e_full), gram(o.gram),
      eigen(o.eigen ? std::make_unique<Eigen::SelfAdjointEigenSolver<Gram>>(*o.eigen) : nullptr) {}

DlsWorkspace& DlsWorkspace::operator=(const DlsWorkspace& o) {
  if (this != &o) *this = DlsWorkspace(o);
  return *this;
}

namespace {

enum : std::uint8_t { kFree = 0, kFixed = 1, kClamped = 2 };

using MapM = Eigen::Map<Eigen::MatrixXd>;
using MapV = Eigen::Map<Eigen::VectorXd>;

struct Dls {
  const model::Skeleton& s;
  const anatomy::DofModel& dm;
  const Chain& chain;
  std::span<const Target> targets;
  const ParentFrame& parent;
  std::span<double> q;
  const SolverOptions& common;
  const DlsOptions& opt;
  DlsWorkspace& ws;
  const RhythmTask* rhythm;
  const Eigen::Matrix3d* thorax_given;

  std::size_t n = 0, n_ee = 0;
  JacobianRows rows;
  Eigen::Index m = 0;
  double tol2 = 0.0, weight_sum = 0.0;
  // The secondary task: the thorax's world rotation it reads (null when off).
  const Eigen::Matrix3d* thorax_rot = nullptr;

  void update() { update_chain_frames(s, dm, chain, parent, q, ws.frames); }

  [[nodiscard]] bool use_orientation(std::size_t e) const { return rows.orientation[e] >= 0; }

  // Weighted sum of squared effector errors, the objective the steps decrease.
  [[nodiscard]] double error_sq() const {
    double sum = 0.0;
    for (std::size_t e = 0; e < n_ee; ++e) {
      if (!targets[e].active()) continue;
      const double we = chain.effectors[e].weight;
      sum += we * common.position_weight * (targets[e].position - ws.frames.ee_position[e]).squaredNorm();
      if (use_orientation(e))
        sum += we * common.orientation_weight *
               orientation_error(*targets[e].orientation, ws.frames.ee_rotation[e]).squaredNorm();
    }
    return sum;
  }

  [[nodiscard]] bool within_tolerance() const {
    for (std::size_t e = 0; e < n_ee; ++e)
      if (targets[e].active() && (targets[e].position - ws.frames.ee_position[e]).squaredNorm() > tol2) return false;
    return true;
  }

  // J and e with their rows weighted by √(effector weight · task weight); position errors clamped
  // to max_error_m: each on its own with Convergence::tolerance (Buss's clamping), all by the same
  // factor with optimality, so that the step keeps the direction of the Gauss–Newton step and its
  // fixed point is the least-squares optimum. e_full: the errors as they are (the gradient of F).
  void build_task(MapM& J) {
    geometric_jacobian(chain, ws.frames, rows, J);
    const bool together = common.convergence == Convergence::optimality;
    double longest = 0.0;
    for (std::size_t e = 0; e < n_ee; ++e) {
      if (rows.position[e] < 0) continue;
      const double we = chain.effectors[e].weight;
      const Eigen::Index r = rows.position[e];
      Eigen::Vector3d d = targets[e].position - ws.frames.ee_position[e];
      const double len = d.norm();
      longest = std::max(longest, len);
      const double sp = std::sqrt(we * common.position_weight);
      ws.e_full.segment<3>(r) = sp * d;
      if (!together && len > opt.max_error_m) d *= opt.max_error_m / len;
      ws.e.segment<3>(r) = sp * d;
      J.middleRows<3>(r) *= sp;
      if (use_orientation(e)) {
        const Eigen::Index ro = rows.orientation[e];
        const double so = std::sqrt(we * common.orientation_weight);
        ws.e.segment<3>(ro) = so * orientation_error(*targets[e].orientation, ws.frames.ee_rotation[e]);
        ws.e_full.segment<3>(ro) = ws.e.segment<3>(ro);
        J.middleRows<3>(ro) *= so;
      }
    }
    if (together && longest > opt.max_error_m) ws.e.head(m) *= opt.max_error_m / longest;
  }

  // The largest |w_k ∂(½F)/∂q_k| = |w_k (Jᵀ Ω e)_k| over the DOFs the last compute_step left free
  // to move: not fixed (stiffness 0), and not clamped where they are (on a limit the step pushes
  // against). m²/rad for position rows, as the whole-body solve's γ.
  [[nodiscard]] double gradient_norm() const {
    const auto nn = static_cast<Eigen::Index>(n);
    const Eigen::Map<const Eigen::MatrixXd> J(ws.jacobian.data(), m, nn);
    double g = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      if (ws.state[k] == kFixed || (ws.state[k] == kClamped && ws.dq[k] == 0.0)) continue;
      g = std::max(g, std::abs(ws.w[k] * J.col(static_cast<Eigen::Index>(k)).dot(ws.e_full.head(m))));
    }
    return g;
  }

  // z: the gradient of the rhythm task in y = W⁻¹ q coordinates (W z_q), radians per step.
  void build_secondary(MapV& z) {
    z.setZero();
    if (!thorax_rot) return;
    // The girdle and the humerus as q poses them (thorax → SC → AC → GH): the humerus need not be
    // in this chain (the thesis's hierarchy solves SC before AC–GH), then it is where q has it.
    const model::JointId sc = rhythm->frames().clavicle, ac = rhythm->frames().scapula, gh = rhythm->frames().humerus;
    const Eigen::Matrix3d sc_w = *thorax_rot * dm.joint_rotation(sc, q).toRotationMatrix();
    const Eigen::Matrix3d ac_w = sc_w * dm.joint_rotation(ac, q).toRotationMatrix();
    const Eigen::Matrix3d gh_w = ac_w * dm.joint_rotation(gh, q).toRotationMatrix();
    Eigen::Vector3d ec, es;
    rhythm->errors(*thorax_rot, sc_w, ac_w, gh_w, ec, es);
    for (std::size_t k = 0; k < n; ++k) {
      const model::JointId j = dm.dof(chain.dofs[k]).joint;
      double g = 0.0;
      if (s.is_ancestor(j, sc)) g += ws.frames.axis[k].dot(ec);
      if (s.is_ancestor(j, ac)) g += ws.frames.axis[k].dot(es);
      z[static_cast<Eigen::Index>(k)] = opt.rhythm_weight * ws.w[k] * g;
    }
  }

  // Δy for the free columns and the residual e_left; the null-space part goes to tmp_n too.
  void solve_dy(const MapM& J, MapM& Jw, MapV& dy, const MapV& z, MapV& null_part, bool secondary) {
    for (std::size_t k = 0; k < n; ++k) {
      const auto c = static_cast<Eigen::Index>(k);
      if (ws.state[k] == kFree) Jw.col(c) = ws.w[k] * J.col(c);
      else Jw.col(c).setZero();
    }
    auto e = ws.e_left.head(m);
    null_part.setZero();
    if (opt.transpose) {
      dy.noalias() = Jw.transpose() * e;
      ws.tmp_m.head(m).noalias() = Jw * dy;
      const double den = ws.tmp_m.head(m).squaredNorm();
      const double alpha = den > 1e-300 ? e.dot(ws.tmp_m.head(m)) / den : 0.0;
      dy *= alpha;
      return;
    }
    const double eps = opt.damping_threshold, lmax2 = opt.damping_max * opt.damping_max;
    auto filter = [&](double sigma2) {  // σ / (σ² + λ²) · 1/σ, i.e. 1 / (σ² + λ²)
      const double sigma = std::sqrt(std::max(sigma2, 0.0));
      const double r = sigma / eps;
      const double l2 = sigma < eps ? lmax2 * (1.0 - r * r) : 0.0;
      const double den = std::max(sigma2, 0.0) + l2;
      return den > 1e-300 ? 1.0 / den : 0.0;
    };
    auto& es = *ws.eigen;
    if (m <= static_cast<Eigen::Index>(n)) {
      // G = J_W J_Wᵀ = U Σ² Uᵀ;  Δy = J_Wᵀ U f(Σ²) Uᵀ e.
      ws.gram.resize(m, m);
      ws.gram = Jw.lazyProduct(Jw.transpose());
      es.compute(ws.gram);
      const auto& U = es.eigenvectors();
      const auto& lam = es.eigenvalues();
      auto coef = ws.coef.head(m);
      coef.noalias() = U.transpose() * e;
      for (Eigen::Index i = 0; i < m; ++i) coef[i] *= filter(lam[i]);
      ws.tmp_m.head(m).noalias() = U * coef;
      dy.noalias() = Jw.transpose() * ws.tmp_m.head(m);
      if (secondary) {
        // (I − J_W⁺ J_W) z with the exact range of J_W: z − J_Wᵀ U_r Σ_r⁻² U_rᵀ J_W z.
        const double floor = std::max(lam[m - 1], 0.0) * 1e-12 + 1e-300;
        ws.tmp_m.head(m).noalias() = Jw * z;
        coef.noalias() = U.transpose() * ws.tmp_m.head(m);
        for (Eigen::Index i = 0; i < m; ++i) coef[i] = lam[i] > floor ? coef[i] / lam[i] : 0.0;
        ws.tmp_m.head(m).noalias() = U * coef;
        null_part.noalias() = Jw.transpose() * ws.tmp_m.head(m);
        null_part = z - null_part;
      }
    } else {
      // G = J_Wᵀ J_W = V Σ² Vᵀ;  Δy = V f(Σ²) Vᵀ J_Wᵀ e.
      const auto nn = static_cast<Eigen::Index>(n);
      ws.gram.resize(nn, nn);
      ws.gram = Jw.transpose().lazyProduct(Jw);
      es.compute(ws.gram);
      const auto& V = es.eigenvectors();
      const auto& lam = es.eigenvalues();
      auto coef = ws.coef.head(nn);
      dy.noalias() = Jw.transpose() * e;
      coef.noalias() = V.transpose() * dy;
      for (Eigen::Index i = 0; i < nn; ++i) coef[i] *= filter(lam[i]);
      dy.noalias() = V * coef;
      if (secondary) {
        const double floor = std::max(lam[nn - 1], 0.0) * 1e-12 + 1e-300;
        coef.noalias() = V.transpose() * z;
        for (Eigen::Index i = 0; i < nn; ++i) coef[i] = lam[i] > floor ? coef[i] : 0.0;
        null_part.noalias() = V * coef;
        null_part = z - null_part;
      }
    }
    dy += null_part;
  }

  // One step Δq (ws.dq, chain order) from the current frames; returns the largest secondary
  // component of the step (radians).
  double compute_step(bool secondary) {
    const auto nn = static_cast<Eigen::Index>(n);
    MapM J(ws.jacobian.data(), m, nn), Jw(ws.weighted.data(), m, nn);
    MapV dy(ws.dy.data(), nn), z(ws.z.data(), nn), null_part(ws.tmp_n.data(), nn);
    for (std::size_t k = 0; k < n; ++k) {
      const double wk = common.stiffness ? std::clamp(dm.stiffness(chain.dofs[k], q), 0.0, 1.0) : 1.0;
      ws.w[k] = wk;
      ws.state[k] = wk > 0.0 ? kFree : kFixed;
      ws.dq[k] = 0.0;
    }
    build_task(J);
    ws.e_left.head(m) = ws.e.head(m);
    if (secondary) build_secondary(z);
    // Baerlocher & Boulic: solve, clamp the DOFs that would cross a limit, solve the rest again.
    for (std::size_t pass = 0; pass <= n; ++pass) {
      solve_dy(J, Jw, dy, z, null_part, secondary);
      double largest = 0.0;
      for (std::size_t k = 0; k < n; ++k)
        if (ws.state[k] == kFree) {
          ws.dq[k] = ws.w[k] * dy[static_cast<Eigen::Index>(k)];
          largest = std::max(largest, std::abs(ws.dq[k]));
        }
      if (largest > opt.max_step_rad) {
        const double f = opt.max_step_rad / largest;
        for (std::size_t k = 0; k < n; ++k)
          if (ws.state[k] == kFree) ws.dq[k] *= f;
      }
      if (!common.limits) break;
      bool clamped = false;
      for (std::size_t k = 0; k < n; ++k) {
        if (ws.state[k] != kFree) continue;
        const auto d = static_cast<std::size_t>(chain.dofs[k].value);
        const anatomy::Range r = dm.range(chain.dofs[k], q);
        const double now = q[d], next = now + ws.dq[k];
        // A DOF already outside its range (the range moved: the second-swing rule of §8.1.1, or a
        // warm start from another model) may move back in, never further out.
        double bound;
        if (next > r.upper) {
          if (now > r.upper && next <= now) continue;
          bound = now <= r.upper ? r.upper : now;
        } else if (next < r.lower) {
          if (now < r.lower && next >= now) continue;
          bound = now >= r.lower ? r.lower : now;
        } else {
          continue;
        }
        ws.dq[k] = bound - q[d];
        ws.state[k] = kClamped;
        ws.e_left.head(m) -= J.col(static_cast<Eigen::Index>(k)) * ws.dq[k];
        clamped = true;
      }
      if (!clamped) break;
    }
    double sec = 0.0;
    if (secondary)
      for (std::size_t k = 0; k < n; ++k)
        if (ws.state[k] == kFree) sec = std::max(sec, std::abs(ws.w[k] * null_part[static_cast<Eigen::Index>(k)]));
    return sec;
  }

  void fill_report(ChainReport& r) const {
    r.effector_count = n_ee;
    for (std::size_t e = 0; e < n_ee; ++e)
      r.residual_m[e] = targets[e].active() ? (ws.frames.ee_position[e] - targets[e].position).norm()
                                            : std::numeric_limits<double>::quiet_NaN();
  }

  [[nodiscard]] bool in_chain(model::JointId j) const {
    return std::binary_search(chain.joints.begin(), chain.joints.end(), j,
                              [](model::JointId a, model::JointId b) { return a.value < b.value; });
  }
  [[nodiscard]] bool moves_joint(model::JointId j) const {
    return std::any_of(chain.dofs.begin(), chain.dofs.end(), [&](anatomy::DofIndex d) { return dm.dof(d).joint == j; });
  }

  void setup_secondary() {
    if (!rhythm || !(opt.rhythm_weight > 0.0) || opt.transpose) return;
    const auto& f = rhythm->frames();
    if (!moves_joint(f.clavicle) && !moves_joint(f.scapula)) return;
    if (in_chain(f.thorax)) thorax_rot = &ws.frames.joint_rotation[static_cast<std::size_t>(f.thorax.value)];
    else if (s.joint(chain.top).parent && *s.joint(chain.top).parent == f.thorax) thorax_rot = &parent.rotation;
    else if (thorax_given) thorax_rot = thorax_given;
  }

  ChainReport run() {
    ChainReport r;
    n = chain.dofs.size();
    n_ee = chain.effectors.size();
    rows = jacobian_rows(targets, common.orientation_weight > 0.0);
    m = rows.count;
    tol2 = common.tolerance_m * common.tolerance_m;
    for (std::size_t e = 0; e < n_ee; ++e)
      if (targets[e].active()) weight_sum += chain.effectors[e].weight;
    update();
    if (m == 0) {  // nothing to solve: converged, as the thesis counted it
      r.converged = true;
      r.criterion = StopCriterion::no_data;
      fill_report(r);
      return r;
    }
    setup_secondary();
    if (common.convergence == Convergence::tolerance) run_to_tolerance(r);
    else run_to_optimum(r);
    fill_report(r);
    return r;
  }

  // The step's halvings (backtracking) from ws.q_old along ws.dq: the first that `accept`s the new
  // error (F, within tolerance) is kept. Returns the scale taken, or 0 with q restored.
  template <class Accept>
  double line_search(double& next, bool& next_within, Accept&& accept) {
    for (auto d : chain.dofs) ws.q_old[static_cast<std::size_t>(d.value)] = q[static_cast<std::size_t>(d.value)];
    double scale = 1.0;
    for (int h = 0; h <= opt.max_halvings; ++h, scale *= 0.5) {
      for (std::size_t k = 0; k < n; ++k) {
        const auto d = static_cast<std::size_t>(chain.dofs[k].value);
        q[d] = ws.q_old[d] + scale * ws.dq[k];
      }
      update();
      next = error_sq();
      next_within = within_tolerance();
      if (accept(next, next_within)) return scale;
    }
    for (auto d : chain.dofs) q[static_cast<std::size_t>(d.value)] = ws.q_old[static_cast<std::size_t>(d.value)];
    update();
    return 0.0;
  }

  [[nodiscard]] static bool no_increase(double next, double err) { return next <= err * (1.0 + 1e-12) + 1e-24; }

  // The thesis's test: stop once every active effector is within tolerance (with the secondary
  // task, after up to secondary_iterations further steps that keep them so); unconverged when the
  // RMS error changes by less than min_error_change_m or no halving lowers it (stalled).
  void run_to_tolerance(ChainReport& r) {
    const bool secondary = thorax_rot != nullptr;
    double err = error_sq();
    bool within = within_tolerance();
    if (within && !secondary) {
      r.converged = true;
      r.criterion = StopCriterion::tolerance;
      return;
    }
    StopCriterion why = StopCriterion::iterations;
    int extra = 0;
    for (int it = 0; it < common.max_iterations; ++it) {
      r.iterations = it + 1;
      const double sec = compute_step(secondary);
      // With the secondary task, a step that keeps every effector within tolerance is taken as it is.
      double next = err;
      bool next_within = within;
      const double scale = line_search(next, next_within, [&](double f, bool fw) {
        return no_increase(f, err) || (secondary && within && fw);
      });
      if (scale == 0.0) {  // no descent along this step: a local minimum of the error
        why = StopCriterion::stalled;
        break;
      }
      const double change = std::abs(std::sqrt(err / weight_sum) - std::sqrt(next / weight_sum));
      err = next;
      within = next_within;
      if (within) {
        if (!secondary || scale * sec < opt.secondary_tolerance_rad || ++extra > opt.secondary_iterations) break;
      } else if (change < opt.min_error_change_m) {
        why = StopCriterion::stalled;
        break;
      }
    }
    r.converged = within;
    r.criterion = within ? StopCriterion::tolerance : why;
  }

  // Optimality: steps on F alone until its gradient (≤ γ), the step (≤ δ) or the relative decrease
  // of F (≤ ε) vanishes; a step that no halving makes lower F has stalled. Then, with the secondary
  // task, up to secondary_iterations steps that pursue it (its null-space part plus the effectors'
  // correction), each kept while the RMS effector error stays within secondary_slack_m of the
  // optimum's, stopping once the task's part of a step falls below secondary_tolerance_rad. The
  // criterion is the optimum's.
  void run_to_optimum(ChainReport& r) {
    double err = error_sq();
    r.criterion = StopCriterion::iterations;
    int it = 0;
    while (it < common.max_iterations) {
      (void)compute_step(false);
      if (gradient_norm() <= common.gradient_tolerance) {
        r.criterion = StopCriterion::gradient;
        break;
      }
      r.iterations = ++it;
      double next = err;
      bool next_within = false;
      const double scale = line_search(next, next_within, [&](double f, bool) { return no_increase(f, err); });
      double step = 0.0;
      for (std::size_t k = 0; k < n; ++k) step = std::max(step, std::abs(ws.dq[k]));
      if (scale == 0.0) {
        // No halving lowered F: at the optimum when even the shortest step tried was below δ (F
        // is flat there to rounding, as the whole-body solve counts a rejected step), else stalled.
        r.criterion = std::ldexp(step, -opt.max_halvings) <= common.step_tolerance_rad ? StopCriterion::step
                                                                                        : StopCriterion::stalled;
        break;
      }
      step *= scale;
      const double before = err;
      err = next;
      if (step <= common.step_tolerance_rad) {
        r.criterion = StopCriterion::step;
        break;
      }
      if (before - err <= (opt.transpose ? common.linear_cost_tolerance : common.cost_tolerance) * before) {
        r.criterion = StopCriterion::cost;
        break;
      }
    }
    r.converged = converged(r.criterion);
    if (!thorax_rot || !r.converged) return;
    // F = W rms² with W the effectors' weights times w_p: the RMS may grow by secondary_slack_m.
    const double w_total = weight_sum * common.position_weight;
    const double slack_rms = std::sqrt(err / w_total) + opt.secondary_slack_m;
    const double ceiling = w_total * slack_rms * slack_rms;
    for (int extra = 0; extra < opt.secondary_iterations && it < common.max_iterations; ++extra) {
      const double sec = compute_step(true);
      r.iterations = ++it;
      double next = err;
      bool next_within = false;
      const double scale = line_search(next, next_within, [&](double f, bool) { return f <= ceiling; });
      if (scale == 0.0) break;
      err = next;
      if (scale * sec < opt.secondary_tolerance_rad) break;
    }
  }
};

}  // namespace

ChainReport solve_dls(const model::Skeleton& s, const anatomy::DofModel& dm, const Chain& chain,
                      std::span<const Target> targets, const ParentFrame& parent, std::span<double> q,
                      const SolverOptions& common, const DlsOptions& options, DlsWorkspace& ws,
                      const RhythmTask* rhythm, const Eigen::Matrix3d* thorax_world) {
  if (targets.size() != chain.effectors.size())
    throw std::invalid_argument("solve_dls: " + std::to_string(targets.size()) + " targets for " +
                                std::to_string(chain.effectors.size()) + " end effectors");
  if (q.size() != dm.size()) throw std::invalid_argument("solve_dls: q has the wrong size");
  if (ws.frames.joint_rotation.size() != s.joint_count() || ws.w.size() != dm.size() || !ws.eigen)
    throw std::invalid_argument("solve_dls: workspace was sized for another model");
  if (!(options.max_step_rad > 0.0) || !(options.max_error_m > 0.0) || !(options.damping_threshold > 0.0) ||
      options.damping_max < 0.0)
    throw std::invalid_argument("solve_dls: step limits and the damping threshold must be positive");
  Dls solver{s, dm, chain, targets, parent, q, common, options, ws, rhythm, thorax_world};
  return solver.run();
}

}  // namespace rameno::ik
