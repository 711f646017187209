// rameno batch MANIFEST -o OUTDIR: many trials, each solved (after a calibration when the row names
// a static trial) into its own folder, in parallel, with one summary table (docs/BATCH.md). A trial
// that fails is reported and the others go on; a trial already done is skipped unless --force.
#include <fmt/format.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "calibrate_options.hpp"
#include "command.hpp"
#include "common.hpp"
#include "solve_options.hpp"
#include "rameno/io/result.hpp"
#include "rameno/pipeline/calibrate.hpp"
#include "rameno/pipeline/solve.hpp"

namespace rameno::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct BatchArgs {
  std::string manifest, outdir;
  bool force = false, quiet = false;
  int jobs = 0;
};

// One row of the manifest: what to solve and how. Paths relative to the manifest's folder.
struct Row {
  std::size_t line = 0;                 ///< of the manifest (CSV line, or JSON entry from 1)
  std::string name, trial, model, static_trial, markers;
  std::vector<std::string> options, calibrate_options;  ///< the command line's arguments
};

struct Outcome {
  std::string status = "failed";        ///< solved, skipped, failed
  std::string error;
  std::size_t frames = 0, converged = 0, warnings = 0;
  double marker_rms_mm = 0.0, seconds = 0.0;
};

[[noreturn]] void manifest_error(const std::string& path, std::size_t line, const std::string& what) {
  throw Failure(line ? fmt::format("{}:{}: {}", path, line, what) : fmt::format("{}: {}", path, what));
}

// Splits an options text as a shell would, without expansions: blanks separate, quotes group.
std::vector<std::string> split_arguments(const std::string& text, const std::string& path, std::size_t line) {
  std::vector<std::string> out;
  std::string cur;
  bool any = false;
  char quote = 0;
  for (const char c : text) {
    if (quote) {
      if (c == quote) quote = 0;
      else cur += c;
    } else if (c == '"' || c == '\'') {
      quote = c;
      any = true;
    } else if (std::isspace(static_cast<unsigned char>(c))) {
      if (any) out.push_back(cur);
      cur.clear();
      any = false;
    } else {
      cur += c;
      any = true;
    }
  }
  if (quote) manifest_error(path, line, fmt::format("the options \"{}\" have an unclosed {} quote", text, quote));
  if (any) out.push_back(cur);
  return out;
}

// RFC 4180 CSV: fields separated by commas, "quoted" fields may hold commas, quotes ("") and line
// breaks. Returns the records with the line each starts on.
std::vector<std::pair<std::size_t, std::vector<std::string>>> read_csv(const std::string& text, const std::string& path) {
  std::vector<std::pair<std::size_t, std::vector<std::string>>> rows;
  std::vector<std::string> row;
  std::string field;
  bool quoted = false, field_started = false;
  std::size_t line = 1, row_line = 1;
  auto end_field = [&] {
    row.push_back(field);
    field.clear();
    field_started = false;
  };
  auto end_row = [&] {
    end_field();
    const bool blank = row.size() == 1 && row[0].find_first_not_of(" \t\r") == std::string::npos;
    if (!blank && !(row[0].rfind('#', 0) == 0)) rows.emplace_back(row_line, row);
    row.clear();
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        if (c == '\n') ++line;
        field += c;
      }
    } else if (c == '"' && !field_started) {
      quoted = field_started = true;
    } else if (c == ',') {
      end_field();
    } else if (c == '\n') {
      end_row();
      row_line = ++line;
    } else if (c != '\r') {
      field += c;
      field_started = true;
    }
  }
  if (quoted) manifest_error(path, row_line, "a quoted field is not closed");
  if (!field.empty() || !row.empty()) end_row();
  return rows;
}

std::string resolve(const fs::path& base, const std::string& p) {
  if (p.empty()) return p;
  const fs::path path(p);
  // A bundled name (thesis, default, isb) is not a path: no separator, no extension.
  if (path.is_absolute() || (p.find('/') == std::string::npos && !path.has_extension())) return p;
  return (base / path).lexically_normal().string();
}

