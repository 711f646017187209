#include "rameno/report/experiment.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>

#include "json_blocks.hpp"
#include "rameno/io/result.hpp"
#include "rameno/math/angle.hpp"

namespace rameno::report {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const char* kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b",
                          "#e377c2", "#7f7f7f", "#bcbd22", "#17becf", "#393b79", "#637939"};

std::string csv_name(const eval::Series& s, const eval::Configuration& c) { return "frames/" + s.id + "-" + c.name + ".csv"; }

// Iterations against frame number, one line per configuration, log scale (1 to the cap).
std::string iterations_svg(const std::string& trial, const eval::Series& s, const std::vector<const ExperimentRun*>& runs, int cap) {
  const double w = 900, h = 480, left = 70, right = 150, top = 40, bottom = 55;
  const double pw = w - left - right, ph = h - top - bottom;
  std::int64_t f0 = 0, f1 = 1;
  bool first = true;
  for (const ExperimentRun* r : runs)
    for (const auto& f : r->frames) {
      if (first) f0 = f1 = f.frame, first = false;
      f0 = std::min(f0, f.frame);
      f1 = std::max(f1, f.frame);
    }
  if (f1 <= f0) f1 = f0 + 1;
  const double ymax = std::log10(static_cast<double>(cap));
  auto X = [&](double frame) { return left + pw * (frame - static_cast<double>(f0)) / static_cast<double>(f1 - f0); };
  auto Y = [&](double it) { return top + ph * (1.0 - std::log10(std::max(it, 1.0)) / ymax); };
  std::string o = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} {1}\" "
      "font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"{0}\" height=\"{1}\" fill=\"white\"/>\n",
      w, h);
  o += fmt::format("<text x=\"{}\" y=\"22\" font-size=\"15\" text-anchor=\"middle\">{}: iterations per frame, series {} ({})</text>\n",
                   left + pw / 2, trial, s.id, s.title);
  // Axes, grid and ticks.
  o += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"black\"/>\n", left, top, pw, ph);
  for (int e = 0; std::pow(10.0, e) <= cap + 0.5; ++e) {
    const double v = std::pow(10.0, e), y = Y(v);
    o += fmt::format("<line x1=\"{}\" y1=\"{:.1f}\" x2=\"{}\" y2=\"{:.1f}\" stroke=\"#ddd\"/>\n", left, y, left + pw, y);
    o += fmt::format("<text x=\"{}\" y=\"{:.1f}\" text-anchor=\"end\">{}</text>\n", left - 6, y + 4, static_cast<int>(v));
  }
  const std::int64_t step = (f1 - f0) > 600 ? 100 : (f1 - f0) > 120 ? 50 : 10;
  for (std::int64_t t = (f0 + step - 1) / step * step; t <= f1; t += step) {
    const double x = X(static_cast<double>(t));
    o += fmt::format("<line x1=\"{:.1f}\" y1=\"{}\" x2=\"{:.1f}\" y2=\"{}\" stroke=\"black\"/>\n", x, top + ph, x, top + ph + 5);
    o += fmt::format("<text x=\"{:.1f}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n", x, top + ph + 19, t);
  }
  o += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">frame number</text>\n", left + pw / 2, h - 12);
  o += fmt::format("<text transform=\"translate(18 {}) rotate(-90)\" text-anchor=\"middle\">iterations (log scale, 0 drawn at 1; {} = "
                   "not converged)</text>\n",
                   top + ph / 2, cap);
  // One polyline per configuration; failed frames marked by a cross at the cap.
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const char* colour = kPalette[k % std::size(kPalette)];
    std::string pts;
    for (const auto& f : runs[k]->frames) {
      const int it = f.converged ? f.iterations : cap;
      pts += fmt::format("{:.1f},{:.1f} ", X(static_cast<double>(f.frame)), Y(it));
    }
    o += fmt::format("<polyline fill=\"none\" stroke=\"{}\" stroke-width=\"1.3\" points=\"{}\"/>\n", colour, pts);
    for (const auto& f : runs[k]->frames)
      if (!f.converged) {
        const double x = X(static_cast<double>(f.frame)), y = Y(cap);
        o += fmt::format("<path d=\"M{:.1f} {:.1f}l6 6m0 -6l-6 6\" stroke=\"{}\"/>\n", x - 3, y - 3, colour);
      }
    const double ly = top + 10 + 18.0 * static_cast<double>(k);
    o += fmt::format("<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{}\" stroke-width=\"2\"/>\n", left + pw + 12, ly,
                     left + pw + 36, ly, colour);
    o += fmt::format("<text x=\"{}\" y=\"{}\">{}</text>\n", left + pw + 42, ly + 4, s.configurations[k].name);
  }
  o += "</svg>\n";
  return o;
}

