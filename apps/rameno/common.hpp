#pragma once
// Helpers shared by the subcommands: loading files with user-facing errors, terminal progress.
#include <cstdio>
#include <string>
#include <vector>

#include "rameno/io/marker_file.hpp"
#include "rameno/io/result.hpp"
#include "rameno/mocap/marker_trial.hpp"
#include "rameno/model/skeleton.hpp"

namespace rameno::cli {

/// True when the file looks like an H-Anim model (X3D XML, VRML97, ClassicVRML).
bool is_model_file(const std::string& path);

/// Loads an H-Anim model or throws Failure with the reader's message. Warnings go to stderr.
model::Skeleton load_model(const std::string& path, bool quiet = false);

/// A lab-axes option such as `x,z,-y` (model x, y, z in lab terms); throws UsageError naming
/// `option` when the text is not a proper rotation of the axes.
mocap::LabAxes parse_axes_option(const std::string& option, const std::string& text);

/// Marker-file reader options from the usual --strip-prefix, --keep-zero and --axes (empty: the
/// format's own axes); throws UsageError.
io::MarkerFileOptions marker_file_options(bool strip_prefix, bool keep_zero, const std::string& axes);

/// Loads a marker trial (TSV, TRC, C3D) or throws Failure. Warnings go to stderr (a count past 10).
mocap::MarkerTrial load_trial(const std::string& path, const io::MarkerFileOptions& options, bool quiet = false);

/// Resolves a bundled name ("thesis" -> data/markersets/thesis.json, "default" -> the default
/// humanoid) or returns the path unchanged.
std::string resolve_markerset_path(const std::string& name_or_path);
std::string resolve_model_path(const std::string& name_or_path);

/// How much goes to stderr (`--log-level`): errors only; and warnings (the default, at most 10 of
/// a batch, then a count and where the rest are); and every warning; and the per-frame lines.
enum class LogLevel { error, warn, info, debug };

/// The run's log: the console's level, and every warning and error of the run for the JSON-lines
/// log (`--log-json FILE`), written when the command ends (main.cpp).
struct RunLog {
  LogLevel level = LogLevel::warn;
  std::string json_path;
  std::string command;
  std::vector<std::string> lines;  ///< JSON objects, one a line
  /// Records a message ("warning", "error", "info") with its file and line where it has them.
  void record(const char* level, const std::string& message, const std::string& file = {}, std::size_t line = 0);
};
RunLog& run_log();

/// Prints warnings to stderr as --log-level says, at most `limit` of them (warn) and a count of the
/// rest with where they are kept (`kept_in`, e.g. "OUTDIR/summary.json"); records every one in the
/// run's log.
void print_warnings(const std::vector<Warning>& warnings, std::size_t limit = 10, const std::string& kept_in = {});
/// The same for plain-text warnings (the calibration's), printed "rameno: warning: TEXT".
void print_warnings(const std::vector<std::string>& warnings, const std::string& kept_in);

/// A progress bar on stderr when it is a terminal; silent otherwise.
class ProgressBar {
 public:
  explicit ProgressBar(std::string label);
  void update(std::size_t done, std::size_t total);
  void finish();

 private:
  std::string label_;
  bool tty_;
  int last_percent_ = -1;
};

/// Comma-separated list, blanks trimmed, empty items dropped.
std::vector<std::string> split_list(const std::string& text);

}  // namespace rameno::cli
