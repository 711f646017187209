#include "rameno/report/validation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <numbers>

#include "rameno/io/result.hpp"

namespace rameno::report {

namespace {

using nlohmann::ordered_json;
constexpr double kDeg = 180.0 / std::numbers::pi;

ordered_json mm(const eval::ValidationStats& e) {
  return {{"rms_mm", e.rms * 1000}, {"median_mm", e.median * 1000}, {"max_mm", e.max * 1000}, {"frames", e.frames}};
}
ordered_json deg(const eval::ValidationStats& e) {
  return {{"rms", e.rms * kDeg}, {"mean", e.mean * kDeg}, {"max", e.max * kDeg}, {"frames", e.frames}};
}

const char* const kAngleNames[] = {"internal_rotation", "upward_rotation", "posterior_tilt"};

double angle_of(const anatomy::ScapulaAngles& a, int k) {
  return k == 0 ? a.internal_rotation : k == 1 ? a.upward_rotation : a.posterior_tilt;
}

}  // namespace

std::string format_validation_json(const eval::ValidationReport& r, const ValidationSettings& s) {
  ordered_json j;
  j["format"] = "rameno-validation";
  j["version"] = 1;
  j["units"] = {{"distances", "mm"}, {"angles", "deg"}};
  j["settings"] = {{"motion", s.motion}, {"static", s.static_trial}, {"static_frames", s.static_frames},
                   {"model", s.model}, {"markers", s.markers}, {"subject", s.subject}, {"hold_out", s.hold_out}};
  j["solve"] = {{"frames", s.frames}, {"converged", s.converged}, {"tracked_marker_rms_mm", s.tracked_rms_m * 1000}};
  j["calibration"] = {{"static_marker_rms_before_mm", s.static_rms_before_m * 1000},
                      {"static_marker_rms_after_mm", s.static_rms_after_m * 1000}};
  ordered_json held = ordered_json::object();
  for (const auto& h : r.held_out) {
    ordered_json e = mm(h.error_m);
    e["site"] = h.site;
    if (h.rigid_floor_m) e["rigid_floor"] = mm(*h.rigid_floor_m);
    held[h.name] = e;
  }
  j["held_out"] = held;
  if (r.scapula) {
    j["scapula_markers"] = {{"AA", r.scapula->aa}, {"TS", r.scapula->ts}, {"AI", r.scapula->ai}};
    j["scapula_deg"] = {{"internal_rotation", deg(r.scapula->internal_rotation)},
                        {"upward_rotation", deg(r.scapula->upward_rotation)},
                        {"posterior_tilt", deg(r.scapula->posterior_tilt)}};
  }
  ordered_json bins = ordered_json::array();
  for (const auto& b : r.bins) {
    ordered_json o = {{"elevation_from_deg", b.from * kDeg}, {"elevation_to_deg", b.to * kDeg}, {"frames", b.frames}};
    ordered_json h = ordered_json::object();
    for (std::size_t k = 0; k < r.held_out.size() && k < b.held_out.size(); ++k) {
      h[r.held_out[k].name] = mm(b.held_out[k]);
      if (k < b.rigid_floor.size() && b.rigid_floor[k]) h[r.held_out[k].name]["rigid_floor"] = mm(*b.rigid_floor[k]);
    }
    o["held_out"] = h;
    if (b.internal_rotation)
      o["scapula_deg"] = {{"internal_rotation", deg(*b.internal_rotation)}, {"upward_rotation", deg(*b.upward_rotation)},
                          {"posterior_tilt", deg(*b.posterior_tilt)}};
    bins.push_back(o);
  }
  j["elevation_bins"] = bins;
  if (!r.no_elevation.empty()) j["elevation_unavailable"] = r.no_elevation;
  return j.dump(2) + "\n";
}

std::string format_validation_text(const eval::ValidationReport& r, const ValidationSettings& s) {
  std::string t = fmt::format("validation of {} (static {}, frames {}), held out: ", s.motion, s.static_trial, s.static_frames);
  for (std::size_t k = 0; k < s.hold_out.size(); ++k) t += (k ? "," : "") + s.hold_out[k];
  t += fmt::format("\ncalibration: static marker RMS {:.1f} mm before, {:.1f} mm after\n", s.static_rms_before_m * 1000,
                   s.static_rms_after_m * 1000);
  t += fmt::format("solve: {} of {} frames converged, tracked markers {:.1f} mm RMS\n", s.converged, s.frames,
                   s.tracked_rms_m * 1000);
  t += "held-out markers, distance from their model Sites (mm):\n";
  t += fmt::format("  {:<22} {:<26} {:>8} {:>8} {:>8} {:>7} {:>12}\n", "marker", "site", "RMS", "median", "max", "frames",
                   "rigid floor");
  bool any_floor = false;
  for (const auto& h : r.held_out) {
    t += fmt::format("  {:<22} {:<26} {:>8.1f} {:>8.1f} {:>8.1f} {:>7} {:>12}\n", h.name, h.site, h.error_m.rms * 1000,
                     h.error_m.median * 1000, h.error_m.max * 1000, h.error_m.frames,
                     h.rigid_floor_m ? fmt::format("{:.1f}", h.rigid_floor_m->rms * 1000) : std::string("-"));
    any_floor = any_floor || h.rigid_floor_m.has_value();
  }
  if (any_floor)
    t += "  (rigid floor: RMS distance of each marker from its Site when the Sites of its segment are fitted rigidly\n"
         "   to the segment's held-out markers frame by frame: the part of the error no pose of a rigid bone avoids)\n";
  if (r.scapula) {
    t += fmt::format("scapulothoracic angles, solved - measured (ISB Y-X-Z; AA {}, TS {}, AI {}; {} frames), deg:\n",
                     r.scapula->aa, r.scapula->ts, r.scapula->ai, r.scapula->frames.size());
    const eval::ValidationStats* st[] = {&r.scapula->internal_rotation, &r.scapula->upward_rotation, &r.scapula->posterior_tilt};
    for (int k = 0; k < 3; ++k)
      t += fmt::format("  {:<18} RMS {:6.1f}  mean {:+6.1f}  max {:6.1f}\n", kAngleNames[k], st[k]->rms * kDeg,
                       st[k]->mean * kDeg, st[k]->max * kDeg);
  }
  if (!r.bins.empty()) {
    t += "per 30 deg of humerothoracic elevation (RMS):\n  elevation   frames";
    for (const auto& h : r.held_out) {
      const std::size_t colon = h.name.rfind(':');  // a subject prefix ("Daphnee:SCAP_AA")
      t += fmt::format(" {:>10}", h.name.substr(colon == std::string::npos ? 0 : colon + 1).substr(0, 10));
    }
    if (r.scapula) t += "   IR deg   UR deg   PT deg";
    t += "\n";
    for (const auto& b : r.bins) {
      t += fmt::format("  {:>3.0f}-{:<3.0f}     {:>6}", b.from * kDeg, b.to * kDeg, b.frames);
      for (const auto& e : b.held_out) t += e.frames ? fmt::format(" {:>7.1f} mm", e.rms * 1000) : fmt::format(" {:>10}", "-");
      if (b.internal_rotation) {
        for (const auto* e : {&*b.internal_rotation, &*b.upward_rotation, &*b.posterior_tilt})
          t += e->frames ? fmt::format(" {:>8.1f}", e->rms * kDeg) : fmt::format(" {:>8}", "-");
      }
      t += "\n";
    }
  } else if (!r.no_elevation.empty()) {
    t += "no humerothoracic elevation bins: " + r.no_elevation + "\n";
  }
  return t;
}

std::string format_validation_svg(const eval::ValidationReport& r, const ValidationSettings& s) {
  if (!r.scapula || r.scapula->frames.empty()) return {};
  const auto& fr = r.scapula->frames;
  // Three panels, one an angle: measured (dots) and solved (line) against elevation.
  const int w = 900, panel_h = 220, top = 40, left = 70, right = 34, gap = 30;
  const int h = top + 3 * panel_h + 2 * gap + 50;
  double e_max = 0.0;
  for (const auto& f : fr) e_max = std::max(e_max, f.elevation * kDeg);
  e_max = std::max(30.0, std::ceil(e_max / 30.0) * 30.0);
  std::string o = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} {1}\" "
      "font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      "<text x=\"{2}\" y=\"22\" font-size=\"15\">{3}: scapula measured (dots) and solved (line) against humerothoracic "
      "elevation</text>\n",
      w, h, left, s.motion);
  std::vector<std::size_t> order(fr.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return fr[a].elevation < fr[b].elevation; });
  const std::size_t stride = std::max<std::size_t>(1, fr.size() / 600);  // at most ~600 points a series
  for (int k = 0; k < 3; ++k) {
    const int y0 = top + k * (panel_h + gap);
    double lo = 1e9, hi = -1e9;
    for (const auto& f : fr) {
      for (const double v : {angle_of(f.measured, k) * kDeg, angle_of(f.solved, k) * kDeg}) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
    // Ticks every 5, 10 or 20 degrees, at most six of them.
    double step = 5.0;
    while ((hi - lo) / step > 5.0) step *= 2.0;
    lo = std::floor(lo / step) * step;
    hi = std::max(lo + step, std::ceil(hi / step) * step);
    auto X = [&](double e) { return left + (w - left - right) * e / e_max; };
    auto Y = [&](double v) { return y0 + panel_h - panel_h * (v - lo) / (hi - lo); };
    o += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#999\"/>\n", left, y0,
                     w - left - right, panel_h);
    for (double v = lo; v <= hi + 1e-9; v += step)
      o += fmt::format("<text x=\"{}\" y=\"{:.1f}\" text-anchor=\"end\">{:.0f}</text>\n", left - 6, Y(v) + 4, v);
    o += fmt::format("<text x=\"{}\" y=\"{}\" transform=\"rotate(-90 {} {})\" text-anchor=\"middle\">{} (deg)</text>\n",
                     18, y0 + panel_h / 2, 18, y0 + panel_h / 2, kAngleNames[k]);
    std::string dots, line;
    for (std::size_t i = 0; i < order.size(); i += stride) {
      const auto& f = fr[order[i]];
      dots += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"1.6\"/>", X(f.elevation * kDeg), Y(angle_of(f.measured, k) * kDeg));
      line += fmt::format("{}{:.1f},{:.1f}", line.empty() ? "" : " ", X(f.elevation * kDeg), Y(angle_of(f.solved, k) * kDeg));
    }
    o += "<g fill=\"#1f77b4\">" + dots + "</g>\n";
    o += "<polyline fill=\"none\" stroke=\"#d62728\" stroke-width=\"1.5\" points=\"" + line + "\"/>\n";
  }
  const int yb = top + 3 * panel_h + 2 * gap;
  for (double e = 0; e <= e_max + 1e-9; e += 30.0)
    o += fmt::format("<text x=\"{:.1f}\" y=\"{}\" text-anchor=\"middle\">{:.0f}</text>\n",
                     left + (w - left - right) * e / e_max, yb + 16, e);
  o += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">humerothoracic elevation (deg)</text>\n",
                   left + (w - left - right) / 2, yb + 36);
  o += "</svg>\n";
  return o;
}