// The per-frame CSV of one configuration over every trial.
std::string frames_csv(const ExperimentResults& res, std::size_t s, std::size_t c) {
  std::string csv = "trial,frame,time_s,iterations,converged,counted_iterations,max_residual_mm," + realism_csv_header() + "\n";
  for (std::size_t t = 0; t < res.trials.size(); ++t) {
    const ExperimentRun& r = res.runs[s][c][t];
    for (std::size_t f = 0; f < r.frames.size(); ++f) {
      const auto& fr = r.frames[f];
      csv += fmt::format("{},{},{:.6f},{},{},{},{:.3f},", res.trials[t].name, fr.frame, fr.time, fr.iterations,
                         fr.converged ? 1 : 0,
                         fr.converged ? std::min(fr.iterations, eval::kThesisMaxIterations) : eval::kThesisMaxIterations,
                         1000 * r.residual_m[f]);
      csv += r.realism ? realism_csv_fields(r.realism->frames[f]) : std::string();
      csv += "\n";
    }
  }
  return csv;
}

json series_json(const ExperimentResults& res, std::size_t si) {
  const eval::Series& s = *res.series[si];
  json js = {{"id", s.id}, {"title", s.title}, {"method", s.method}, {"stiffness", std::string(anatomy::to_string(s.stiffness))},
             {"limits", std::string(eval::limits_name(s.limits))},
             {"thesis_table", s.thesis_table.empty() ? json(nullptr) : json(s.thesis_table)}, {"note", s.note}};
  json jconfigs = json::array();
  for (std::size_t c = 0; c < s.configurations.size(); ++c) {
    const eval::Configuration& conf = s.configurations[c];
    json jcells = json::object();
    for (std::size_t t = 0; t < res.trials.size(); ++t) {
      const ExperimentRun& r = res.runs[si][c][t];
      const std::string& trial = res.trials[t].name;
      const auto thesis = s.thesis_table.empty() ? std::nullopt : eval::thesis_cell(s.thesis_table, conf.name, trial);
      json cell = {{"frames", r.cell.frames}, {"failed", r.cell.failed}, {"mean", r.cell.mean},
                   {"min", r.cell.min}, {"max", r.cell.max}, {"text", eval::format_cell(r.cell)},
                   {"thesis", thesis ? json(*thesis) : json(nullptr)}, {"solve_seconds", r.solve_seconds}};
      cell["realism"] = r.realism ? realism_json(*r.realism, eval::kScapularSlideThreshold_m) : json(nullptr);
      jcells[trial] = cell;
    }
    jconfigs.push_back({{"name", conf.name}, {"effectors", conf.effectors}, {"csv", csv_name(s, conf)}, {"cells", jcells}});
  }
  js["configurations"] = jconfigs;
  return js;
}

json results_json(const ExperimentResults& res, const std::vector<std::string>& plots) {
  json results;
  results["protocol"] = {{"name", "thesis"},
                         {"chain", {eval::kThesisChainJoints[0], eval::kThesisChainJoints[1], eval::kThesisChainJoints[2]}},
                         {"tolerance_m", eval::kThesisTolerance_m},
                         {"max_iterations", eval::kThesisMaxIterations},
                         {"frames", eval::kThesisFrames},
                         {"start", "rest"},
                         {"solver", std::string(ik::solver_kind_name(res.solver))},
                         {"placement", "rigid"},
                         {"markers", res.markers_path},
                         {"failed_frames_count_as", eval::kThesisMaxIterations},
                         {"threads", res.threads}};
  json jtrials = json::array();
  for (const auto& t : res.trials)
    jtrials.push_back({{"name", t.name}, {"file", t.path}, {"model", t.model_path},
                       {"truth", t.truth_path ? json(*t.truth_path) : json(nullptr)},
                       {"frames_selected", t.frames_selected}});
  results["trials"] = jtrials;
  json jseries = json::array();
  for (std::size_t s = 0; s < res.series.size(); ++s) jseries.push_back(series_json(res, s));
  results["series"] = jseries;
  results["plots"] = plots;
  results["wall_seconds"] = res.wall_seconds;
  return results;
}

std::string tables_intro(const ExperimentResults& res) {
  std::string md = "# rameno experiment: the thesis's chapter 9 protocol\n\n";
  md += fmt::format(
      "Chain SC–AC–GH, end effectors D (r_deltoid), EL (r_elbow_lat), EM (r_elbow_med); every EE within {} cm; at most "
      "{} iterations; frames {} ({} per trial), each from the rest pose; solver {}. Cells: mean iterations (min–max); "
      "where frames failed, `mean (min–N) failed`, the mean counting each failed frame at {}. Columns marked *thesis* "
      "are the thesis's tables, measured on real Qualisys trials of one subject; ours are the trials given here.\n\n",
      eval::kThesisTolerance_m * 100, eval::kThesisMaxIterations, eval::kThesisFrames,
      res.trials.empty() ? 0 : res.trials.front().frames_selected, ik::solver_kind_name(res.solver),
      eval::kThesisMaxIterations);
  md += "Realism cells: RMS error against the published rhythm (combined Ludewig 2009 / de Groot & Brand 2001) of "
        "scapular upward rotation / posterior tilt / protraction in degrees · TS / AI position error in mm (against "
        "the truth where the trial has one, else against the rhythm's TS and AI) · frames whose AI–spine distance "
        "leaves the rhythm's ±15 mm (when any). docs/EXPERIMENTS.md defines them.\n\n";
  return md;
}

