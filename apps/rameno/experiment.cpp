// rameno experiment TRIAL... [--protocol thesis] [--series all|9.1|…] -o OUTDIR: the thesis's
// chapter 9 protocol (SPEC §14, docs/EXPERIMENTS.md) on every trial, with posture realism.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <thread>

#include "command.hpp"
#include "common.hpp"
#include "realism_summary.hpp"
#include "solve_setup.hpp"
#include "rameno/eval/experiment.hpp"
#include "rameno/eval/realism.hpp"
#include "rameno/io/marker_set.hpp"
#include "rameno/io/realism_json.hpp"
#include "rameno/io/result.hpp"
#include "rameno/io/truth.hpp"
#include "rameno/ik/trial_solver.hpp"

namespace rameno::cli {
namespace {

struct ExperimentArgs {
  std::vector<std::string> trials;
  std::string protocol = "thesis", series = "all", outdir, model = "subject", markers = "thesis", solver = "ccd";
  int threads = 0;
  bool quiet = false;
};

// A trial and what is fixed for it: the model, the markers bound to it, its truth.
struct TrialData {
  std::string name, path, model_path;
  model::Skeleton skeleton;
  mocap::MarkerTrial trial;
  std::optional<mocap::GroundTruth> truth;
  BoundMarkers bound;
  std::map<std::string, JointModelChoice> joints;  // by "stiffness/limits"
};

// The outcome of one configuration on one trial.
struct Run {
  eval::Cell cell;
  std::vector<ik::FrameResult> frames;
  std::vector<double> residual_m;                 // per frame, the chain's largest EE distance
  std::optional<eval::RealismReport> realism;
  double solve_seconds = 0.0;
};

const char* kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b",
                          "#e377c2", "#7f7f7f", "#bcbd22", "#17becf", "#393b79", "#637939"};

std::string csv_name(const eval::Series& s, const eval::Configuration& c) { return "frames/" + s.id + "-" + c.name + ".csv"; }

// Iterations against frame number, one line per configuration, log scale (1 to the cap).
std::string iterations_svg(const std::string& trial, const eval::Series& s, const std::vector<const Run*>& runs, int cap) {
  const double w = 900, h = 480, left = 70, right = 150, top = 40, bottom = 55;
  const double pw = w - left - right, ph = h - top - bottom;
  std::int64_t f0 = 0, f1 = 1;
  bool first = true;
  for (const Run* r : runs)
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

std::string realism_cell(const Run& r) {
  if (!r.realism) return "-";
  const auto& s = r.realism->summary;
  auto deg = [](double v) { return v * 180.0 / 3.14159265358979323846; };
  std::string c = fmt::format("{:.0f}/{:.0f}/{:.0f}°", deg(s.scapula_upward_rotation.rms), deg(s.scapula_posterior_tilt.rms),
                              deg(s.scapula_protraction.rms));
  if (s.truth_ts && s.truth_ai) c += fmt::format(" · {:.0f}/{:.0f} mm", 1000 * s.truth_ts->rms, 1000 * s.truth_ai->rms);
  else c += fmt::format(" · {:.0f}/{:.0f} mm", 1000 * s.ts_from_rhythm.rms, 1000 * s.ai_from_rhythm.rms);
  if (s.ai_spine_out_of_range > 0) c += fmt::format(" · {} AI", s.ai_spine_out_of_range);
  return c;
}

void write(const std::filesystem::path& p, const std::string& text, const std::vector<std::string>& inputs) {
  if (auto e = io::write_file_atomic(p.string(), text, inputs)) throw Failure(*e);
}

void run(const ExperimentArgs& a) {
  namespace fs = std::filesystem;
  if (a.protocol != "thesis") throw UsageError("--protocol: only \"thesis\" (chapter 9) is defined, not \"" + a.protocol + "\"");
  std::string why;
  const auto selected = eval::select_series(a.series, &why);
  if (!selected) throw UsageError("--series: " + why);
  const auto solver = ik::parse_solver_kind(a.solver);
  if (!solver) throw UsageError("--solver must be ccd, dls or jt, not \"" + a.solver + "\"");
  const int threads = a.threads > 0 ? a.threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const auto t_start = std::chrono::steady_clock::now();

  // Trials, named by file stem.
  std::vector<std::unique_ptr<TrialData>> trials;
  std::vector<std::string> inputs;
  const std::string set_path = resolve_markerset_path(a.markers);
  std::vector<io::Warning> warnings;
  auto set = io::load_marker_set(set_path, &warnings);
  if (!set.ok()) throw Failure(set.error().to_string());
  inputs.push_back(set_path);
  for (const auto& path : a.trials) {
    auto td = std::make_unique<TrialData>();
    td->name = fs::path(path).stem().string();
    for (const auto& other : trials)
      if (other->name == td->name) throw UsageError("two trials are named " + td->name + " (trials are named by file stem)");
    td->path = path;
    if (a.model == "subject") {
      const std::string subject = io::subject_path_for(path);
      std::error_code ec;
      td->model_path = fs::is_regular_file(subject, ec) ? subject : resolve_model_path("default");
    } else {
      td->model_path = resolve_model_path(a.model);
    }
    td->skeleton = load_model(td->model_path, true);
    td->trial = load_trial(path, {}, a.quiet);
    td->truth = load_truth_for(path, a.quiet);
    warnings.clear();
    const io::MarkerBinding bound = io::resolve_marker_set(*set, td->skeleton, td->trial, &warnings);
    td->bound = bind_markers(bound, {});
    inputs.push_back(path);
    inputs.push_back(td->model_path);
    if (td->truth) inputs.push_back(io::truth_path_for(path));
    trials.push_back(std::move(td));
  }
  fs::create_directories(fs::path(a.outdir) / "frames");
  fs::create_directories(fs::path(a.outdir) / "plots");

  const ik::FrameSelection frames = eval::thesis_frames();
  std::size_t total = 0, done = 0;
  for (const auto* s : *selected) total += s->configurations.size();

  nlohmann::json results;
  results["protocol"] = {{"name", "thesis"},
                         {"chain", {eval::kThesisChainJoints[0], eval::kThesisChainJoints[1], eval::kThesisChainJoints[2]}},
                         {"tolerance_m", eval::kThesisTolerance_m},
                         {"max_iterations", eval::kThesisMaxIterations},
                         {"frames", eval::kThesisFrames},
                         {"start", "rest"},
                         {"solver", std::string(ik::solver_kind_name(*solver))},
                         {"placement", "rigid"},
                         {"markers", set_path},
                         {"failed_frames_count_as", eval::kThesisMaxIterations},
                         {"threads", threads}};
  nlohmann::json jtrials = nlohmann::json::array();
  for (const auto& t : trials)
    jtrials.push_back({{"name", t->name}, {"file", t->path}, {"model", t->model_path},
                       {"truth", t->truth ? nlohmann::json(io::truth_path_for(t->path)) : nlohmann::json(nullptr)},
                       {"frames_selected", frames.pick(t->trial).size()}});
  results["trials"] = jtrials;
  nlohmann::json jseries = nlohmann::json::array();

  std::string md = "# rameno experiment: the thesis's chapter 9 protocol\n\n";
  md += fmt::format(
      "Chain SC–AC–GH, end effectors D (r_deltoid), EL (r_elbow_lat), EM (r_elbow_med); every EE within {} cm; at most "
      "{} iterations; frames {} ({} per trial), each from the rest pose; solver {}. Cells: mean iterations (min–max); "
      "where frames failed, `mean (min–N) failed`, the mean counting each failed frame at {}. Columns marked *thesis* "
      "are the thesis's tables, measured on real Qualisys trials of one subject; ours are the trials given here.\n\n",
      eval::kThesisTolerance_m * 100, eval::kThesisMaxIterations, eval::kThesisFrames,
      trials.empty() ? 0 : frames.pick(trials.front()->trial).size(), ik::solver_kind_name(*solver),
      eval::kThesisMaxIterations);
  md += "Realism cells: RMS error against the published rhythm (combined Ludewig 2009 / de Groot & Brand 2001) of "
        "scapular upward rotation / posterior tilt / protraction in degrees · TS / AI position error in mm (against "
        "the truth where the trial has one, else against the rhythm's TS and AI) · frames whose AI–spine distance "
        "leaves the rhythm's ±15 mm (when any). docs/EXPERIMENTS.md defines them.\n\n";

  std::vector<std::string> plots;
  for (const eval::Series* s : *selected) {
    std::vector<std::vector<Run>> runs(s->configurations.size(), std::vector<Run>(trials.size()));
    nlohmann::json js = {{"id", s->id}, {"title", s->title}, {"method", s->method}, {"stiffness", s->stiffness},
                         {"limits", s->limits},
                         {"thesis_table", s->thesis_table.empty() ? nlohmann::json(nullptr) : nlohmann::json(s->thesis_table)},
                         {"note", s->note}};
    nlohmann::json jconfigs = nlohmann::json::array();
    for (std::size_t c = 0; c < s->configurations.size(); ++c) {
      const eval::Configuration& conf = s->configurations[c];
      std::string csv = "trial,frame,time_s,iterations,converged,counted_iterations,max_residual_mm," + io::realism_csv_header() + "\n";
      nlohmann::json jcells = nlohmann::json::object();
      std::string progress;
      for (std::size_t t = 0; t < trials.size(); ++t) {
        TrialData& td = *trials[t];
        const std::string key = s->stiffness + "/" + s->limits;
        auto it = td.joints.find(key);
        if (it == td.joints.end()) it = td.joints.emplace(key, build_joints(td.skeleton, s->stiffness, s->limits, true)).first;
        const anatomy::DofModel& dofs = it->second.built.dofs;
        ik::ChainSpec spec;
        spec.name = "shoulder";
        for (auto j : eval::kThesisChainJoints) spec.joints.emplace_back(j);
        spec.effectors = conf.effectors;
        ik::Plan plan;
        try {
          plan = ik::make_plan(td.skeleton, dofs, td.bound.bindings, {spec}, ik::PlacementMethod::rigid, td.trial.marker_names);
        } catch (const std::invalid_argument& e) {
          throw Failure(td.path + ": " + e.what());
        }
        ik::TrialSolveOptions opt;
        opt.ccd.tolerance_m = eval::kThesisTolerance_m;
        opt.ccd.max_iterations = eval::kThesisMaxIterations;
        opt.ccd.mode = s->mode;
        opt.solver = *solver;
        opt.frames = frames;
        opt.threads = threads;
        opt.start = ik::StartPose::rest;
        Run& r = runs[c][t];
        const ik::TrialSolution sol = ik::solve_trial(td.skeleton, dofs, plan, td.trial, opt);
        r.frames = sol.frames;
        r.solve_seconds = sol.solve_seconds;
        std::vector<eval::FrameOutcome> outcomes;
        for (std::size_t f = 0; f < sol.frames.size(); ++f) {
          outcomes.push_back({sol.frames[f].iterations, sol.frames[f].converged});
          r.residual_m.push_back(sol.chain_count ? sol.chain_reports[f * sol.chain_count].max_residual_m()
                                                 : std::numeric_limits<double>::quiet_NaN());
        }
        r.cell = eval::make_cell(outcomes);
        r.realism = eval::evaluate_realism(td.skeleton, dofs, td.trial, sol, td.truth ? &*td.truth : nullptr);
        for (std::size_t f = 0; f < sol.frames.size(); ++f) {
          const auto& fr = sol.frames[f];
          csv += fmt::format("{},{},{:.6f},{},{},{},{:.3f},", td.name, fr.frame, fr.time, fr.iterations, fr.converged ? 1 : 0,
                             fr.converged ? std::min(fr.iterations, eval::kThesisMaxIterations) : eval::kThesisMaxIterations,
                             1000 * r.residual_m[f]);
          csv += r.realism ? io::realism_csv_fields(r.realism->frames[f]) : std::string();
          csv += "\n";
        }
        const auto thesis = s->thesis_table.empty() ? std::nullopt : eval::thesis_cell(s->thesis_table, conf.name, td.name);
        nlohmann::json cell = {{"frames", r.cell.frames}, {"failed", r.cell.failed}, {"mean", r.cell.mean},
                               {"min", r.cell.min}, {"max", r.cell.max}, {"text", eval::format_cell(r.cell)},
                               {"thesis", thesis ? nlohmann::json(*thesis) : nlohmann::json(nullptr)},
                               {"solve_seconds", r.solve_seconds}};
        cell["realism"] = r.realism ? io::realism_json(*r.realism, eval::kScapularSlideThreshold_m) : nlohmann::json(nullptr);
        jcells[td.name] = cell;
        progress += fmt::format("  {} {}", td.name, eval::format_cell(r.cell));
      }
      write(fs::path(a.outdir) / csv_name(*s, conf), csv, inputs);
      jconfigs.push_back({{"name", conf.name}, {"effectors", conf.effectors}, {"csv", csv_name(*s, conf)}, {"cells", jcells}});
      ++done;
      if (!a.quiet) std::cerr << fmt::format("[{}/{}] {} {}:{}\n", done, total, s->id, conf.name, progress);
    }
    js["configurations"] = jconfigs;

    // tables.md: iterations, then realism.
    md += fmt::format("## Series {}: {}\n\n", s->id, s->title);
    if (!s->thesis_table.empty()) md += fmt::format("Thesis: table {}.\n\n", s->thesis_table);
    if (!s->note.empty()) md += s->note + "\n\n";
    md += "| configuration |";
    std::string rule = "|---|";
    for (const auto& td : trials) {
      md += " " + td->name + " |";
      rule += "---|";
      if (!s->thesis_table.empty()) {
        md += " " + td->name + " *thesis* |";
        rule += "---|";
      }
    }
    md += "\n" + rule + "\n";
    for (std::size_t c = 0; c < s->configurations.size(); ++c) {
      md += "| " + s->configurations[c].name + " |";
      for (std::size_t t = 0; t < trials.size(); ++t) {
        md += " " + eval::format_cell(runs[c][t].cell) + " |";
        if (!s->thesis_table.empty())
          md += " " + eval::thesis_cell(s->thesis_table, s->configurations[c].name, trials[t]->name).value_or("-") + " |";
      }
      md += "\n";
    }
    md += fmt::format("\nRealism, series {} (upward rotation / tilt / protraction ° RMS vs the rhythm · TS / AI mm):\n\n",
                      s->id);
    md += "| configuration |";
    rule = "|---|";
    for (const auto& td : trials) {
      md += " " + td->name + " |";
      rule += "---|";
    }
    md += "\n" + rule + "\n";
    for (std::size_t c = 0; c < s->configurations.size(); ++c) {
      md += "| " + s->configurations[c].name + " |";
      for (std::size_t t = 0; t < trials.size(); ++t) md += " " + realism_cell(runs[c][t]) + " |";
      md += "\n";
    }
    md += "\n";

    // One plot per trial: iterations against frame number (§9.3.1).
    for (std::size_t t = 0; t < trials.size(); ++t) {
      std::vector<const Run*> rs;
      for (std::size_t c = 0; c < s->configurations.size(); ++c) rs.push_back(&runs[c][t]);
      const std::string name = "plots/" + trials[t]->name + "-" + s->id + ".svg";
      write(fs::path(a.outdir) / name, iterations_svg(trials[t]->name, *s, rs, eval::kThesisMaxIterations), inputs);
      plots.push_back(name);
    }
    md += "Plots: ";
    for (std::size_t t = 0; t < trials.size(); ++t)
      md += fmt::format("{}[{}](plots/{}-{}.svg)", t ? ", " : "", trials[t]->name, trials[t]->name, s->id);
    md += "\n\n";
    jseries.push_back(js);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  results["series"] = jseries;
  results["plots"] = plots;
  results["wall_seconds"] = wall;
  md += fmt::format("Wall time: {:.1f} s on {} thread(s).\n", wall, threads);
  write(fs::path(a.outdir) / "results.json", results.dump(2) + "\n", inputs);
  write(fs::path(a.outdir) / "tables.md", md, inputs);
  if (!a.quiet)
    std::cout << fmt::format("{} series, {} configurations, {} trial(s) in {:.1f} s; wrote {}, {} and {}/frames, {}/plots\n",
                             selected->size(), total, trials.size(), wall, (fs::path(a.outdir) / "tables.md").string(),
                             (fs::path(a.outdir) / "results.json").string(), a.outdir, a.outdir);
}

const bool registered = register_command(Command{
    "experiment", "Run the thesis's chapter 9 experiments on trials, with posture realism (docs/EXPERIMENTS.md)",
    [](CLI::App& sub) -> std::function<void()> {
      auto a = std::make_shared<ExperimentArgs>();
      sub.add_option("TRIAL", a->trials, "Marker trials (.tsv, .trc, .c3d); each is named by its file stem")->required();
      sub.add_option("--protocol", a->protocol, "The protocol: thesis (chapter 9, SPEC §14)")->capture_default_str();
      sub.add_option("--series", a->series,
                     "all, or a comma-separated list of 9.1 … 9.6, model1-9.1 … model2-9.3, model1, model2")
          ->capture_default_str();
      sub.add_option("--model", a->model,
                     "subject (TRIAL.subject.x3d when there is one, else the default humanoid), default, or a model file")
          ->capture_default_str();
      sub.add_option("--markers", a->markers, "Marker set file, or a bundled set: thesis, isb, thesis-scapula, ktk-wheelchair")->capture_default_str();
      sub.add_option("--solver", a->solver, "ccd (the thesis's), dls or jt (ik/dls.hpp)")->capture_default_str();
      sub.add_option("--threads", a->threads, "Frames solved in parallel (0: one per core)")
          ->check(CLI::Range(0, 1024))
          ->capture_default_str();
      sub.add_flag("--quiet", a->quiet, "No progress lines on stderr, no summary on stdout");
      sub.add_option("-o,--output", a->outdir, "Output folder (tables.md, results.json, frames/*.csv, plots/*.svg)")
          ->required();
      return [a] { run(*a); };
    }});

}  // namespace
}  // namespace rameno::cli
