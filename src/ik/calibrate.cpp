#include "rameno/ik/calibrate.hpp"

#include "rameno/mocap/name_match.hpp"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <stdexcept>

#include "rameno/anatomy/defaults.hpp"
#include "rameno/anatomy/isb_frames.hpp"
#include "rameno/anatomy/joint_frame.hpp"
#include "rameno/anatomy/joint_model.hpp"
#include "rameno/anatomy/shoulder.hpp"
#include "rameno/ik/plan.hpp"
#include "rameno/ik/problem.hpp"
#include "rameno/math/fit.hpp"
#include "rameno/mocap/placement.hpp"
#include "rameno/model/geometry.hpp"
#include "rameno/model/pose.hpp"

namespace rameno::ik {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---- scaled geometry ------------------------------------------------------------------------

// Scales the base: the root about the model origin, every segment about its joint's centre by its
// factor; each child's centre keeps its offset from the parent scaled by the parent's factor.
// Per joint, one factor per model axis (x, y, z at rest): a segment is scaled along each axis.
model::SkeletonGeometry scaled_geometry(const model::Skeleton& base, const std::vector<Eigen::Vector3d>& f) {
  model::SkeletonGeometry g = model::geometry_of(base);
  const auto& joints = base.joints();
  for (std::size_t j = 0; j < joints.size(); ++j) {
    if (!joints[j].parent) {
      g.centers[j] = f[j].cwiseProduct(joints[j].center);
    } else {
      const auto p = static_cast<std::size_t>(joints[j].parent->value);
      g.centers[j] = g.centers[p] + f[p].cwiseProduct(joints[j].center - joints[p].center);
    }
  }
  for (std::size_t i = 0; i < base.sites().size(); ++i) {
    const auto j = static_cast<std::size_t>(base.sites()[i].joint.value);
    g.site_positions[i] = g.centers[j] + f[j].cwiseProduct(base.sites()[i].position - joints[j].center);
  }
  for (std::size_t i = 0; i < base.segments().size(); ++i) {
    const auto j = static_cast<std::size_t>(base.segments()[i].joint.value);
    g.centers_of_mass[i] = g.centers[j] + f[j].cwiseProduct(base.segments()[i].center_of_mass - joints[j].center);
    g.masses[i] = base.segments()[i].mass * f[j].prod();
  }
  return g;
}

// ---- markers --------------------------------------------------------------------------------

// A trial marker bound for calibration: the library's binding (mocap::BoundMarker: trial column,
// set entry, weight, role) and what calibration adds because it binds against a base model that
// may lack the Sites it creates: the Site by name (its id differs between the base, the model being
// calibrated and the subject, and a Site still to be created has none), the joint carrying it, and
// whether calibration places it.
struct CalibrationMarker {
  mocap::BoundMarker binding;   // site: the base's Site (invalid unless in_base); label: the set entry's name
  std::string site;             // Site name
  model::JointId joint;         // carrying joint (base skeleton ids)
  bool in_base = false;         // the base model has the Site
  bool place = false;           // calibration moves or creates the Site
  bool landmark = false;        // placed as an anatomical landmark (after the functional fits)
};

std::optional<std::size_t> trial_column(const mocap::MarkerSet& set, std::size_t e, const mocap::MarkerTrial& t) {
  return set.column_in(e, t.marker_names);
}

std::optional<model::JointId> segment_joint(const model::Skeleton& s, const std::string& name) {
  if (auto seg = s.find_segment(name)) return s.segment(*seg).joint;
  return s.find_joint(name);
}

std::vector<CalibrationMarker> bind(const model::Skeleton& base, const mocap::MarkerSet& set,
                                    const mocap::MarkerTrial& trial, std::vector<std::string>& warnings,
                                    bool place_landmarks) {
  std::vector<CalibrationMarker> out;
  std::string absent;  // set entries the trial lacks, reported in one warning
  for (std::size_t e = 0; e < set.markers.size(); ++e) {
    const auto& spec = set.markers[e];
    const auto col = trial_column(set, e, trial);
    if (!col) {
      absent += (absent.empty() ? "" : ", ") + spec.name;
      continue;
    }
    CalibrationMarker b;
    b.binding = mocap::bind_marker(set, e, trial, *col);
    b.binding.label = spec.name;  // end effectors named by the entry, as the report names the markers
    b.site = spec.site;
    if (const auto site = base.find_site(spec.site)) {
      b.binding.site = *site;
      b.in_base = true;
      b.joint = base.site(*site).joint;
      if (spec.segment) {
        const auto j = segment_joint(base, *spec.segment);
        if (!j || *j != b.joint)
          warnings.push_back("marker \"" + spec.name + "\": the model's Site " + spec.site + " is carried by " +
                             base.joint(b.joint).name + ", not by \"" + *spec.segment + "\"; the model's is used");
      }
      b.place = spec.place.value_or(place_landmarks || !spec.landmark.value_or(false));
      b.landmark = b.place && !spec.place && spec.landmark.value_or(false);
    } else if (spec.segment) {
      const auto j = segment_joint(base, *spec.segment);
      if (!j)
        throw std::invalid_argument("calibrate: marker \"" + spec.name + "\" of " + set.source_path + " is on segment \"" +
                                    *spec.segment + "\", which is neither a segment nor a joint of the model");
      b.joint = *j;
      b.place = true;
      if (spec.place && !*spec.place)
        warnings.push_back("marker \"" + spec.name + "\": \"place\": false, but the model has no Site " + spec.site +
                           "; it is created where the static trial measured it");
    } else {
      warnings.push_back("marker \"" + spec.name + "\": the model has no Site " + spec.site +
                         " and the set gives no \"segment\" to create it on; the marker is not used");
      continue;
    }
    out.push_back(std::move(b));
  }
  if (!absent.empty()) warnings.push_back("markers of the set not in " + trial.source_path + ": " + absent);
  // Trial markers no entry names (a pointer's markers excepted): said once, so a misspelt name shows.
  std::string unknown;
  for (std::size_t i = 0; i < trial.marker_count(); ++i) {
    bool used = std::any_of(out.begin(), out.end(), [&](const CalibrationMarker& b) { return b.binding.marker == i; });
    for (std::size_t e = 0; e < set.markers.size() && !used; ++e) used = set.column_in(e, trial.marker_names) == i;
    for (const auto& p : set.probes)
      used = used || std::find(p.markers.begin(), p.markers.end(), trial.marker_names[i]) != p.markers.end();
    // The set's "unmatched" markers are known to be unused.
    const std::string_view bare = mocap::without_subject_prefix(trial.marker_names[i]);
    for (const auto& u : set.unmatched) used = used || u == trial.marker_names[i] || u == bare;
    if (!used) unknown += (unknown.empty() ? "" : ", ") + trial.marker_names[i];
  }
  if (!unknown.empty()) warnings.push_back("markers of " + trial.source_path + " that the set does not name (not used): " + unknown);
  return out;
}

// ---- solving frames -------------------------------------------------------------------------

struct CalibrationSolver {
  const model::Skeleton& s;
  anatomy::DofModel dofs;
  Plan plan;
  std::vector<std::size_t> bound_of;  // plan marker -> index into the CalibrationMarker list

  // Binds the markers to the Sites of `sk` (the base, the model being calibrated or the subject).
  CalibrationSolver(const model::Skeleton& sk, anatomy::DofModel dm, const std::vector<CalibrationMarker>& bound,
         const mocap::MarkerTrial& trial, bool all_markers, std::vector<std::string>* warnings,
         const std::vector<bool>* exclude = nullptr)
      : s(sk), dofs(std::move(dm)) {
    std::vector<BoundMarker> bindings;
    std::size_t roots = 0;
    for (std::size_t i = 0; i < bound.size(); ++i) {
      const auto site = s.find_site(bound[i].site);
      if (!site || bound[i].binding.weight <= 0.0) continue;
      if (!all_markers && !bound[i].in_base) continue;
      if (exclude && (*exclude)[i]) continue;
      BoundMarker b = bound[i].binding;
      b.site = *site;
      roots += b.root ? 1 : 0;
      bindings.push_back(b);
      bound_of.push_back(i);
    }
    if (bindings.size() < 3)
      throw std::invalid_argument("calibrate: fewer than three markers of the static trial have a Site in the model");
    if (roots < 3) {
      // The root markers are technical (no Site yet) or too few: place the root on every marker the
      // model has a Site for, at the rest pose; the chains then take the posture.
      if (warnings)
        warnings->push_back("fewer than three root markers have a Site in the model; the root is placed on every "
                            "marker that has one");
      for (auto& b : bindings) b.root = true;
    }
    const auto specs = plan_chains(s, dofs, bindings);
    plan = make_plan(s, dofs, bindings, specs, PlacementMethod::rigid, trial.marker_names);
  }