std::string format_validation_csv(const eval::ValidationReport& r) {
  if (!r.scapula || r.scapula->frames.empty()) return {};
  std::string o =
      "# rameno validation: the scapula per frame; angles in degrees, ISB scapulothoracic Y-X-Z (Wu et al. 2005) "
      "relative to the solved thorax; humerothoracic plane of elevation and elevation of the solved humerus\n"
      "frame,ht_plane_of_elevation,ht_elevation,measured.internal_rotation,measured.upward_rotation,"
      "measured.posterior_tilt,solved.internal_rotation,solved.upward_rotation,solved.posterior_tilt\n";
  for (const auto& f : r.scapula->frames) {
    o += fmt::format("{},{:.4f},{:.4f}", f.frame, f.plane * kDeg, f.elevation * kDeg);
    for (const auto* a : {&f.measured, &f.solved})
      for (int k = 0; k < 3; ++k) o += fmt::format(",{:.4f}", angle_of(*a, k) * kDeg);
    o += '\n';
  }
  return o;
}

Result<void> write_validation_outputs(const std::string& outdir, const eval::ValidationReport& r,
                                      const ValidationSettings& s, const std::vector<std::string>& inputs,
                                      std::vector<std::string>* written) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(outdir, ec);
  const fs::path dir(outdir);
  auto write = [&](const char* name, const std::string& text) -> Result<void> {
    const std::string path = (dir / name).string();
    if (auto e = io::write_file_atomic(path, text, inputs); !e) return e;
    if (written) written->push_back(path);
    return {};
  };
  if (auto e = write("validation.json", format_validation_json(r, s)); !e) return e;
  if (auto e = write("validation.txt", format_validation_text(r, s)); !e) return e;
  if (const std::string svg = format_validation_svg(r, s); !svg.empty())
    if (auto e = write("validation.svg", svg); !e) return e;
  if (const std::string csv = format_validation_csv(r); !csv.empty())
    if (auto e = write("validation.csv", csv); !e) return e;
  return {};
}

}  // namespace rameno::report
