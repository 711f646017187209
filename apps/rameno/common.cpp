#include "common.hpp"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <iostream>
#include <mutex>

#include <nlohmann/json.hpp>

#include "command.hpp"
#include "rameno/io/hanim.hpp"

namespace rameno::cli {

bool is_model_file(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".x3d" || ext == ".x3dv" || ext == ".wrl") return true;
  if (ext == ".tsv" || ext == ".trc" || ext == ".c3d") return false;
  auto head = io::read_file_bytes(path, std::uint64_t{1} << 31);
  return head.ok() && io::detect_hanim_syntax(std::string_view(*head).substr(0, 4096)).has_value();
}

RunLog& run_log() {
  static RunLog log;
  return log;
}

void RunLog::record(const char* lvl, const std::string& message, const std::string& file, std::size_t line) {
  if (json_path.empty()) return;
  nlohmann::json j{{"level", lvl}, {"command", command}, {"message", message}};
  if (!file.empty()) j["file"] = file;
  if (line > 0) j["line"] = line;
  lines.push_back(j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
}

namespace {
std::string rest_hint(std::size_t rest, const std::string& kept_in) {
  std::string s = "(" + std::to_string(rest) + " more warning" + (rest == 1 ? "" : "s") + ": ";
  if (!kept_in.empty()) s += "every warning is in " + kept_in + "; ";
  return s + "--log-level info prints them all, --log-json FILE keeps them)";
}
}  // namespace

void print_warnings(const std::vector<Warning>& warnings, std::size_t limit, const std::string& kept_in) {
  RunLog& log = run_log();
  for (const auto& w : warnings) log.record("warning", w.message, w.file, w.line);
  if (log.level < LogLevel::warn) return;
  if (log.level >= LogLevel::info) limit = warnings.size();
  for (std::size_t i = 0; i < warnings.size() && i < limit; ++i) std::cerr << warnings[i].to_string() << "\n";
  if (warnings.size() > limit) std::cerr << rest_hint(warnings.size() - limit, kept_in) << "\n";
}

void print_warnings(const std::vector<std::string>& warnings, const std::string& kept_in) {
  RunLog& log = run_log();
  for (const auto& w : warnings) log.record("warning", w);
  if (log.level < LogLevel::warn) return;
  for (const auto& w : warnings) std::cerr << "rameno: warning: " << w << "\n";
  (void)kept_in;
}

model::Skeleton load_model(const std::string& path, bool quiet) {
  std::vector<Warning> w;
  auto res = io::read_hanim(path, {}, &w);
  if (!res.ok()) throw Failure(res.error().to_string());
  if (!quiet) print_warnings(w);
  return std::move(res).value();
}

mocap::MarkerTrial load_trial(const std::string& path, const io::MarkerFileOptions& options, bool quiet) {
  std::vector<Warning> w;
  auto res = io::read_marker_file(path, options, &w);
  if (!res.ok()) throw Failure(res.error().to_string());
  if (!quiet) print_warnings(w);
  return std::move(res).value();
}

namespace {
std::string bundled(const std::string& name, const std::string& folder, const std::string& ext) {
  namespace fs = std::filesystem;
  std::error_code ec;
  // A file of that name wins; a folder of that name (say an output folder called "irsst") does not
  // hide the bundled file.
  if (fs::exists(name, ec) && !fs::is_directory(name, ec)) return name;
  if (name.find('/') == std::string::npos && name.find('.') == std::string::npos) {
    const fs::path p = fs::path(data_dir()) / folder / (name + ext);
    if (fs::exists(p, ec)) return p.string();
    if (fs::is_directory(name, ec)) return name;  // the reader says it is a folder
    // A bare name that is neither a file nor bundled: say what there is.
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(fs::path(data_dir()) / folder, ec))
      if (e.path().extension() == ext) names.push_back(e.path().stem().string());
    std::sort(names.begin(), names.end());
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    throw UsageError("\"" + name + "\" is neither a file nor a bundled " + std::string(folder == "markersets" ? "marker set" : "model") +
                     (list.empty() ? std::string() : " (bundled: " + list + ")"));
  }
  return name;
}
}  // namespace

std::string resolve_markerset_path(const std::string& n) { return bundled(n, "markersets", ".json"); }
std::string resolve_model_path(const std::string& n) {
  if (n == "default") return bundled("rameno-humanoid", "models", ".x3d");
  return bundled(n, "models", ".x3d");
}

ProgressBar::ProgressBar(std::string label) : label_(std::move(label)), tty_(isatty(STDERR_FILENO) != 0) {}

void ProgressBar::update(std::size_t done, std::size_t total) {
  if (!tty_ || total == 0) return;
  static std::mutex m;
  std::lock_guard<std::mutex> lock(m);
  const int pct = static_cast<int>(100 * done / total);
  if (pct == last_percent_) return;
  last_percent_ = pct;
  const int width = 30, fill = pct * width / 100;
  std::cerr << "\r" << label_ << " [" << std::string(static_cast<std::size_t>(fill), '#')
            << std::string(static_cast<std::size_t>(width - fill), ' ') << "] " << pct << "% (" << done << "/" << total
            << ")" << std::flush;
}

void ProgressBar::finish() {
  if (tty_ && last_percent_ >= 0) std::cerr << "\r" << std::string(label_.size() + 60, ' ') << "\r" << std::flush;
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  std::string cur;
  auto push = [&] {
    while (!cur.empty() && std::isspace(static_cast<unsigned char>(cur.back()))) cur.pop_back();
    std::size_t b = 0;
    while (b < cur.size() && std::isspace(static_cast<unsigned char>(cur[b]))) ++b;
    if (b < cur.size()) out.push_back(cur.substr(b));
    cur.clear();
  };
  for (char c : text) {
    if (c == ',') push();
    else cur += c;
  }
  push();
  return out;
}

mocap::LabAxes parse_axes_option(const std::string& option, const std::string& text) {
  std::string why;
  auto axes = mocap::LabAxes::parse(text, &why);
  if (!axes) throw UsageError(option + ": " + why);
  return *axes;
}

io::MarkerFileOptions marker_file_options(bool strip_prefix, bool keep_zero, const std::string& axes) {
  io::MarkerFileOptions o;
  o.strip_prefix = strip_prefix;
  o.read.zero_is_gap = !keep_zero;
  if (!axes.empty()) o.read.axes = parse_axes_option("--axes", axes);
  return o;
}

}  // namespace rameno::cli