  // Solves the frames in order (each from the previous solution) and calls f(frame, fk) for each
  // frame whose root could be placed.
  template <class F>
  std::size_t run(const mocap::MarkerTrial& trial, const std::vector<std::size_t>& frames, const CalibrationOptions& o,
                  F&& f) {
    TrialSolveOptions opt;
    opt.common = o.common;
    opt.ccd = o.ccd;
    FrameWorkspace ws(s, dofs, plan);
    std::vector<double> q(dofs.size(), 0.0);
    std::size_t used = 0;
    for (const std::size_t fr : frames) {
      const FrameResult r = solve_frame(s, dofs, plan, trial, fr, q, opt, ws);
      if (!r.placed) {
        std::fill(q.begin(), q.end(), 0.0);
        continue;
      }
      f(fr, ws.fk);
      ++used;
    }
    return used;
  }
};

std::vector<std::size_t> sample(std::vector<std::size_t> frames, std::size_t max) {
  if (max == 0 || frames.size() <= max) return frames;
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < max; ++k)
    out.push_back(frames[(k * (frames.size() - 1)) / (max - 1 > 0 ? max - 1 : 1)]);
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<std::size_t> select_frames(const mocap::MarkerTrial& t, const std::optional<FrameSelection>& sel) {
  if (sel) return sel->pick(t);
  std::vector<std::size_t> all(t.frame_count());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  return all;
}

struct Residuals {
  std::vector<double> sum2, max;
  std::vector<std::size_t> n;
  explicit Residuals(std::size_t k) : sum2(k, 0.0), max(k, 0.0), n(k, 0) {}
};

// Per calibration marker: RMS and max distance of the marker from its Site over the frames.
Residuals residuals(CalibrationSolver& solver, const std::vector<CalibrationMarker>& bound, const mocap::MarkerTrial& trial,
                    const std::vector<std::size_t>& frames, const CalibrationOptions& opt) {
  Residuals r(bound.size());
  solver.run(trial, frames, opt, [&](std::size_t f, const model::KinematicsWorkspace& fk) {
    for (std::size_t b = 0; b < solver.plan.markers.size(); ++b) {
      const Eigen::Vector3d& m = trial.at(f, solver.plan.markers[b].marker);
      if (!m.allFinite()) continue;
      const double e = (fk.site_position[static_cast<std::size_t>(solver.plan.markers[b].site.value)] - m).norm();
      const std::size_t i = solver.bound_of[b];
      r.sum2[i] += e * e;
      r.max[i] = std::max(r.max[i], e);
      ++r.n[i];
    }
  });
  return r;
}

}  // namespace

anatomy::DofModel default_calibration_dofs(const model::Skeleton& skel) {
  return anatomy::build_joint_model(skel, anatomy::default_joint_model_set(skel)).dofs;
}

namespace {

// ---- the steps of calibrate() ---------------------------------------------------------------

// What the steps share: the inputs, the markers bound and the static frames picked, and the
// geometry being calibrated with the skeleton built from it.
struct Calibration {
  const model::Skeleton& base;
  const mocap::MarkerSet& set;
  const mocap::MarkerTrial& trial;
  const CalibrationOptions& o;
  CalibrationResult& res;
  std::vector<CalibrationMarker> bound;
  std::vector<std::size_t> frames;  // static frames
  model::HumanoidInfo info;         // the subject's
  model::SkeletonGeometry geo;      // as calibrated so far
  model::Skeleton current;          // built from geo
  model::SkeletonGeometry scaled;   // geo as scaling (1-2) left it
  bool landmarks = false;           // place_sites places the anatomical landmarks too

  Calibration(const model::Skeleton& b, const mocap::MarkerSet& s, const mocap::MarkerTrial& t,
              const CalibrationOptions& opt, CalibrationResult& r)
      : base(b), set(s), trial(t), o(opt), res(r), bound(bind(b, s, t, r.warnings, opt.place_landmarks)),
        frames(sample(select_frames(t, opt.frames), opt.max_static_frames)), info(b.info()), geo(model::geometry_of(b)),
        current(b) {
    if (frames.empty())
      throw std::invalid_argument("calibrate: the frame selection picks no frame of " + trial.source_path);
    res.static_frames = frames.size();
  }

  [[nodiscard]] anatomy::DofModel dofs(const model::Skeleton& s) const {
    return o.dof_model ? o.dof_model(s) : default_calibration_dofs(s);
  }
  void rebuild() { current = model::with_geometry(base, geo, info); }
};

// A scaling pair's end: a bound marker (measured; the model's Site) or a joint centre.
struct End {
  std::optional<std::size_t> bound;  // index into Calibration::bound
  std::optional<model::JointId> joint;
};

// The set's scaling rules as the static trial measures them.
struct Scaling {
  std::vector<std::array<int, 3>> rule_of;  // per joint and axis: the rule that scales it, -1 = none
  std::array<int, 3> default_rule{-1, -1, -1};  // per axis: the "*" rule
  std::vector<std::vector<std::pair<End, End>>> pairs;  // per rule: the pairs the trial measures
  std::vector<std::vector<std::size_t>> pair_index;     // per rule: those pairs' index in the rule
  std::vector<double> factor;                           // per rule
  /// Per rule: the axes along which it scales some joint (those of its "axes" that a later rule
  /// does not take over for all of its joints); its factor is measured along these.
  std::vector<std::string> effective_axes;
  std::vector<ScaleReport> reports;                     // per rule