// One series' two tables (iterations, then realism) and its plot links.
std::string series_tables(const ExperimentResults& res, std::size_t si) {
  const eval::Series& s = *res.series[si];
  const auto& trials = res.trials;
  std::string md = fmt::format("## Series {}: {}\n\n", s.id, s.title);
  if (!s.thesis_table.empty()) md += fmt::format("Thesis: table {}.\n\n", s.thesis_table);
  if (!s.note.empty()) md += s.note + "\n\n";
  md += "| configuration |";
  std::string rule = "|---|";
  for (const auto& td : trials) {
    md += " " + td.name + " |";
    rule += "---|";
    if (!s.thesis_table.empty()) {
      md += " " + td.name + " *thesis* |";
      rule += "---|";
    }
  }
  md += "\n" + rule + "\n";
  for (std::size_t c = 0; c < s.configurations.size(); ++c) {
    md += "| " + s.configurations[c].name + " |";
    for (std::size_t t = 0; t < trials.size(); ++t) {
      md += " " + eval::format_cell(res.runs[si][c][t].cell) + " |";
      if (!s.thesis_table.empty())
        md += " " + eval::thesis_cell(s.thesis_table, s.configurations[c].name, trials[t].name).value_or("-") + " |";
    }
    md += "\n";
  }
  md += fmt::format("\nRealism, series {} (upward rotation / tilt / protraction ° RMS vs the rhythm · TS / AI mm):\n\n", s.id);
  md += "| configuration |";
  rule = "|---|";
  for (const auto& td : trials) {
    md += " " + td.name + " |";
    rule += "---|";
  }
  md += "\n" + rule + "\n";
  for (std::size_t c = 0; c < s.configurations.size(); ++c) {
    md += "| " + s.configurations[c].name + " |";
    for (std::size_t t = 0; t < trials.size(); ++t) md += " " + realism_cell(res.runs[si][c][t]) + " |";
    md += "\n";
  }
  md += "\nPlots: ";
  for (std::size_t t = 0; t < trials.size(); ++t)
    md += fmt::format("{}[{}](plots/{}-{}.svg)", t ? ", " : "", trials[t].name, trials[t].name, s.id);
  return md + "\n\n";
}

}  // namespace

std::string realism_cell(const ExperimentRun& r) {
  if (!r.realism) return "-";
  const auto& s = r.realism->summary;
  const auto deg = [](double v) { return math::rad_to_deg(v); };
  std::string c = fmt::format("{:.0f}/{:.0f}/{:.0f}°", deg(s.scapula_upward_rotation.rms), deg(s.scapula_posterior_tilt.rms),
                              deg(s.scapula_protraction.rms));
  if (s.truth_ts && s.truth_ai) c += fmt::format(" · {:.0f}/{:.0f} mm", 1000 * s.truth_ts->rms, 1000 * s.truth_ai->rms);
  else c += fmt::format(" · {:.0f}/{:.0f} mm", 1000 * s.ts_from_rhythm.rms, 1000 * s.ai_from_rhythm.rms);
  if (s.ai_spine_out_of_range > 0) c += fmt::format(" · {} AI", s.ai_spine_out_of_range);
  return c;
}

Result<void> write_experiment(const std::string& outdir, const ExperimentResults& res,
                              const std::vector<std::string>& inputs) {
  if (auto e = io::create_output_folder(outdir); !e) return e.error();
  for (const char* sub : {"frames", "plots"})
    if (auto e = io::create_output_folder((fs::path(outdir) / sub).string()); !e) return e.error();
  const auto write = [&](const std::string& name, const std::string& text) {
    return io::write_file_atomic((fs::path(outdir) / name).string(), text, inputs);
  };
  std::string md = tables_intro(res);
  std::vector<std::string> plots;
  for (std::size_t s = 0; s < res.series.size(); ++s) {
    const eval::Series& series = *res.series[s];
    for (std::size_t c = 0; c < series.configurations.size(); ++c)
      if (auto e = write(csv_name(series, series.configurations[c]), frames_csv(res, s, c)); !e) return e;
    md += series_tables(res, s);
    // One plot per trial: iterations against frame number (§9.3.1).
    for (std::size_t t = 0; t < res.trials.size(); ++t) {
      std::vector<const ExperimentRun*> rs;
      for (std::size_t c = 0; c < series.configurations.size(); ++c) rs.push_back(&res.runs[s][c][t]);
      const std::string name = "plots/" + res.trials[t].name + "-" + series.id + ".svg";
      if (auto e = write(name, iterations_svg(res.trials[t].name, series, rs, eval::kThesisMaxIterations)); !e) return e;
      plots.push_back(name);
    }
  }
  md += fmt::format("Wall time: {:.1f} s on {} thread(s).\n", res.wall_seconds, res.threads);
  if (auto e = write("results.json", results_json(res, plots).dump(2) + "\n"); !e) return e;
  return write("tables.md", md);
}

}  // namespace rameno::report