std::vector<Row> read_manifest(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Failure(path + ": cannot open the manifest");
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  if (text.size() > (std::size_t{64} << 20)) manifest_error(path, 0, "a manifest of more than 64 MiB is not a manifest");
  const fs::path base = fs::path(path).parent_path();
  std::vector<Row> rows;
  const std::set<std::string> known = {"name", "trial", "model", "static", "markers", "options", "calibrate_options"};
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && (text[first] == '[' || text[first] == '{')) {
    json j;
    try {
      j = json::parse(text);
    } catch (const json::parse_error& e) {
      manifest_error(path, 0, std::string("not valid JSON: ") + e.what());
    }
    if (j.is_object() && j.contains("trials")) j = j["trials"];
    if (!j.is_array()) manifest_error(path, 0, "a JSON manifest is a list of trials (or {\"trials\": [...]})");
    std::size_t k = 0;
    for (const auto& e : j) {
      ++k;
      Row r;
      r.line = k;
      if (e.is_string()) {
        r.trial = e.get<std::string>();
      } else if (e.is_object()) {
        for (const auto& [key, v] : e.items()) {
          if (!known.count(key))
            manifest_error(path, 0, fmt::format("trial {}: unknown key \"{}\" (name, trial, model, static, markers, options, calibrate_options)", k, key));
          auto as_args = [&](std::vector<std::string>& out) {
            if (v.is_string()) out = split_arguments(v.get<std::string>(), path, 0);
            else if (v.is_array() && std::all_of(v.begin(), v.end(), [](const json& x) { return x.is_string(); }))
              for (const auto& x : v) out.push_back(x.get<std::string>());
            else manifest_error(path, 0, fmt::format("trial {}: \"{}\" is a string or a list of strings", k, key));
          };
          if (key == "options") { as_args(r.options); continue; }
          if (key == "calibrate_options") { as_args(r.calibrate_options); continue; }
          if (!v.is_string()) manifest_error(path, 0, fmt::format("trial {}: \"{}\" must be a string", k, key));
          const auto s = v.get<std::string>();
          if (key == "name") r.name = s;
          else if (key == "trial") r.trial = s;
          else if (key == "model") r.model = s;
          else if (key == "static") r.static_trial = s;
          else if (key == "markers") r.markers = s;
        }
      } else {
        manifest_error(path, 0, fmt::format("trial {}: an entry is a trial's path or an object with \"trial\"", k));
      }
      if (r.trial.empty()) manifest_error(path, 0, fmt::format("trial {}: no \"trial\"", k));
      rows.push_back(std::move(r));
    }
  } else {
    const auto records = read_csv(text, path);
    if (records.empty()) manifest_error(path, 0, "the manifest is empty (a header line with a \"trial\" column, then one line a trial)");
    const auto& header = records.front().second;
    std::map<std::string, std::size_t> col;
    for (std::size_t i = 0; i < header.size(); ++i) {
      std::string h = header[i];
      while (!h.empty() && std::isspace(static_cast<unsigned char>(h.back()))) h.pop_back();
      while (!h.empty() && std::isspace(static_cast<unsigned char>(h.front()))) h.erase(h.begin());
      if (!known.count(h))
        manifest_error(path, records.front().first,
                       fmt::format("unknown column \"{}\" (name, trial, model, static, markers, options, calibrate_options)", h));
      col[h] = i;
    }
    if (!col.count("trial")) manifest_error(path, records.front().first, "the header has no \"trial\" column");
    for (std::size_t k = 1; k < records.size(); ++k) {
      const auto& [line, f] = records[k];
      if (f.size() > header.size())
        manifest_error(path, line, fmt::format("{} fields, the header has {}", f.size(), header.size()));
      auto get = [&](const char* c) { return col.count(c) && col[c] < f.size() ? f[col[c]] : std::string(); };
      Row r;
      r.line = line;
      r.name = get("name");
      r.trial = get("trial");
      r.model = get("model");
      r.static_trial = get("static");
      r.markers = get("markers");
      r.options = split_arguments(get("options"), path, line);
      r.calibrate_options = split_arguments(get("calibrate_options"), path, line);
      if (r.trial.empty()) manifest_error(path, line, "no trial");
      rows.push_back(std::move(r));
    }
  }
  // Paths relative to the manifest; each trial's folder named after the trial unless given, unique.
  std::map<std::string, int> used;
  for (auto& r : rows) {
    r.trial = resolve(base, r.trial);
    r.model = resolve(base, r.model);
    r.static_trial = resolve(base, r.static_trial);
    r.markers = resolve(base, r.markers);
    if (r.name.empty()) r.name = fs::path(r.trial).stem().string();
    if (r.name.empty() || r.name.find('/') != std::string::npos || r.name == "." || r.name == "..")
      manifest_error(path, r.line, "the name \"" + r.name + "\" cannot name a folder");
    if (const int n = ++used[r.name]; n > 1) r.name += fmt::format("-{}", n);
  }
  return rows;
}