  [[nodiscard]] std::vector<Eigen::Vector3d> joint_factors() const {
    std::vector<Eigen::Vector3d> f(rule_of.size(), Eigen::Vector3d::Ones());
    for (std::size_t j = 0; j < rule_of.size(); ++j)
      for (int a = 0; a < 3; ++a)
        if (const int r = rule_of[j][static_cast<std::size_t>(a)]; r >= 0) f[j][a] = factor[static_cast<std::size_t>(r)];
    return f;
  }
};

// Scaling rules -> per-joint rule index.
void assign_rules(const Calibration& c, Scaling& sc) {
  const auto& rules = c.set.scaling;
  sc.rule_of.assign(c.base.joint_count(), {-1, -1, -1});
  for (std::size_t r = 0; r < rules.size(); ++r) {
    for (const auto& name : rules[r].joints) {
      if (name == "*") {
        for (const char a : rules[r].axes) sc.default_rule[static_cast<std::size_t>(a - 'x')] = static_cast<int>(r);
        continue;
      }
      const auto j = c.base.find_joint(name);
      if (!j)
        throw std::invalid_argument("calibrate: scaling rule \"" + rules[r].name + "\" of " + c.set.source_path +
                                    " names joint \"" + name + "\", which the model lacks");
      for (const char a : rules[r].axes)
        sc.rule_of[static_cast<std::size_t>(j->value)][static_cast<std::size_t>(a - 'x')] = static_cast<int>(r);
    }
  }
  for (auto& axes : sc.rule_of)
    for (std::size_t a = 0; a < 3; ++a)
      if (axes[a] < 0) axes[a] = sc.default_rule[a];
}

// The end `name` of a pair of rule r; none for a marker the static trial lacks.
std::optional<End> scaling_end(const Calibration& c, std::size_t r, const std::string& name) {
  const auto& rule = c.set.scaling[r];
  End e;
  if (const auto jn = mocap::scaling_joint(name)) {
    e.joint = c.base.find_joint(*jn);
    if (!e.joint)
      throw std::invalid_argument("calibrate: scaling rule \"" + rule.name + "\" of " + c.set.source_path +
                                  " measures from joint \"" + std::string(*jn) + "\", which the model lacks");
    return e;
  }
  const auto entry = c.set.find_by_marker(name);
  for (std::size_t b = 0; b < c.bound.size(); ++b)
    if (entry && c.bound[b].binding.set_index == *entry) e.bound = b;
  if (!e.bound) return std::nullopt;
  if (!c.bound[*e.bound].in_base)
    throw std::invalid_argument("calibrate: scaling rule \"" + rule.name + "\" of " + c.set.source_path +
                                " measures from marker \"" + name +
                                "\", which has no Site in the model (a technical marker cannot scale)");
  return e;
}

// A pair with a marker the static trial lacks is left out; a rule left without pairs is not
// measured and its joints take the factor of the "*" rule (or 1).
void find_pairs(Calibration& c, Scaling& sc) {
  const auto& rules = c.set.scaling;
  sc.pairs.resize(rules.size());
  sc.pair_index.resize(rules.size());
  for (std::size_t r = 0; r < rules.size(); ++r) {
    for (std::size_t pi = 0; pi < rules[r].pairs.size(); ++pi) {
      const auto& p = rules[r].pairs[pi];
      const auto a = scaling_end(c, r, p.a), b = scaling_end(c, r, p.b);
      if (!a || !b) continue;
      sc.pairs[r].push_back({*a, *b});
      sc.pair_index[r].push_back(pi);
    }
    if (sc.pairs[r].empty() && c.o.scale) {
      const int d = sc.default_rule[static_cast<std::size_t>(rules[r].axes[0] - 'x')];
      std::string instead = "its joints are not scaled";
      if (d >= 0 && static_cast<int>(r) != d)
        instead = "its joints take the factor of rule \"" + rules[static_cast<std::size_t>(d)].name + "\"";
      c.res.warnings.push_back("scaling rule \"" + rules[r].name + "\": the static trial lacks its markers; " +
                               instead);
      for (auto& axes : sc.rule_of)
        for (std::size_t a = 0; a < 3; ++a)
          if (axes[a] == static_cast<int>(r)) axes[a] = static_cast<int>(r) == sc.default_rule[a] ? -1 : sc.default_rule[a];
    }
  }
}

Scaling scaling_rules(Calibration& c) {
  Scaling sc;
  assign_rules(c, sc);
  find_pairs(c, sc);
  if (c.set.scaling.empty() && c.o.scale)
    c.res.warnings.push_back("the marker set " + c.set.source_path +
                             " has no \"scaling\" rules; the model is not scaled");
  sc.factor.assign(c.set.scaling.size(), 1.0);
  sc.reports.resize(c.set.scaling.size());
  sc.effective_axes.assign(c.set.scaling.size(), std::string());
  for (std::size_t r = 0; r < c.set.scaling.size(); ++r) {
    for (std::size_t a = 0; a < 3; ++a)
      if (std::any_of(sc.rule_of.begin(), sc.rule_of.end(), [&](const auto& axes) { return axes[a] == static_cast<int>(r); }))
        sc.effective_axes[r] += static_cast<char>('x' + a);
    if (sc.effective_axes[r].empty()) sc.effective_axes[r] = c.set.scaling[r].axes;  // scales nothing; measured as declared
  }
  return sc;
}

// Per rule and pair: the sum of the pair's measured lengths over the static frames, and how many.
struct PairLengths {
  std::vector<std::vector<double>> sum;
  std::vector<std::vector<std::size_t>> count;
};

// 1. Posture: the static frames solved with the current model; a joint end is where it puts it.
PairLengths measure_pairs(const Calibration& c, const Scaling& sc) {
  CalibrationSolver solver(c.current, c.dofs(c.current), c.bound, c.trial, false, nullptr);
  PairLengths len;
  len.sum.resize(sc.pairs.size());
  len.count.resize(sc.pairs.size());
  for (std::size_t r = 0; r < sc.pairs.size(); ++r) {
    len.sum[r].assign(sc.pairs[r].size(), 0.0);
    len.count[r].assign(sc.pairs[r].size(), 0);
  }
  solver.run(c.trial, c.frames, c.o, [&](std::size_t f, const model::KinematicsWorkspace& fk) {
    auto at = [&](const End& e) -> Eigen::Vector3d {
      if (e.joint) return fk.joint_position[static_cast<std::size_t>(e.joint->value)];
      return c.trial.at(f, c.bound[*e.bound].binding.marker);
    };
    for (std::size_t r = 0; r < sc.pairs.size(); ++r)
      for (std::size_t p = 0; p < sc.pairs[r].size(); ++p) {
        const Eigen::Vector3d a = at(sc.pairs[r][p].first), b = at(sc.pairs[r][p].second);
        if (!a.allFinite() || !b.allFinite()) continue;
        len.sum[r][p] += (a - b).norm();
        ++len.count[r][p];
      }
  });
  return len;
}

// 2. Scale: each rule's factor by the mean ratio of its measured to its current lengths. Returns
// the largest change of a factor (relative).
double update_factors(const Calibration& c, Scaling& sc, const PairLengths& len) {
  auto model_pos = [&](const model::Skeleton& s, const End& e) -> Eigen::Vector3d {
    if (e.joint) return s.joint(*e.joint).center;
    return s.site(s.site_id(c.bound[*e.bound].site)).position;
  };
  double change = 0.0;
  for (std::size_t r = 0; r < sc.pairs.size(); ++r) {
    double ratio = 0.0, weight = 0.0;
    std::size_t used = 0;
    sc.reports[r].pairs.clear();
    for (std::size_t p = 0; p < sc.pairs[r].size(); ++p) {
      const auto& [ea, eb] = sc.pairs[r][p];
      ScalePairReport pr;
      pr.a = c.set.scaling[r].pairs[sc.pair_index[r][p]].a;
      pr.b = c.set.scaling[r].pairs[sc.pair_index[r][p]].b;
      pr.frames = len.count[r][p];
      pr.model_m = (model_pos(c.base, ea) - model_pos(c.base, eb)).norm();
      const Eigen::Vector3d d = model_pos(c.current, ea) - model_pos(c.current, eb);
      // The part of the pair's model distance along the rule's axes and the part across them: the
      // factor k on the former that makes the distance the measured one, sqrt(L² − across²) / along.
      double along2 = 0.0;
      for (const char a : sc.effective_axes[r]) along2 += d[a - 'x'] * d[a - 'x'];
      const double across2 = d.squaredNorm() - along2;
      // Each pair weighs by the share of its length along the axes; a pair mostly across them says
      // little about the factor (and would divide by a small number), so below a quarter it is left out.
      const double share = d.squaredNorm() > 1e-12 ? along2 / d.squaredNorm() : 0.0;
      if (len.count[r][p] > 0 && share >= 0.25) {
        pr.measured_m = len.sum[r][p] / static_cast<double>(len.count[r][p]);
        ratio += share * std::sqrt(std::max(pr.measured_m * pr.measured_m - across2, 0.25 * along2)) / std::sqrt(along2);
        weight += share;
        ++used;
      } else if (len.count[r][p] > 0) {
        pr.measured_m = len.sum[r][p] / static_cast<double>(len.count[r][p]);
      } else {
        pr.measured_m = kNaN;
      }
      sc.reports[r].pairs.push_back(pr);
    }
    if (sc.pairs[r].empty()) continue;
    if (used == 0)
      throw std::invalid_argument("calibrate: scaling rule \"" + c.set.scaling[r].name +
                                  "\": no pair was measured in any static frame" +
                                  (c.set.scaling[r].axes == "xyz"
                                       ? std::string()
                                       : ", or none lies at least half along its axes (" + c.set.scaling[r].axes + ")"));
    ratio /= weight;
    change = std::max(change, std::abs(ratio - 1.0));
    sc.factor[r] *= ratio;
  }
  return change;
}

// 1-2. Posture, then scale, until the factors settle.
void scale(Calibration& c, Scaling& sc) {
  for (int it = 0; it < c.o.scaling_iterations; ++it) {
    const double change = update_factors(c, sc, measure_pairs(c, sc));
    c.geo = scaled_geometry(c.base, sc.joint_factors());
    c.rebuild();
    c.res.scaling_iterations = it + 1;
    if (change < 1e-5) break;
  }
}

std::vector<ScaleReport> scale_reports(const Calibration& c, const Scaling& sc) {
  std::vector<ScaleReport> reports = sc.reports;
  for (std::size_t r = 0; r < c.set.scaling.size(); ++r) {
    reports[r].rule = c.set.scaling[r].name;
    reports[r].joints = c.set.scaling[r].joints;
    reports[r].factor = sc.factor[r];
    reports[r].axes = c.set.scaling[r].axes;
    reports[r].covers = static_cast<std::size_t>(std::count_if(sc.rule_of.begin(), sc.rule_of.end(), [&](const auto& axes) {
      return std::find(axes.begin(), axes.end(), static_cast<int>(r)) != axes.end();
    }));
  }
  return reports;
}

// 3. Marker placement: the mean of the measured positions in the carrying segment's rest frame, on
// the posture of the markers the model has Sites for (all_markers: the placed ones too, else only
// those of the base). Sites the base lacks are created; `current` is rebuilt with them.
void place_sites(Calibration& c, std::vector<SitePlacement>* out, bool all_markers) {
  const auto& bound = c.bound;
  CalibrationSolver solver(c.current, c.dofs(c.current), bound, c.trial, all_markers, nullptr);
  std::vector<std::vector<Eigen::Vector3d>> samples(bound.size());
  solver.run(c.trial, c.frames, c.o, [&](std::size_t f, const model::KinematicsWorkspace& fk) {
    for (std::size_t b = 0; b < bound.size(); ++b) {
      if (!bound[b].place || (bound[b].landmark && !c.landmarks)) continue;
      const Eigen::Vector3d& m = c.trial.at(f, bound[b].binding.marker);
      if (!m.allFinite()) continue;
      const auto j = static_cast<std::size_t>(bound[b].joint.value);
      const Eigen::Vector3d& center = c.current.joints()[j].center;
      samples[b].push_back(center + fk.joint_rotation[j].transpose() * (m - fk.joint_position[j]));
    }
  });
  std::vector<model::Site> extra;
  for (std::size_t b = 0; b < bound.size(); ++b) {
    if (!bound[b].place || (bound[b].landmark && !c.landmarks)) continue;
    if (samples[b].empty()) {
      if (!all_markers && bound[b].landmark == c.landmarks)  // said once: on the first placement of its kind
        c.res.warnings.push_back("marker \"" + bound[b].binding.entry_name +
                                 "\" is missing in every static frame; its Site is not placed");
      if (!bound[b].in_base) continue;
    }
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& p : samples[b]) mean += p;
    double spread = 0.0;
    if (!samples[b].empty()) {
      mean /= static_cast<double>(samples[b].size());
      for (const auto& p : samples[b]) spread += (p - mean).squaredNorm();
      spread = std::sqrt(spread / static_cast<double>(samples[b].size()));
    }
    SitePlacement sp;
    sp.site = bound[b].site;
    sp.marker = bound[b].binding.entry_name;
    sp.joint = c.base.joint(bound[b].joint).name;
    sp.created = !bound[b].in_base;
    sp.spread_m = spread;
    if (bound[b].in_base) {
      const auto id = static_cast<std::size_t>(c.base.site_id(bound[b].site).value);
      sp.scaled = c.scaled.site_positions[id];
      if (!samples[b].empty()) c.geo.site_positions[id] = mean;
      sp.placed = c.geo.site_positions[id];
    } else {
      model::Site site;
      site.name = bound[b].site;
      site.joint = bound[b].joint;
      site.position = mean;
      extra.push_back(site);
      sp.scaled = sp.placed = mean;
    }
    if (out) out->push_back(sp);
  }
  c.geo.extra_sites = std::move(extra);
  c.rebuild();
}

