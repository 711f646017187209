#include "rameno/report/solve_report.hpp"

#include "rameno/report/isb_angles.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <nlohmann/json.hpp>

#include "json_blocks.hpp"
#include "rameno/anatomy/rhythm.hpp"
#include "rameno/io/result.hpp"
#include "rameno/math/angle.hpp"

namespace rameno::report {

namespace {
using math::kDegPerRad;

bool is_excluded(const SolveRecord& r, std::size_t b) {
  return std::find(r.excluded.begin(), r.excluded.end(), b) != r.excluded.end();
}

std::string marker_name(const SolveRecord& r, std::size_t b) {
  return r.trial.marker_names[r.plan.markers[b].marker];
}

// CSV fields: quote only when needed.
std::string csv(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string num(double v, int decimals) {
  if (!std::isfinite(v)) return "";
  return fmt::format("{:.{}f}", v, decimals);
}


// Plan marker b's position in trial row `row` was gap-filled (mocap/gaps).
bool is_filled(const SolveRecord& r, std::size_t row, std::size_t b) {
  const std::size_t i = row * r.trial.marker_count() + r.plan.markers[b].marker;
  return i < r.trial.filled.size() && r.trial.filled[i] != 0;
}

// Tracked markers whose position in the row was gap-filled.
std::size_t filled_in_frame(const SolveRecord& r, std::size_t row) {
  std::size_t n = 0;
  for (std::size_t b = 0; b < r.solution.marker_count; ++b) n += !is_excluded(r, b) && is_filled(r, row, b);
  return n;
}
}  // namespace

std::vector<std::size_t> trial_rows(const SolveRecord& r) {
  const auto& fn = r.trial.frame_numbers;
  const bool sorted = std::is_sorted(fn.begin(), fn.end());
  std::vector<std::size_t> rows;
  rows.reserve(r.solution.frames.size());
  for (const auto& fr : r.solution.frames) {
    const auto it = sorted ? std::lower_bound(fn.begin(), fn.end(), fr.frame) : std::find(fn.begin(), fn.end(), fr.frame);
    rows.push_back(static_cast<std::size_t>(it - fn.begin()));
  }
  return rows;
}

std::vector<anatomy::DofIndex> solved_dofs(const SolveRecord& r) {
  std::vector<anatomy::DofIndex> out;
  std::vector<bool> seen(r.dofs.size(), false);
  for (const auto& c : r.plan.chains) {
    // Proximal joint first, each joint's DOFs in x, y, z order, so that columns read naturally.
    std::vector<model::JointId> js;
    for (auto d : c.dofs) {
      const auto j = r.dofs.dof(d).joint;
      if (std::find(js.begin(), js.end(), j) == js.end()) js.push_back(j);
    }
    std::sort(js.begin(), js.end());
    for (auto j : js) {
      const auto& jd = r.dofs.joint(j);
      std::vector<anatomy::DofIndex> ds;
      for (int k = 0; k < jd.count; ++k) ds.push_back(anatomy::DofIndex{jd.first + k});
      std::sort(ds.begin(), ds.end(), [&](auto a, auto b) { return r.dofs.dof(a).name < r.dofs.dof(b).name; });
      for (auto d : ds)
        if (!seen[static_cast<std::size_t>(d.value)]) {
          seen[static_cast<std::size_t>(d.value)] = true;
          out.push_back(d);
        }
    }
  }
  return out;
}

SolveStats solve_stats(const SolveRecord& r) {
  const auto& sol = r.solution;
  SolveStats st;
  st.frames = sol.frames.size();
  st.iterations_min = std::numeric_limits<int>::max();
  double sq = 0.0;
  std::size_t n = 0;
  std::vector<double> all;
  std::vector<double> per_sq(sol.marker_count, 0.0);
  std::vector<std::size_t> per_n(sol.marker_count, 0);
  double worst = -1.0;
  for (std::size_t f = 0; f < st.frames; ++f) {
    const auto& fr = sol.frames[f];
    fr.converged ? ++st.converged : ++st.failed;
    st.iterations_mean += fr.iterations;
    st.iterations_min = std::min(st.iterations_min, fr.iterations);
    st.iterations_max = std::max(st.iterations_max, fr.iterations);
    st.any_placed = st.any_placed || fr.placed;
    st.placements_held += fr.placement_held;
    for (std::size_t b = 0; b < sol.marker_count; ++b) {
      if (is_excluded(r, b)) continue;
      const double e = sol.marker_error_m[f * sol.marker_count + b];
      if (!std::isfinite(e)) continue;
      sq += e * e;
      ++n;
      all.push_back(e);
      per_sq[b] += e * e;
      ++per_n[b];
      if (e > st.marker_max_m) st.marker_max_m = e;
      if (e > worst) {
        worst = e;
        st.worst_frame = fr.frame;
      }
    }
  }
  if (st.frames == 0) st.iterations_min = 0;
  if (st.frames) st.iterations_mean /= static_cast<double>(st.frames);
  st.marker_rms_m = n ? std::sqrt(sq / static_cast<double>(n)) : 0.0;
  st.solver_marker_rms_m = st.marker_rms_m;
  if (!sol.solver_marker_error_m.empty() && sol.solver_marker_error_m.size() == sol.marker_error_m.size()) {
    double ssq = 0.0;
    std::size_t sn = 0;
    for (std::size_t f = 0; f < st.frames; ++f)
      for (std::size_t b = 0; b < sol.marker_count; ++b) {
        const double e = sol.solver_marker_error_m[f * sol.marker_count + b];
        if (is_excluded(r, b) || !std::isfinite(e)) continue;
        ssq += e * e;
        ++sn;
      }
    st.solver_marker_rms_m = sn ? std::sqrt(ssq / static_cast<double>(sn)) : 0.0;
  }
  if (!all.empty()) {
    std::nth_element(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(all.size() / 2), all.end());
    st.median_marker_error_m = all[all.size() / 2];
  }
  for (std::size_t b = 0; b < sol.marker_count; ++b) {
    if (!per_n[b]) continue;
    const double rms = std::sqrt(per_sq[b] / static_cast<double>(per_n[b]));
    if (rms > st.worst_marker_rms_m) {
      st.worst_marker_rms_m = rms;
      st.worst_marker = marker_name(r, b);
    }
  }
  st.solve_seconds = sol.solve_seconds;
  st.frames_per_second = sol.solve_seconds > 0 ? static_cast<double>(st.frames) / sol.solve_seconds : 0.0;
  return st;
}

AngleQuality angle_quality(const SolveRecord& r, double max_velocity_deg_s) {
  constexpr double pi = std::numbers::pi;
  AngleQuality out;
  out.max_velocity_deg_s = max_velocity_deg_s;
  const auto dofs = solved_dofs(r);
  const auto& sol = r.solution;
  const std::vector<std::size_t> rows = r.trial.filled.empty() ? std::vector<std::size_t>{} : trial_rows(r);
  const double limit = max_velocity_deg_s / kDegPerRad;  // rad/s
  for (std::size_t f = 0; f < sol.frames.size(); ++f) {
    const auto& fr = sol.frames[f];
    const bool failed = !fr.converged || !fr.placed;
    const bool filled = !rows.empty() && filled_in_frame(r, rows[f]) > 0;
    bool jump = false, wrapped = false;
    if (f > 0) {
      const double dt = fr.time - sol.frames[f - 1].time;
      const auto q0 = sol.q_of(f - 1), q1 = sol.q_of(f);
      for (auto d : dofs) {
        const auto i = static_cast<std::size_t>(d.value);
        if (!std::isfinite(q0[i]) || !std::isfinite(q1[i])) continue;
        const double raw = q1[i] - q0[i];
        const double turn = std::remainder(raw, 2 * pi);  // the rotation's change about the DOF's axis
        if (std::abs(raw - turn) > pi) wrapped = true;
        if (dt > 0.0 && std::abs(turn) > limit * dt) {
          jump = true;
          if (std::abs(turn) * kDegPerRad > out.worst_jump_deg) {
            out.worst_jump_deg = std::abs(turn) * kDegPerRad;
            out.worst_dof = r.dofs.label(r.skeleton, d);
            out.worst_frame = fr.frame;
          }
        }
      }
    }
    std::string flag;
    const auto add = [&](bool on, const char* name, std::size_t& count) {
      if (!on) return;
      flag += (flag.empty() ? "" : "+") + std::string(name);
      ++count;
    };
    add(failed, "not_converged", out.not_converged);
    add(filled, "filled", out.filled);
    add(jump, "jump", out.jump);
    add(wrapped, "wrapped", out.wrapped);
    if (flag.empty()) {
      flag = "ok";
      ++out.ok;
    }
    out.flags.push_back(std::move(flag));
  }
  return out;
}

std::string format_angles_csv(const SolveRecord& r, const AngleQuality* quality, int decimals) {
  const AngleQuality computed = quality ? AngleQuality{} : angle_quality(r);
  const AngleQuality& qa = quality ? *quality : computed;
  const auto dofs = solved_dofs(r);
  std::string out = "frame,time";
  for (auto d : dofs) out += "," + csv(r.dofs.label(r.skeleton, d));
  out += ",quality\n";
  for (std::size_t f = 0; f < r.solution.frames.size(); ++f) {
    const auto& fr = r.solution.frames[f];
    out += fmt::format("{},{:.6f}", fr.frame, fr.time);
    const auto q = r.solution.q_of(f);
    for (auto d : dofs) out += "," + num(q[static_cast<std::size_t>(d.value)] * kDegPerRad, decimals);
    out += "," + (f < qa.flags.size() ? qa.flags[f] : std::string("ok")) + "\n";
  }
  return out;
}

std::string format_residuals_csv(const SolveRecord& r, const SolveReport& report) {
  const auto& sol = r.solution;
  std::string out = "frame,time,rms_mm,max_mm,worst_marker";
  for (std::size_t b = 0; b < sol.marker_count; ++b)
    out += "," + csv(marker_name(r, b) + (is_excluded(r, b) ? "_excluded_mm" : "_mm"));
  for (const auto& c : r.plan.chains)
    out += "," + csv(c.name + ".iterations") + "," + csv(c.name + ".converged") + "," + csv(c.name + ".criterion");
  out += ",iterations,converged,criterion";
  if (r.report_filled) {
    out += ",filled";
    for (std::size_t b = 0; b < sol.marker_count; ++b) out += "," + csv(marker_name(r, b) + "_filled");
  }
  out += "\n";
  const std::vector<std::size_t> rows = r.report_filled ? trial_rows(r) : std::vector<std::size_t>{};
  for (std::size_t f = 0; f < sol.frames.size(); ++f) {
    const auto& fr = sol.frames[f];
    const eval::FrameMarkerErrors& fe = report.frame_errors[f];
    out += fmt::format("{},{:.6f},{},{},{}", fr.frame, fr.time, fe.measured ? num(fe.rms_m * 1000, 3) : "",
                       fe.measured ? num(fe.max_m * 1000, 3) : "", csv(fe.worst ? marker_name(r, *fe.worst) : ""));
    for (std::size_t b = 0; b < sol.marker_count; ++b) out += "," + num(sol.marker_error_m[f * sol.marker_count + b] * 1000, 3);
    for (std::size_t c = 0; c < sol.chain_count; ++c) {
      const auto& rep = sol.chain_reports[f * sol.chain_count + c];
      out += fmt::format(",{},{},{}", rep.iterations, rep.converged ? 1 : 0, ik::stop_criterion_name(rep.criterion));
    }
    out += fmt::format(",{},{},{}", fr.iterations, fr.converged ? 1 : 0, ik::stop_criterion_name(fr.criterion));
    if (r.report_filled) {
      out += fmt::format(",{}", filled_in_frame(r, rows[f]));
      for (std::size_t b = 0; b < sol.marker_count; ++b) out += is_filled(r, rows[f], b) ? ",1" : ",0";
    }
    out += "\n";
  }
  return out;
}

namespace {
// What ended each frame's solve (ik::StopCriterion), counted over the frames; with the verdict,
// the iterations and the marker RMS the solve reached (before any smoothing of the motion).
nlohmann::json convergence_json(const ik::TrialSolution& sol, const SolveStats& st) {
  constexpr ik::StopCriterion kAll[] = {ik::StopCriterion::gradient,   ik::StopCriterion::step,
                                        ik::StopCriterion::cost,       ik::StopCriterion::tolerance,
                                        ik::StopCriterion::iterations, ik::StopCriterion::stalled,
                                        ik::StopCriterion::no_data};
  nlohmann::json by = nlohmann::json::object();
  for (const auto c : kAll) {
    const auto n = std::count_if(sol.frames.begin(), sol.frames.end(), [&](const ik::FrameResult& f) { return f.criterion == c; });
    by[std::string(ik::stop_criterion_name(c))] = n;
  }
  return {{"criterion", by}, {"converged", st.converged}, {"failed", st.failed},
          {"placements_held", st.placements_held},
          {"iterations", {{"mean", st.iterations_mean}, {"min", st.iterations_min}, {"max", st.iterations_max}}},
          {"marker_rms_m", st.solver_marker_rms_m}};
}
}  // namespace

nlohmann::json summary_json(const SolveRecord& r, const SolveReport& report, const SolveSettings& settings) {
  const SolveStats& st = report.stats;
  nlohmann::json j;
  j["units"] = "lengths in metres unless the key says _mm; angles in degrees";
  j["trial"] = r.trial.source_path;
  j["frames"] = st.frames;
  j["converged"] = st.converged;
  j["failed"] = st.failed;
  j["iterations"] = {{"mean", st.iterations_mean}, {"min", st.iterations_min}, {"max", st.iterations_max}};
  j["convergence"] = convergence_json(r.solution, st);
  j["marker_error_m"] = {{"rms", st.marker_rms_m}, {"max", st.marker_max_m}, {"median", st.median_marker_error_m},
                         {"worst_marker", st.worst_marker}, {"worst_marker_rms", st.worst_marker_rms_m},
                         {"worst_frame", st.worst_frame}};
  j["solve_seconds"] = st.solve_seconds;
  j["frames_per_second"] = st.frames_per_second;
  nlohmann::json chains = nlohmann::json::array();
  for (std::size_t c = 0; c < r.plan.chains.size(); ++c) {
    const auto& ch = r.plan.chains[c];
    nlohmann::json jc;
    jc["name"] = ch.name;
    std::vector<std::string> joints;
    for (auto jn : ch.joints)
      if (r.dofs.joint(jn).count > 0 &&
          std::any_of(ch.dofs.begin(), ch.dofs.end(), [&](auto d) { return r.dofs.dof(d).joint == jn; }))
        joints.push_back(r.skeleton.joint(jn).name);
    jc["joints"] = joints;
    std::vector<std::string> ees;
    for (const auto& e : ch.effectors) ees.push_back(e.label);
    jc["effectors"] = ees;
    std::size_t conv = 0;
    double it = 0;
    for (std::size_t f = 0; f < st.frames; ++f) {
      const auto& rep = r.solution.chain_reports[f * r.solution.chain_count + c];
      conv += rep.converged ? 1 : 0;
      it += rep.iterations;
    }
    jc["converged"] = conv;
    jc["iterations_mean"] = st.frames ? it / static_cast<double>(st.frames) : 0.0;
    chains.push_back(jc);
  }
  j["chains"] = chains;
  nlohmann::json markers = nlohmann::json::object();
  const std::vector<std::size_t> rows = trial_rows(r);
  std::size_t filled_samples = 0;
  for (std::size_t b = 0; b < r.solution.marker_count; ++b) {
    double sq = 0, mx = 0;
    std::size_t n = 0, filled = 0;
    for (std::size_t f = 0; f < st.frames; ++f) {
      const double e = r.solution.marker_error_m[f * r.solution.marker_count + b];
      if (!std::isfinite(e)) continue;
      sq += e * e;
      mx = std::max(mx, e);
      ++n;
      filled += is_filled(r, rows[f], b);
    }
    if (!is_excluded(r, b)) filled_samples += filled;
    markers[marker_name(r, b)] = {{"rms_m", n ? std::sqrt(sq / static_cast<double>(n)) : 0.0}, {"max_m", mx},
                                  {"frames", n}, {"filled_frames", filled}, {"excluded", is_excluded(r, b)},
                                  {"root", r.plan.markers[b].root}};
  }
  j["markers"] = markers;
  j["filled_samples"] = filled_samples;
  j["settings"] = settings_json(settings, r.trial);
  if (report.truth) j["truth"] = truth_errors_json(*report.truth, report.truth_path);
  if (report.realism) {
    j["realism"] = realism_json(*report.realism, report.slide_tolerance_m);
  } else {
    j["realism"] = nullptr;
    j["realism_unavailable"] = report.realism_unavailable;
  }
  const AngleQuality& qa = report.quality;
  j["quality"] = {{"frames", {{"ok", qa.ok}, {"not_converged", qa.not_converged}, {"filled", qa.filled},
                              {"jump", qa.jump}, {"wrapped", qa.wrapped}}},
                  {"max_angular_velocity_deg_s", qa.max_velocity_deg_s},
                  {"largest_jump", qa.jump ? nlohmann::json{{"dof", qa.worst_dof}, {"deg", qa.worst_jump_deg},
                                                            {"frame", qa.worst_frame}}
                                           : nlohmann::json(nullptr)}};
  nlohmann::json warnings = nlohmann::json::array();
  for (const Warning& w : report.warnings)
    warnings.push_back({{"text", w.to_string()}, {"file", w.file}, {"line", w.line}, {"message", w.message}});
  j["warnings"] = warnings;
  return j;
}

std::string format_summary_json(const SolveRecord& r, const SolveReport& report, const SolveSettings& settings) {
  return summary_json(r, report, settings).dump(2) + "\n";
}

Result<void> write_solve_outputs(const std::string& outdir, const SolveRecord& r, const SolveReport& report,
                                 const SolveSettings& settings, const std::vector<std::string>& inputs) {
  if (auto e = io::create_output_folder(outdir); !e) return e;
  const std::filesystem::path dir(outdir);
  if (auto e = io::write_file_atomic((dir / "angles.csv").string(),
                                     format_angles_csv(r, &report.quality, settings.angle_decimals), inputs);
      !e)
    return e;
  if (auto e = io::write_file_atomic((dir / "residuals.csv").string(), format_residuals_csv(r, report), inputs); !e)
    return e;
  // The ISB shoulder angles, when the model has the landmarks they are built from (isb_angles.hpp).
  // A model without them writes none, and an earlier solve's in the folder is removed.
  if (const auto isb = isb_angle_table(r)) {
    if (auto e = io::write_file_atomic((dir / "angles-isb.csv").string(),
                                       format_isb_angles_csv(r, *isb, settings.angle_decimals), inputs);
        !e)
      return e;
  } else {
    std::error_code ec;
    std::filesystem::remove(dir / "angles-isb.csv", ec);
  }
  return io::write_file_atomic((dir / "summary.json").string(), format_summary_json(r, report, settings), inputs);
}

std::string format_solve_summary(const SolveReport& report) {
  const SolveStats& st = report.stats;
  std::string s;
  s += fmt::format("solved {} frames: {} converged, {} failed; iterations per frame (summed over the chains) mean {:.1f} "
                   "(min {}, max {})\n",
                   st.frames, st.converged, st.failed, st.iterations_mean, st.iterations_min, st.iterations_max);
  if (st.placements_held)
    s += fmt::format("root: {} frame(s) with fewer than three root markers kept the orientation of the frame solved "
                     "before them (summary.json convergence.placements_held)\n",
                     st.placements_held);
  if (st.worst_marker.empty() && st.marker_max_m == 0.0)
    s += "marker error: none measured (no frame had a placed root and a tracked marker)\n";
  else
    s += fmt::format("marker error: RMS {:.1f} mm, median {:.1f} mm, max {:.1f} mm (frame {}); worst marker {} (RMS {:.1f} mm)\n",
                   st.marker_rms_m * 1000, st.median_marker_error_m * 1000, st.marker_max_m * 1000, st.worst_frame,
                   st.worst_marker.empty() ? "-" : st.worst_marker, st.worst_marker_rms_m * 1000);
  s += fmt::format("solve time {:.3f} s ({:.0f} frames/s)\n", st.solve_seconds, st.frames_per_second);
  return s;
}

std::string format_frame_lines(const SolveRecord& r, const SolveReport& report, std::size_t only_worst) {
  const auto& sol = r.solution;
  struct Line {
    std::size_t f;
    double rms, max;
    std::string worst;
    std::size_t filled;
  };
  std::vector<Line> lines;
  const std::vector<std::size_t> rows = r.trial.filled.empty() ? std::vector<std::size_t>{} : trial_rows(r);
  for (std::size_t f = 0; f < sol.frames.size(); ++f) {
    const eval::FrameMarkerErrors& fe = report.frame_errors[f];
    lines.push_back(Line{f, fe.rms_m, fe.max_m, fe.worst ? marker_name(r, *fe.worst) : "-",
                         rows.empty() ? 0 : filled_in_frame(r, rows[f])});
  }
  if (only_worst > 0 && lines.size() > only_worst) {
    std::partial_sort(lines.begin(), lines.begin() + static_cast<std::ptrdiff_t>(only_worst), lines.end(),
                      [](const Line& a, const Line& b) { return a.max > b.max; });
    lines.resize(only_worst);
    std::sort(lines.begin(), lines.end(), [](const Line& a, const Line& b) { return a.f < b.f; });
  }
  std::string s;
  for (const auto& l : lines) {
    const auto& fr = sol.frames[l.f];
    s += fmt::format("frame {} (t = {:.3f} s): marker error RMS = {:.1f} mm, max = {:.1f} mm ({}){}, {} iterations{}\n",
                     fr.frame, fr.time, l.rms * 1000, l.max * 1000, l.worst,
                     l.filled ? fmt::format(", {} gap-filled", l.filled) : std::string(), fr.iterations,
                     fr.placed ? (fr.converged ? "" : ", not converged") : ", root not placed (too few root markers)");
  }
  return s;
}

SolveRecord record_of(const ik::SolveProblem& p, const ik::TrialSolution& solution, bool report_filled) {
  SolveRecord r{p.skeleton, p.dofs(), p.plan, p.trial, solution, p.excluded()};
  r.report_filled = report_filled;
  r.ranges = &p.joints.key_ranges;
  return r;
}

SolveReport make_solve_report(const SolveRecord& r, const sim::GroundTruth* truth, const std::string& truth_path,
                              double max_velocity_deg_s) {
  SolveReport rep;
  rep.quality = angle_quality(r, max_velocity_deg_s);
  rep.stats = solve_stats(r);
  rep.frame_errors = eval::frame_marker_errors(r.solution, r.excluded);
  if (truth) {
    rep.truth = eval::compare_with_truth(r.skeleton, r.dofs, r.trial, r.solution, *truth);
    rep.truth_path = truth_path;
  }
  const eval::RealismOptions opt;
  rep.slide_tolerance_m = opt.slide_tolerance_m;
  rep.realism = eval::evaluate_realism(r.skeleton, r.dofs, r.trial, r.solution, truth, opt, &rep.realism_unavailable);
  return rep;
}

std::string format_truth_line(const SolveReport& report) {
  if (!report.truth) return {};
  const eval::TruthErrors& e = *report.truth;
  const auto deg = [](const std::optional<eval::ErrorStats>& s) {
    return s ? fmt::format("{:.2f}", math::rad_to_deg(s->rms)) : std::string("-");
  };
  const auto mm = [](const std::optional<eval::ErrorStats>& s) {
    return s ? fmt::format("{:.2f}", 1000.0 * s->rms) : std::string("-");
  };
  return fmt::format("truth ({} frames): humerothoracic {} deg RMS; GH {} / SC {} / AC {} deg RMS; TS {} mm, AI {} mm RMS\n",
                     e.frames, deg(e.humerothoracic), deg(e.joints[2]), deg(e.joints[0]), deg(e.joints[1]), mm(e.ts),
                     mm(e.ai));
}

std::string format_realism_line(const SolveReport& report) {
  if (!report.realism) return {};
  const auto& s = report.realism->summary;
  const auto deg = [](double v) { return math::rad_to_deg(v); };
  if (!s.applicable())
    return fmt::format("realism ({} frames, against the {} rhythm): n/a — the humerus is never elevated {:.0f} deg or "
                       "more (at most {:.1f} deg), where the rhythm says nothing reliable about the scapula; AI "
                       "{:.0f}-{:.0f} mm from the spine\n",
                       s.frames, anatomy::rhythm_model_name(s.rhythm), deg(eval::kRealismMinElevation),
                       deg(s.max_elevation), 1000 * s.ai_spine_min, 1000 * s.ai_spine.max);
  return fmt::format(
      "realism ({} frames, {} of them with the humerus elevated {:.0f} deg or more, against the {} rhythm): scapula upward rotation {:.1f}, tilt {:.1f}, protraction {:.1f} deg "
      "RMS; TS {:.0f} mm, AI {:.0f} mm from the rhythm's; AI {:.0f}-{:.0f} mm from the spine, in {} frames more than "
      "{:.0f} mm from where the rhythm puts it\n",
      s.frames, s.elevated_frames, deg(eval::kRealismMinElevation), anatomy::rhythm_model_name(s.rhythm),
      deg(s.scapula_upward_rotation.rms), deg(s.scapula_posterior_tilt.rms),
      deg(s.scapula_protraction.rms), 1000 * s.ts_from_rhythm.rms, 1000 * s.ai_from_rhythm.rms, 1000 * s.ai_spine_min,
      1000 * s.ai_spine.max, s.ai_spine_out_of_range, 1000 * report.slide_tolerance_m);
}

std::string format_smoothing_line(const ik::TrialSmoothingReport& r) {
  using Kind = ik::SeriesSmoothing::Kind;
  std::vector<double> sd, after;
  std::size_t rotations = 0, angles = 0, still = 0, left = 0, bridged = 0, clamped = 0;
  const ik::SeriesSmoothing* root_pos = nullptr;
  const ik::SeriesSmoothing* root_rot = nullptr;
  for (const auto& s : r.series) {
    if (!s.smoothed) {
      ++left;
      continue;
    }
    bridged = std::max(bridged, s.bridged_frames);
    if (s.label == "root.position") root_pos = &s;
    else if (s.label == "root.rotation") root_rot = &s;
    else {
      (s.kind == Kind::rotation ? rotations : angles) += 1;
      if (s.noise_sd == 0.0) {  // did not move in the solve (e.g. a held spine at rest): nothing to estimate
        ++still;
        continue;
      }
      sd.push_back(math::rad_to_deg(s.noise_sd));
      after.push_back(math::rad_to_deg(s.smoothed_sd));
    }
  }
  for (const auto& d : r.dofs) clamped += d.clamped_frames;
  if (sd.empty() && !root_pos) return "smoothing: RTS left the motion as solved (too few measured frames)\n";
  auto median = [](std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  std::string s = fmt::format("smoothing: RTS of {} joint rotations and {} DOF angles ({} constant), noise by maximum "
                              "likelihood: median {:.2f} deg (max {:.2f}), after smoothing {:.2f} deg",
                              rotations, angles, still, median(sd),
                              sd.empty() ? 0.0 : *std::max_element(sd.begin(), sd.end()), median(after));
  if (root_pos && root_rot)
    s += fmt::format("; root placement {:.2f} mm, {:.2f} deg -> {:.2f} mm, {:.2f} deg", root_pos->noise_sd * 1000,
                     math::rad_to_deg(root_rot->noise_sd), root_pos->smoothed_sd * 1000,
                     math::rad_to_deg(root_rot->smoothed_sd));
  if (bridged) s += fmt::format("; up to {} frames bridged", bridged);
  if (clamped) s += fmt::format("; {} DOF-frames clamped to the limits", clamped);
  if (left) s += fmt::format("; {} left as solved (too few measured frames)", left);
  return s + fmt::format("; {:.1f} ms\n", r.seconds * 1000);
}

std::string format_chains_line(const ik::Plan& plan) {
  std::string s = "chains: ";
  for (std::size_t c = 0; c < plan.chains.size(); ++c) {
    s += (c ? " -> " : "") + plan.chains[c].name + " [";
    for (std::size_t e = 0; e < plan.chains[c].effectors.size(); ++e)
      s += (e ? "," : "") + plan.chains[c].effectors[e].label;
    s += "]";
  }
  return s + "\n";
}

}  // namespace rameno::report