// What a row asks, as the completion stamp records it: a folder is done for the same request only.
json request_of(const Row& r) {
  return {{"trial", r.trial}, {"model", r.model}, {"static", r.static_trial}, {"markers", r.markers},
          {"options", r.options}, {"calibrate_options", r.calibrate_options}};
}

constexpr const char* kStamp = "batch-done.json";

template <class Args, class Add>
Args parse_row_options(const char* what, std::vector<std::string> args, Add add) {
  Args a;
  CLI::App app{what, what};
  add(app, a);
  std::reverse(args.begin(), args.end());
  try {
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    throw UsageError(std::string(what) + " options: " + e.what());
  }
  return a;
}

Outcome run_row(const Row& r, const fs::path& dir) {
  Outcome out;
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<Warning> warnings;
  std::string model = r.model;
  if (!r.static_trial.empty()) {
    std::vector<std::string> args{r.static_trial};
    if (!r.model.empty()) args.insert(args.end(), {"--model", r.model});
    if (!r.markers.empty()) args.insert(args.end(), {"--markers", r.markers});
    args.insert(args.end(), r.calibrate_options.begin(), r.calibrate_options.end());
    args.insert(args.end(), {"-o", (dir / "subject.x3d").string()});
    const auto ca = parse_row_options<CalibrateArgs>("calibrate", args, add_calibrate_options);
    auto cal = pipeline::run_calibration(calibration_job(ca), warnings);
    if (!cal.ok()) throw Failure("calibration: " + cal.error().to_string());
    model = cal->subject_path;
  }
  std::vector<std::string> args{r.trial};
  if (!model.empty()) args.insert(args.end(), {"--model", model});
  if (!r.markers.empty()) args.insert(args.end(), {"--markers", r.markers});
  args.insert(args.end(), r.options.begin(), r.options.end());
  args.insert(args.end(), {"-o", dir.string()});
  const auto sa = parse_row_options<SolveArgs>("solve", args, add_solve_options);
  pipeline::SolveJob job = solve_job(sa);
  auto solved = pipeline::run_solve(job, warnings);
  std::string log;
  for (const auto& w : warnings) log += w.to_string() + "\n";
  if (!log.empty() || fs::exists(dir / "warnings.txt")) {
    if (auto e = io::write_file_atomic((dir / "warnings.txt").string(), log); !e) throw Failure(e.error().to_string());
  }
  out.warnings = warnings.size();
  if (!solved.ok()) throw Failure(solved.error().to_string());
  const auto& st = solved->report.stats;
  out.frames = st.frames;
  out.converged = st.converged;
  out.marker_rms_mm = st.marker_rms_m * 1000.0;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.status = "solved";
  return out;
}