// Placed Sites change the posture the IK finds once they are tracked too (a technical root
// marker changes the root placement): place again on the posture every marker gives, until the
// Sites settle.
// first: the posture from the markers of the base model only, then from every placed marker until
// the Sites settle; else (again, after the rest girdle) the second part only.
void place_markers(Calibration& c, bool first = true) {
  auto& sites = c.res.sites;
  if (first) place_sites(c, &sites, false);
  for (int it = 0; it < 4; ++it) {
    std::vector<SitePlacement> again;
    place_sites(c, &again, true);
    double moved = 0.0;
    for (std::size_t i = 0; i < again.size() && i < sites.size(); ++i) {
      moved = std::max(moved, (again[i].placed - sites[i].placed).norm());
      sites[i].placed = again[i].placed;
      sites[i].spread_m = again[i].spread_m;
    }
    if (moved < 1e-4) break;
  }
}

// A functional trial's joint, the proximal joint whose rest frame the centre is fitted in, and the
// markers of the trial that pose them.
// ---- the subject's own rest girdle ----------------------------------------------------------

// The shoulders of the skeleton: per side the *_sternoclavicular joint, its child
// *_acromioclavicular and that one's child *_shoulder (when the skeleton has it).
std::vector<std::vector<model::JointId>> shoulders(const model::Skeleton& s) {
  std::vector<std::vector<model::JointId>> out;
  for (const char* side : {"r_", "l_"}) {
    const auto sc = s.find_joint(std::string(side) + "sternoclavicular");
    const auto ac = s.find_joint(std::string(side) + "acromioclavicular");
    if (!sc || !ac || s.joint(*ac).parent != *sc || !s.joint(*sc).parent) continue;
    std::vector<model::JointId> chain{*sc, *ac};
    if (const auto gh = s.find_joint(std::string(side) + "shoulder"); gh && s.joint(*gh).parent == *ac) chain.push_back(*gh);
    out.push_back(chain);
  }
  return out;
}

// The subject's own rest shoulder: the static posture of the sternoclavicular, acromioclavicular
// and glenohumeral joints — the mean over the static frames of each one's rotation in its parent —
// recorded in the subject model's Humanoid info (kRestPostureInfo + joint name = "x y z angle",
// axis and radians as an SFRotation). The geometry keeps the model's anatomical zero; the rhythm
// counts its changes from this posture (ik::RhythmTask::for_skeleton), so that the subject's
// clavicle, scapula and arm as the static trial had them are the girdle's rest.
//
// The posture is the one `rameno solve` itself finds on the static frames — the whole-body least
// squares of the recommended protocol, every marker tracked, no rhythm, on the model being
// calibrated with its default joint model — so that a solve can reach it: the calibration's own
// chain-by-chain posture may turn the girdle beyond what the joint model's ranges let the solve
// reproduce (tested: CalibrateSubject.ASolveReproducesTheRecordedRestOnTheStaticTrial).
void rest_girdle(Calibration& c) {
  auto chains = shoulders(c.current);
  std::erase_if(chains, [&](const std::vector<model::JointId>& chain) {
    std::size_t on_scapula = 0;
    for (const auto& b : c.bound) {
      if (b.joint != chain[1] || b.binding.weight <= 0.0) continue;
      const bool seen = std::any_of(c.frames.begin(), c.frames.end(),
                                    [&](std::size_t f) { return c.trial.at(f, b.binding.marker).allFinite(); });
      on_scapula += seen ? 1 : 0;
    }
    return on_scapula < 3;
  });
  if (chains.empty()) return;
  mocap::MarkerTrial still = c.trial;  // the sampled static frames only
  still.resize(c.frames.size(), c.trial.marker_count());
  still.marker_names = c.trial.marker_names;
  for (std::size_t k = 0; k < c.frames.size(); ++k) {
    still.frame_numbers[k] = c.trial.frame_numbers[c.frames[k]];
    still.times[k] = c.trial.times[c.frames[k]];
    for (std::size_t m = 0; m < c.trial.marker_count(); ++m) still.at(k, m) = c.trial.at(c.frames[k], m);
  }
  still.filled.clear();
  auto problem = make_solve_problem(c.current, c.set, std::move(still), anatomy::default_joint_model_set(c.current));
  if (!problem.ok()) {
    c.res.warnings.push_back("the static posture of the shoulder is not recorded as the subject's rest: " +
                             problem.error().message);
    return;
  }
  TrialSolveOptions opt;
  opt.solver = SolverKind::lm;
  opt.start = StartPose::previous;
  opt.ccd.mode = MultiEffector::least_squares;
  const TrialSolution sol = solve_trial(*problem, opt);
  const anatomy::DofModel& dm = problem->dofs();
  const std::size_t n = c.base.joint_count();
  std::vector<Eigen::Vector4d> sum(n, Eigen::Vector4d::Zero());
  std::vector<bool> rest(n, false);
  for (const auto& chain : chains)
    for (const auto j : chain) rest[static_cast<std::size_t>(j.value)] = true;
  std::size_t frames = 0;
  for (std::size_t f = 0; f < sol.frames.size(); ++f) {
    if (!sol.frames[f].placed) continue;
    for (std::size_t j = 0; j < n; ++j) {
      if (!rest[j]) continue;
      Eigen::Vector4d q = dm.joint_rotation(model::JointId{static_cast<std::int32_t>(j)}, sol.q_of(f)).normalized().coeffs();
      if (q.dot(sum[j]) < 0.0) q = -q;
      sum[j] += q;
    }
    ++frames;
  }
  if (frames == 0) return;
  for (std::size_t j = 0; j < n; ++j) {
    if (!rest[j]) continue;
    Eigen::Quaterniond q;
    q.coeffs() = sum[j].normalized();
    const Eigen::AngleAxisd aa(q);
    const std::string& name = c.base.joints()[j].name;
    c.res.rest_girdle.push_back({name, aa.angle() * aa.axis(), frames});
    char buf[128];
    std::snprintf(buf, sizeof buf, "%.9g %.9g %.9g %.9g", aa.axis().x(), aa.axis().y(), aa.axis().z(), aa.angle());
    c.info.info[std::string(kRestPostureInfo) + name] = buf;
  }
  c.rebuild();
}

// ---- the glenohumeral centre from the scapular landmarks ------------------------------------

// A distance for messages, whole millimetres.
std::string mm(double m) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0f mm", m * 1e3);
  return buf;
}

// Farther than this from the scaled estimate, a regressed GH centre is a mislabelled landmark's.
constexpr double kRegressionPlausible_m = 0.04;

// 3c. Where the static trial measures the five landmarks of a scapula that Meskers et al. 1998's
// regression takes (AC, AA, TS, AI, PC), all of them Sites of the scapula placed onto the
// subject's, and no functional trial fits that shoulder: its glenohumeral centre from the
// regression. The placed Sites are the subject's landmarks in the scapula's rest frame, so the
// regression on their rest positions is the subject's centre in that frame, which is model space
// at rest. Returns the largest move of a centre (m).
double regress_shoulders(Calibration& c) {
  static constexpr std::array<const char*, 5> kLandmarks{"acromioclavicular_site", "angulus_acromialis", "trigonum_spinae",
                                                         "angulus_inferior", "processus_coracoideus"};
  double moved = 0.0;
  for (const char* side : {"r_", "l_"}) {
    const std::string prefix(side);
    const auto scapula = c.current.find_joint(prefix + "acromioclavicular");
    const auto gh = c.current.find_joint(prefix + "shoulder");
    if (!scapula || !gh || c.current.joint(*gh).parent != *scapula) continue;
    const std::string& joint = c.current.joint(*gh).name;
    if (std::any_of(c.res.functional.begin(), c.res.functional.end(), [&](const FunctionalReport& f) { return f.joint == joint; }))
      continue;
    std::array<Eigen::Vector3d, 5> at;
    std::vector<std::string> markers;
    for (std::size_t k = 0; k < kLandmarks.size(); ++k) {
      const std::string site = prefix + kLandmarks[k];
      const auto b = std::find_if(c.bound.begin(), c.bound.end(), [&](const CalibrationMarker& m) {
        return m.site == site && m.place &&
               std::any_of(c.frames.begin(), c.frames.end(), [&](std::size_t f) { return c.trial.at(f, m.binding.marker).allFinite(); });
      });
      const auto id = c.current.find_site(site);
      if (b == c.bound.end() || !id || c.current.sites()[static_cast<std::size_t>(id->value)].joint != *scapula) break;
      at[k] = c.current.sites()[static_cast<std::size_t>(id->value)].position;
      markers.push_back(b->binding.entry_name);
    }
    if (markers.size() != kLandmarks.size()) continue;
    std::string named;
    for (const auto& m : markers) named += (named.empty() ? "" : ", ") + m;
    Eigen::Vector3d centre;
    try {
      centre = anatomy::meskers_glenohumeral_centre(at[0], at[1], at[2], at[3], at[4], prefix == "l_");
    } catch (const std::invalid_argument& e) {
      c.res.warnings.push_back("the " + joint + " centre is not regressed from the landmarks " + named + ": " + e.what());
      continue;
    }
    const auto ji = static_cast<std::size_t>(gh->value);
    // GH lies a centimetre or two from an anatomical estimate in most subjects (the regression's
    // 36 scapulae, a functional fit's "beyond anatomical variation" at 5 cm): a regression far
    // beyond that comes from a landmark that is not where its name says.
    if (const double off = (centre - c.scaled.centers[ji]).norm(); off > kRegressionPlausible_m) {
      c.res.warnings.push_back("the " + joint + " centre the regression of Meskers et al. 1998 gives from " + named + " lies " +
                               mm(off) + " from the scaled estimate" +
                               ", beyond anatomical variation; the scaled centre is kept: check those markers' labels and "
                               "placement (PC on the coracoid's tip, AC on the acromioclavicular joint)");
      continue;
    }
    const Eigen::Vector3d old = c.geo.centers[ji];
    c.geo.centers[ji] = centre;
    // A Site at the centre (the model's GH Site) stays there.
    for (std::size_t i = 0; i < c.base.sites().size(); ++i)
      if (c.base.sites()[i].joint == *gh && (c.geo.site_positions[i] - old).norm() < 1e-3) c.geo.site_positions[i] = centre;
    moved = std::max(moved, (centre - old).norm());
    RegressedCentre r{joint, "Meskers et al. 1998", markers, centre, c.scaled.centers[ji]};
    auto same = std::find_if(c.res.regressed.begin(), c.res.regressed.end(), [&](const RegressedCentre& x) { return x.joint == joint; });
    if (same == c.res.regressed.end())
      c.res.regressed.push_back(std::move(r));
    else
      *same = std::move(r);
  }
  if (moved > 0.0) c.rebuild();
  return moved;
}

struct FunctionalSetup {
  model::JointId joint, frame_joint;
  std::vector<CalibrationMarker> bound;  // the set bound to the functional trial
  std::vector<std::size_t> distal;   // markers carried by the joint
  std::vector<bool> in_subtree;      // per marker: carried by the joint's subtree
  bool frame_marked = false;         // a marker poses the frame segment, or one between
  std::vector<std::size_t> cluster;  // markers carried by the frame segment itself
  std::vector<std::size_t> frames;
};

FunctionalSetup functional_setup(Calibration& c, const FunctionalTrial& ft) {
  if (!ft.trial) throw std::invalid_argument("calibrate: a functional trial without data");
  const mocap::MarkerTrial& tr = *ft.trial;
  const model::Skeleton& base = c.base;
  const auto joint = base.find_joint(ft.joint);
  const std::string what = "calibrate: functional trial " + tr.source_path + ": ";
  if (!joint) throw std::invalid_argument(what + "the model has no joint \"" + ft.joint + "\"");
  if (!base.joint(*joint).parent) throw std::invalid_argument(what + "joint \"" + ft.joint + "\" is the root");
  FunctionalSetup fs;
  fs.joint = *joint;
  fs.frame_joint = *base.joint(*joint).parent;
  if (!ft.frame_joint.empty()) {
    const auto fj = base.find_joint(ft.frame_joint);
    if (!fj || !base.is_ancestor(*fj, *joint) || *fj == *joint)
      throw std::invalid_argument(what + "\"" + ft.frame_joint + "\" is not a joint proximal to " + ft.joint);
    fs.frame_joint = *fj;
  }
  std::vector<std::string> w;
  fs.bound = bind(base, c.set, tr, w, c.o.place_landmarks);
  const auto& fbound = fs.bound;
  // The proximal frame is posed by the markers outside the joint's subtree only, so that the
  // centre being fitted does not bias it; it needs markers of its own (or of a segment between).
  fs.in_subtree.assign(fbound.size(), false);
  for (std::size_t b = 0; b < fbound.size(); ++b) {
    if (!c.current.find_site(fbound[b].site)) continue;
    if (fbound[b].joint == *joint) fs.distal.push_back(b);
    fs.in_subtree[b] = base.is_ancestor(*joint, fbound[b].joint);
    if (!fs.in_subtree[b] && base.is_ancestor(fs.frame_joint, fbound[b].joint) && fbound[b].binding.weight > 0.0)
      fs.frame_marked = true;
  }
  if (fs.distal.empty())
    throw std::invalid_argument(what + "no marker of the set is carried by " + ft.joint);
  for (std::size_t b = 0; b < fbound.size(); ++b)
    if (fbound[b].joint == fs.frame_joint && fbound[b].binding.weight > 0.0 && c.current.find_site(fbound[b].site))
      fs.cluster.push_back(b);
  if (!fs.frame_marked)
    c.res.warnings.push_back("functional trial " + tr.source_path + ": no marker is carried by " +
                             base.joint(fs.frame_joint).name + " or a segment between it and " + ft.joint +
                             "; its pose follows the " + ft.joint +
                             " markers and the fitted centre is biased (track the segment, e.g. a scapula cluster)");
  fs.frames = sample(select_frames(tr, ft.frames), c.o.max_functional_frames);
  return fs;
}