json outcome_json(const Row& r, const Outcome& o, const fs::path& dir) {
  json j = {{"name", r.name}, {"trial", r.trial}, {"status", o.status}, {"frames", o.frames},
            {"converged", o.converged}, {"marker_rms_mm", o.marker_rms_mm}, {"seconds", o.seconds},
            {"warnings", o.warnings}, {"error", o.error}, {"output", dir.string()}};
  return j;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (const char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

void run(const BatchArgs& a) {
  const std::vector<Row> rows = read_manifest(a.manifest);
  if (rows.empty()) throw Failure(a.manifest + ": no trials in the manifest");
  const fs::path out(a.outdir);
  std::error_code ec;
  if (fs::exists(out, ec) && !fs::is_directory(out, ec))
    throw Failure(a.outdir + ": is a file, not a folder (-o names the folder the trials' folders go into)");
  fs::create_directories(out, ec);
  if (ec) throw Failure(a.outdir + ": cannot create the folder: " + ec.message());

  std::vector<Outcome> outcomes(rows.size());
  ProgressBar bar("batch");
  std::atomic<std::size_t> done{0};
  std::mutex print;
  const int jobs = a.jobs > 0 ? a.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  tbb::task_arena arena(jobs);
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, rows.size(), [&](std::size_t i) {
      const Row& r = rows[i];
      const fs::path dir = out / r.name;
      Outcome& o = outcomes[i];
      const auto t0 = std::chrono::steady_clock::now();
      try {
        const fs::path stamp = dir / kStamp;
        bool skip = false;
        if (!a.force && fs::is_regular_file(stamp)) {
          std::ifstream in(stamp);
          const json s = json::parse(in, nullptr, false);
          if (!s.is_discarded() && s.value("request", json()) == request_of(r) && s.contains("outcome")) {
            const json& p = s["outcome"];
            o.frames = p.value("frames", std::size_t{0});
            o.converged = p.value("converged", std::size_t{0});
            o.marker_rms_mm = p.value("marker_rms_mm", 0.0);
            o.seconds = p.value("seconds", 0.0);
            o.warnings = p.value("warnings", std::size_t{0});
            o.status = "skipped";
            skip = true;
          }
        }
        if (!skip) {
          fs::remove(stamp, ec);  // a new request: not done until it is
          o = run_row(r, dir);
          json s = {{"request", request_of(r)}, {"outcome", outcome_json(r, o, dir)}};
          if (auto e = io::write_file_atomic(stamp.string(), s.dump(2) + "\n"); !e) throw Failure(e.error().to_string());
        }
      } catch (const std::exception& e) {
        o.status = "failed";
        o.error = e.what();
        o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      }
      const std::size_t n = ++done;
      std::lock_guard<std::mutex> lock(print);
      bar.update(n, rows.size());
      if (o.status == "failed" && !a.quiet) {
        bar.finish();
        std::cerr << "rameno: " << r.name << " (" << r.trial << ") failed: " << o.error << "\n";
      }
    }, tbb::simple_partitioner());
  });
  bar.finish();

  // The summary table, in manifest order: batch.csv and batch.json.
  std::size_t solved = 0, skipped = 0, failed = 0;
  std::string csv = "name,trial,status,frames,converged,marker_rms_mm,seconds,warnings,error,output\n";
  json table = json::array();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Outcome& o = outcomes[i];
    const fs::path dir = out / rows[i].name;
    (o.status == "solved" ? solved : o.status == "skipped" ? skipped : failed)++;
    csv += fmt::format("{},{},{},{},{},{},{},{},{},{}\n", csv_field(rows[i].name), csv_field(rows[i].trial), o.status,
                       o.frames, o.converged, o.status == "failed" ? std::string() : fmt::format("{:.3f}", o.marker_rms_mm),
                       fmt::format("{:.3f}", o.seconds), o.warnings, csv_field(o.error), csv_field(dir.string()));
    table.push_back(outcome_json(rows[i], o, dir));
  }
  json summary = {{"format", "rameno-batch"}, {"version", 1}, {"manifest", a.manifest},
                  {"trials", rows.size()}, {"solved", solved}, {"skipped", skipped}, {"failed", failed},
                  {"results", table}};
  if (auto e = io::write_file_atomic((out / "batch.csv").string(), csv, {a.manifest}); !e) throw_error(e.error());
  if (auto e = io::write_file_atomic((out / "batch.json").string(), summary.dump(2) + "\n", {a.manifest}); !e)
    throw_error(e.error());
  std::cout << fmt::format("batch: {} trials: {} solved, {} skipped (done before; --force solves them again), {} failed\n"
                           "wrote {}, {}\n",
                           rows.size(), solved, skipped, failed, (out / "batch.csv").string(), (out / "batch.json").string());
  if (failed) throw Failure(fmt::format("{} of {} trials failed (their errors are in {})", failed, rows.size(),
                                        (out / "batch.csv").string()));
}

const bool batch_registered = register_command(Command{
    "batch", "Solve many trials in parallel from a manifest (CSV or JSON), each into its own folder, with one summary "
             "table; resumable, and a failing trial does not stop the others (docs/BATCH.md)",
    [](CLI::App& sub) -> std::function<void()> {
      auto a = std::make_shared<BatchArgs>();
      sub.add_option("MANIFEST", a->manifest,
                     "CSV with a header (columns trial, and any of name, model, static, markers, options, "
                     "calibrate_options) or JSON (a list of such objects); paths relative to the manifest")
          ->required();
      sub.add_option("-o,--output", a->outdir, "Folder for the trials' folders (OUTDIR/NAME/) and batch.csv, batch.json")
          ->required();
      sub.add_option("--jobs", a->jobs, "Trials solved at once (default: one per hardware thread)")->check(CLI::Range(0, 1024));
      sub.add_flag("--force", a->force, "Solve every trial again, also those a previous run completed");
      sub.add_flag("--quiet", a->quiet, "Print only the summary line");
      return [a] { run(*a); };
    }});

}  // namespace
}  // namespace rameno::cli