// Per distal marker, its positions in the frame joint's rest frame (model space at rest).
using Trajectories = std::vector<std::vector<Eigen::Vector3d>>;

// The frame segment carries three or more markers: its pose per frame is the rigid registration of
// their Sites (a cluster), free of any joint model. `used` counts the frames registered.
Trajectories cluster_trajectories(const Calibration& c, const FunctionalSetup& fs, const mocap::MarkerTrial& tr,
                                  std::size_t& used) {
  Trajectories groups(fs.distal.size());
  std::vector<Eigen::Vector3d> model_pts(fs.cluster.size()), measured(fs.cluster.size());
  for (std::size_t k = 0; k < fs.cluster.size(); ++k)
    model_pts[k] = c.current.site(c.current.site_id(fs.bound[fs.cluster[k]].site)).position;
  for (const std::size_t f : fs.frames) {
    for (std::size_t k = 0; k < fs.cluster.size(); ++k) measured[k] = tr.at(f, fs.bound[fs.cluster[k]].binding.marker);
    const auto reg = mocap::register_rigid(model_pts, measured);
    if (!reg) continue;
    ++used;
    for (std::size_t k = 0; k < fs.distal.size(); ++k) {
      const Eigen::Vector3d& m = tr.at(f, fs.bound[fs.distal[k]].binding.marker);
      if (m.allFinite()) groups[k].push_back(reg->transform.rotation.conjugate() * (m - reg->transform.translation));
    }
  }
  return groups;
}

// Else the frame segment's pose per frame is the IK solution of the current model (posed without
// the joint's subtree when the frame has markers of its own). `used` counts the frames solved.
Trajectories ik_trajectories(const Calibration& c, const FunctionalSetup& fs, const mocap::MarkerTrial& tr,
                             std::size_t& used) {
  Trajectories groups(fs.distal.size());
  const auto fj = static_cast<std::size_t>(fs.frame_joint.value);
  CalibrationSolver solver(c.current, c.dofs(c.current), fs.bound, tr, true, nullptr, fs.frame_marked ? &fs.in_subtree : nullptr);
  used = solver.run(tr, fs.frames, c.o, [&](std::size_t f, const model::KinematicsWorkspace& fk) {
    for (std::size_t k = 0; k < fs.distal.size(); ++k) {
      const Eigen::Vector3d& m = tr.at(f, fs.bound[fs.distal[k]].binding.marker);
      if (!m.allFinite()) continue;
      const Eigen::Vector3d& center = c.current.joints()[fj].center;
      groups[k].push_back(center + fk.joint_rotation[fj].transpose() * (m - fk.joint_position[fj]));
    }
  });
  return groups;
}

// A hinge: the centre moves along nothing but onto the fitted axis, to its point nearest to the
// scaled estimate (for the elbow the mid-epicondyle point). The hinge's DOF axis nearest to the
// fitted one is turned onto it (the smallest rotation of the joint's axes, written as its H-Anim
// limitOrientation, which rameno's DOF models take as the joint's axes), so that solve flexes the
// joint about the subject's axis.
std::optional<math::SphereFit> fit_hinge(Calibration& c, model::JointId joint, const Trajectories& groups,
                                         FunctionalReport& rep, std::string* why) {
  const auto afit = math::fit_axis(groups, rep.scaled_center, why);
  if (!afit) return std::nullopt;
  rep.axis = afit->direction;
  rep.swept_rad = afit->swept_rad;
  // The axes the DOF model gives the joint in the base model (for the elbow the ISB frame).
  const Eigen::Matrix3d frame = c.dofs(c.base).joint(joint).frame;
  const Eigen::Quaterniond base_axes(frame);
  Eigen::Index k = 0;
  (frame.transpose() * afit->direction).cwiseAbs().maxCoeff(&k);
  const Eigen::Vector3d from = frame.col(k);
  const Eigen::Vector3d to = from.dot(afit->direction) >= 0.0 ? afit->direction : Eigen::Vector3d(-afit->direction);
  c.geo.limit_orientations[static_cast<std::size_t>(joint.value)] =
      (Eigen::Quaterniond::FromTwoVectors(from, to) * base_axes).normalized();
  rep.dof_axis = static_cast<char>('x' + k);
  rep.axis_turned_rad = std::acos(std::clamp(from.dot(to), -1.0, 1.0));
  return math::SphereFit{afit->point, afit->radii, afit->rms_m, afit->points, 0};
}

// 4. A functional joint centre: fitted to the distal markers' trajectories in the frame joint's
// rest frame, again on the model with the fitted centre until it settles.
FunctionalReport fit_functional(Calibration& c, const FunctionalTrial& ft) {
  const FunctionalSetup fs = functional_setup(c, ft);
  const mocap::MarkerTrial& tr = *ft.trial;
  const auto ji = static_cast<std::size_t>(fs.joint.value);
  FunctionalReport rep;
  rep.trial = tr.source_path;
  rep.joint = c.base.joint(fs.joint).name;
  rep.frame_joint = c.base.joint(fs.frame_joint).name;
  rep.scaled_center = c.scaled.centers[ji];
  const std::string& jname = c.base.joint(fs.joint).name;
  const bool axis = ft.fit == FunctionalFit::axis ||
                    (ft.fit == FunctionalFit::automatic && (jname.ends_with("_elbow") || jname.ends_with("_knee")));
  rep.fit = axis ? FunctionalFit::axis : FunctionalFit::sphere;
  const bool by_cluster = fs.cluster.size() >= 3;
  rep.frame_method = by_cluster ? FrameMethod::cluster : FrameMethod::ik;
  std::optional<math::SphereFit> fit;
  for (int it = 0; it < std::max(1, c.o.functional_iterations); ++it) {
    std::size_t used = 0;
    const Trajectories groups = by_cluster ? cluster_trajectories(c, fs, tr, used) : ik_trajectories(c, fs, tr, used);
    rep.frames = used;
    std::string why;
    fit = axis ? fit_hinge(c, fs.joint, groups, rep, &why) : math::fit_sphere(groups, &why);
    if (!fit)
      throw std::invalid_argument("calibrate: functional trial " + tr.source_path + " for " + ft.joint + ": " + why);
    // The fitted centre is in the frame joint's rest frame, which is model space at rest.
    const Eigen::Vector3d old = c.geo.centers[ji];
    c.geo.centers[ji] = fit->center;
    for (std::size_t i = 0; i < c.base.sites().size(); ++i)
      if (c.base.sites()[i].joint == fs.joint && (c.geo.site_positions[i] - old).norm() < 1e-3)
        c.geo.site_positions[i] = fit->center;
    c.rebuild();
    // A cluster's frames do not depend on the model: one fit is final.
    if ((fit->center - old).norm() < 1e-5 || by_cluster) break;
  }
  rep.center = fit->center;
  // Joint centres vary between subjects by a centimetre or two about anatomical estimates (the
  // simulator's 3 mm SD per axis is the same order); a fit five centimetres away is the sign of a
  // trial that moved the joint too little, or of markers sliding on the skin.
  if (const double moved = (fit->center - rep.scaled_center).norm(); moved > 0.05) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "%.0f mm from the scaled estimate (fit RMS %.1f mm)", moved * 1e3, fit->rms_m * 1e3);
    c.res.warnings.push_back("functional trial " + tr.source_path + ": the fitted " + ft.joint + " centre lies " + buf +
                             ", beyond anatomical variation; check that the trial moves the joint through a wide range "
                             "and that its markers are rigid with their segments");
  }
  rep.points = fit->points;
  rep.fit_rms_m = fit->rms_m;
  for (std::size_t k = 0; k < fs.distal.size(); ++k)
    rep.radii.emplace_back(fs.bound[fs.distal[k]].binding.entry_name, fit->radii[k]);
  return rep;
}

// 5. Report: the joints calibration moved, and how.
std::vector<JointMove> joint_moves(const Calibration& c) {
  std::vector<JointMove> moves;
  for (std::size_t j = 0; j < c.base.joint_count(); ++j) {
    const Eigen::Vector3d& b = c.base.joints()[j].center;
    const Eigen::Vector3d& a = c.geo.centers[j];
    if ((a - b).norm() < 1e-4) continue;
    JointMove mv{c.base.joints()[j].name, b, a, "scaled"};
    for (const auto& f : c.res.functional)
      if (f.joint == mv.joint) mv.how = "functional (" + f.trial + ")";
    for (const auto& r : c.res.regressed)
      if (r.joint == mv.joint) mv.how = "regression (" + r.method + ")";
    moves.push_back(mv);
  }
  return moves;
}

// The subject's Humanoid info: a description of the calibration, the scaled height and weight.
void describe_subject(Calibration& c, bool functional, const Scaling& sc) {
  const auto& base_info = c.base.info().info;
  c.info.info["description"] = "rameno calibrate: " + c.base.info().name + " scaled and its markers placed from " +
                               c.trial.source_path + (functional ? ", functional joint centres" : "") +
                               (c.res.regressed.empty() ? "" : ", the glenohumeral centre by the regression of Meskers et al. 1998");
  if (base_info.count("height") && sc.rule_of[0][1] >= 0) {
    char buf[32];
    const double f = sc.factor[static_cast<std::size_t>(sc.rule_of[0][1])];
    std::snprintf(buf, sizeof buf, "%.4f", std::stod(base_info.at("height")) * f);
    c.info.info["height"] = buf;
  }
  if (const auto w = base_info.find("weight"); w != base_info.end()) {
    // The body's mass follows the segments' (each scaled with the cube of its factor).
    double before = 0.0, after = 0.0;
    for (std::size_t i = 0; i < c.base.segments().size(); ++i) {
      before += c.base.segments()[i].mass;
      after += c.geo.masses[i];
    }
    char* end = nullptr;
    const double kg = std::strtod(w->second.c_str(), &end);
    if (end && *end == '\0' && kg > 0.0 && before > 0.0 && std::abs(after - before) > 1e-9 * before) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.1f", kg * after / before);
      c.info.info["weight"] = buf;
    }
  }
}

// Each marker's residuals before and after, and their totals: those the base model tracks, and all.
void report_residuals(const std::vector<CalibrationMarker>& bound, const Residuals& before, const Residuals& after,
                      CalibrationResult& res) {
  double b2 = 0.0, a2 = 0.0, all2 = 0.0;
  std::size_t bn = 0, an = 0, alln = 0;
  for (std::size_t b = 0; b < bound.size(); ++b) {
    MarkerResidual mr;
    mr.marker = bound[b].binding.entry_name;
    mr.site = bound[b].site;
    mr.before_known = before.n[b] > 0;
    if (mr.before_known) {
      mr.before_rms_m = std::sqrt(before.sum2[b] / static_cast<double>(before.n[b]));
      mr.before_max_m = before.max[b];
    }
    mr.frames = after.n[b];
    if (after.n[b] > 0) {
      mr.after_rms_m = std::sqrt(after.sum2[b] / static_cast<double>(after.n[b]));
      mr.after_max_m = after.max[b];
    }
    if (mr.before_known && after.n[b] > 0) {
      b2 += before.sum2[b];
      bn += before.n[b];
      a2 += after.sum2[b];
      an += after.n[b];
      res.before_max_m = std::max(res.before_max_m, mr.before_max_m);
      res.after_max_m = std::max(res.after_max_m, mr.after_max_m);
    }
    all2 += after.sum2[b];
    alln += after.n[b];
    res.after_all_max_m = std::max(res.after_all_max_m, mr.after_max_m);
    res.residuals.push_back(mr);
  }
  res.before_rms_m = bn ? std::sqrt(b2 / static_cast<double>(bn)) : 0.0;
  res.after_rms_m = an ? std::sqrt(a2 / static_cast<double>(an)) : 0.0;
  res.after_all_rms_m = alln ? std::sqrt(all2 / static_cast<double>(alln)) : 0.0;
}

// How far each bound marker strays from its median position over the static frames; a warning
// names those beyond kStaticMotionWarning_m, the farthest first.
void measure_static_motion(const mocap::MarkerTrial& trial, const std::vector<std::size_t>& frames,
                           const std::vector<CalibrationMarker>& bound, CalibrationResult& res) {
  std::vector<std::pair<double, std::string>> moving;
  std::vector<std::size_t> done;
  for (const auto& m : bound) {
    const std::size_t col = m.binding.marker;
    if (std::find(done.begin(), done.end(), col) != done.end()) continue;
    done.push_back(col);
    std::array<std::vector<double>, 3> xyz;
    for (const std::size_t f : frames) {
      const Eigen::Vector3d& p = trial.at(f, col);
      if (!p.allFinite()) continue;
      for (int k = 0; k < 3; ++k) xyz[static_cast<std::size_t>(k)].push_back(p[k]);
    }
    if (xyz[0].size() < 2) continue;
    Eigen::Vector3d median;
    for (int k = 0; k < 3; ++k) {
      auto& v = xyz[static_cast<std::size_t>(k)];
      std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
      median[k] = v[v.size() / 2];
    }
    double far = 0.0;
    for (const std::size_t f : frames)
      if (const Eigen::Vector3d& p = trial.at(f, col); p.allFinite()) far = std::max(far, (p - median).norm());
    const std::string& name = trial.marker_names[col];
    if (far > res.static_motion_m) {
      res.static_motion_m = far;
      res.static_motion_marker = name;
    }
    if (far > kStaticMotionWarning_m) moving.emplace_back(far, name);
  }
  if (moving.empty()) return;
  std::sort(moving.begin(), moving.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::string list;
  for (std::size_t i = 0; i < moving.size() && i < 8; ++i) {
    char buf[48];
    std::snprintf(buf, sizeof buf, " %.0f mm", moving[i].first * 1e3);
    list += (i ? ", " : "") + moving[i].second + buf;
  }
  if (moving.size() > 8) list += ", and " + std::to_string(moving.size() - 8) + " more";
  char limit[32];
  std::snprintf(limit, sizeof limit, "%.0f mm", kStaticMotionWarning_m * 1e3);
  res.warnings.push_back("the static trial " + trial.source_path + " moves: " + std::to_string(moving.size()) + " of " +
                         std::to_string(done.size()) + " markers stray more than " + limit +
                         " from their median position over the static frames (" + list +
                         "); calibrate on frames where the subject stands still (--frames START:STOP)");
}

// ---- landmark sanity ------------------------------------------------------------------------

Eigen::Vector3d median_point(std::vector<Eigen::Vector3d> v) {
  Eigen::Vector3d m;
  for (int k = 0; k < 3; ++k) {
    std::vector<double> x;
    x.reserve(v.size());
    for (const auto& p : v) x.push_back(p[k]);
    std::nth_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(x.size() / 2), x.end());
    m[k] = x[x.size() / 2];
  }
  return m;
}

// Implausible landmark geometry in the static trial (docs/CALIBRATION.md, "Landmark sanity"): each
// measured landmark in the rest frame of the root segment, as the placement of the root on its
// markers puts it in the static frames (model axes: +Y up, +X the subject's left). (The root's
// frame, not the thorax's: the root's markers place it rigidly, where the IK's thorax posture
// may lean to absorb a mismatch of the generic model.)
void check_landmarks(const Calibration& c, CalibrationSolver& solver, CalibrationResult& res) {
  const auto ij_site = c.base.find_site("incisura_jugularis");
  const auto t = static_cast<std::size_t>(c.base.root().value);
  std::vector<std::vector<Eigen::Vector3d>> samples(c.bound.size());
  solver.run(c.trial, c.frames, c.o, [&](std::size_t f, const model::KinematicsWorkspace& fk) {
    for (std::size_t b = 0; b < c.bound.size(); ++b) {
      const Eigen::Vector3d& m = c.trial.at(f, c.bound[b].binding.marker);
      if (m.allFinite())
        samples[b].push_back(c.base.joints()[t].center + fk.joint_rotation[t].transpose() * (m - fk.joint_position[t]));
    }
  });
  std::map<std::string, std::pair<std::string, Eigen::Vector3d>> at;  // Site -> marker, median position
  for (std::size_t b = 0; b < c.bound.size(); ++b)
    if (!samples[b].empty() && !at.count(c.bound[b].site))
      at[c.bound[b].site] = {c.bound[b].binding.entry_name, median_point(samples[b])};
  auto named = [&](const std::string& site) { return "\"" + at.at(site).first + "\" (" + site + ")"; };
  auto distance = [&](const std::string& a, const std::string& b, double lo, double hi, const char* what) {
    if (!at.count(a) || !at.count(b)) return;
    const double d = (at[a].second - at[b].second).norm();
    if (d >= lo && d <= hi) return;
    res.warnings.push_back("landmarks " + named(a) + " and " + named(b) + " are " + mm(d) + " apart in the static trial, "
                           "outside the anatomical range of the " + what + " (" + mm(lo) + "–" + mm(hi) +
                           "): check that these markers are labelled as the set names them");
  };
  distance("incisura_jugularis", "processus_xiphoideus", 0.10, 0.28, "sternum (IJ–PX)");
  for (const std::string side : {"r_", "l_"}) {
    const std::string aa = side + "angulus_acromialis", ts = side + "trigonum_spinae", ai = side + "angulus_inferior";
    if (at.count(ts) && at.count(ai) && at[ts].second.y() < at[ai].second.y())
      res.warnings.push_back("landmark " + named(ts) + " lies " + mm(at[ai].second.y() - at[ts].second.y()) +
                             " below " + named(ai) + " in the trunk's frame, where the trigonum spinae is above the "
                             "inferior angle: their labels look swapped (swap the two markers' names in the trial, "
                             "or their entries in the marker set)");
    distance(aa, ai, 0.12, 0.24, "scapula (AA–AI)");
    distance(ts, ai, 0.07, 0.17, "scapula's medial border (TS–AI)");
    distance(aa, ts, 0.07, 0.17, "scapular spine (AA–TS)");
  }
  // Left and right: a landmark of one side measured well over on the other.
  const double midline_model = ij_site ? c.base.site(*ij_site).position.x() : c.base.joints()[t].center.x();
  const double midline = at.count("incisura_jugularis") ? at["incisura_jugularis"].second.x() : midline_model;
  std::string mixed;
  for (const auto& [site, mp] : at) {
    const auto id = c.base.find_site(site);
    if (!id || !(site.starts_with("r_") || site.starts_with("l_"))) continue;
    const double model_side = c.base.site(*id).position.x() - midline_model;
    const double measured_side = mp.second.x() - midline;
    if (std::abs(model_side) < 0.04 || model_side * measured_side > 0.0 || std::abs(measured_side) < 0.02) continue;
    mixed += (mixed.empty() ? "" : ", ") + named(site) + " " + mm(std::abs(measured_side)) + " on the " +
             (measured_side > 0.0 ? "left" : "right");
  }
  if (!mixed.empty())
    res.warnings.push_back("landmarks on the wrong side of the body in the static trial: " + mixed +
                           " — a left/right mix-up of the labels (or of the marker set's sides)");
}

}  // namespace

CalibrationResult calibrate(const model::Skeleton& base, const mocap::MarkerSet& set, const mocap::MarkerTrial& measured,
                            const std::vector<FunctionalTrial>& functional, const CalibrationOptions& o) {
  if (auto why = set.validate()) throw std::invalid_argument("calibrate: marker set " + set.source_path + ": " + *why);
  CalibrationResult res;
  // Robust statics: ghosts and swaps made gaps in a copy before anything reads the trial.
  mocap::MarkerTrial trial = measured;
  if (o.reject) {
    std::vector<std::size_t> columns(trial.marker_count());
    for (std::size_t i = 0; i < columns.size(); ++i) columns[i] = i;
    res.rejected = reject_static_outliers(trial, select_frames(trial, o.frames), columns, *o.reject);
    if (!res.rejected.empty()) {
      std::map<std::string, std::pair<std::size_t, double>> per;  // marker -> samples, farthest
      for (const auto& r : res.rejected) {
        auto& [n, far] = per[r.marker];
        ++n;
        far = std::max(far, r.distance_m);
      }
      std::string list;
      for (const auto& [name, nf] : per)
        list += (list.empty() ? "" : ", ") + name + " " + std::to_string(nf.first) + " (up to " + mm(nf.second) + ")";
      res.warnings.push_back(std::to_string(res.rejected.size()) + " sample(s) of the static trial " + trial.source_path +
                             " left out as ghosts or swapped labels, far from their marker's median position: " + list +
                             "; the calibration report lists their frames");
    }
  }
  Calibration c(base, set, trial, o, res);
  Scaling scaling = scaling_rules(c);

  std::vector<std::string> solver_warnings;
  CalibrationSolver base_solver(base, c.dofs(base), c.bound, trial, false, &solver_warnings);
  const Residuals before = residuals(base_solver, c.bound, trial, c.frames, o);
  check_landmarks(c, base_solver, res);

  if (o.scale && !set.scaling.empty()) scale(c, scaling);
  res.scales = scale_reports(c, scaling);
  c.scaled = c.geo;
  // Technical and soft-tissue markers first; the functional fits on that model (its landmarks
  // where scaling put them); then the anatomical landmarks onto the subject's, and the static
  // posture of the shoulders recorded as the subject's rest.
  if (o.place_markers) place_markers(c);
  for (const FunctionalTrial& ft : functional) res.functional.push_back(fit_functional(c, ft));
  if (!functional.empty() && o.place_markers) {
    std::vector<SitePlacement> again;
    place_sites(c, &again, true);
    for (std::size_t i = 0; i < again.size() && i < res.sites.size(); ++i) res.sites[i].placed = again[i].placed;
  }
  if (o.place_markers && std::any_of(c.bound.begin(), c.bound.end(), [](const CalibrationMarker& b) { return b.landmark; })) {
    c.landmarks = true;
    res.sites.clear();
    place_markers(c, true);
  }
  // The regressed centre changes the posture the landmarks are placed on: again until it settles
  // (it does in two or three rounds; said when four are not enough).
  if (c.landmarks && o.gh_regression) {
    double moved = regress_shoulders(c);
    for (int it = 0; it < 4 && moved > 1e-4; ++it) {
      place_markers(c, false);
      moved = regress_shoulders(c);
    }
    if (moved > 1e-4)
      res.warnings.push_back("the regressed glenohumeral centre still moved " + mm(moved) +
                             " in the last of five rounds of regression and landmark placement; the centre written is "
                             "the last regression's");
  }
  if (o.place_markers && o.rest_girdle) rest_girdle(c);

  res.joints = joint_moves(c);
  describe_subject(c, !functional.empty(), scaling);
  res.subject = model::with_geometry(base, c.geo, c.info);
  CalibrationSolver after_solver(res.subject, c.dofs(res.subject), c.bound, trial, true, nullptr);
  report_residuals(c.bound, before, residuals(after_solver, c.bound, trial, c.frames, o), res);
  for (auto& w : solver_warnings) res.warnings.push_back(w);
  measure_static_motion(trial, select_frames(trial, o.frames), c.bound, res);
  if (res.before_rms_m > 0.0 && res.after_rms_m > res.before_rms_m + kCalibrationWorseWarning_m) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "%.1f mm RMS before, %.1f mm after", res.before_rms_m * 1e3, res.after_rms_m * 1e3);
    const std::string why = res.static_motion_m > kStaticMotionWarning_m ? " — the static trial moves (see above)"
                                                                          : "; check the marker set and the static trial";
    if (o.never_worse) {
      // Never worse: the base model is what gets written, and the figures say so.
      res.kept_base = true;
      res.rejected_after_rms_m = res.after_rms_m;
      res.subject = base;
      res.residuals.clear();
      res.before_max_m = res.after_max_m = res.after_all_max_m = 0.0;
      report_residuals(c.bound, before, before, res);
      res.sites.clear();
      res.joints.clear();
      res.regressed.clear();
      res.rest_girdle.clear();
      res.warnings.push_back(std::string("calibration would have made the static fit worse (") + buf +
                             ", over the markers the base model has Sites for), so the subject model written is the "
                             "base model unchanged" + why);
    } else {
      res.warnings.push_back(std::string("calibration made the static fit worse (") + buf +
                             ", over the markers the base model has Sites for): the subject model written fits the "
                             "static trial less well than the model it started from" + why);
    }
  }
  return res;
}

std::string_view functional_fit_name(FunctionalFit fit) {
  switch (fit) {
    case FunctionalFit::automatic: return "automatic";
    case FunctionalFit::sphere: return "sphere";
    case FunctionalFit::axis: return "axis";
  }
  return "?";
}

std::string_view frame_method_name(FrameMethod method) { return method == FrameMethod::cluster ? "cluster" : "ik"; }

}  // namespace rameno::ik
