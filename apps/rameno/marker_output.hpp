#pragma once
// Writing a marker trial as `rameno convert` and `rameno clean` do (docs/LABFILES.md): the target
// format from OUT's extension (.tsv Qualisys, .trc OpenSim, .c3d), the unit, decimals, TSV layout
// and output lab axes from the same options, checked before the input is read.
#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "rameno/io/marker_file.hpp"
#include "rameno/mocap/lab_axes.hpp"
#include "rameno/mocap/marker_trial.hpp"

namespace rameno::cli {

struct MarkerWriteArgs {
  std::string units, out_axes, tsv_layout = "frame-time";
  std::optional<int> decimals;  ///< none: the format's default
};

/// --units, --decimals, --out-axes, --tsv-layout, in `group`.
void add_marker_write_options(CLI::App& sub, MarkerWriteArgs& a, const std::string& group);

/// The file name's extension, lower case (".tsv").
std::string lower_extension(const std::string& path);
/// The marker format of a file name's extension, if it is one.
std::optional<io::MarkerFileFormat> marker_format_of_extension(const std::string& path);
const char* marker_format_name(io::MarkerFileFormat f);
/// True when a and b name the same file (or would).
bool same_file(const std::string& a, const std::string& b);

struct MarkerWritePlan {
  io::MarkerFileFormat to = io::MarkerFileFormat::qualisys_tsv;
  std::optional<mocap::LabAxes> out_axes;
};

/// The format OUT's extension names and the checked options; UsageError for an unknown extension
/// or a value the format does not take.
MarkerWritePlan plan_marker_write(const std::string& out, const MarkerWriteArgs& a);

/// Writes `trial` (read from `in`) to `out` atomically, never over `in`; returns what was written
/// ("mm, 3 decimals, frame-time layout"). Failure for what cannot be written.
std::string write_marker_file(const std::string& in, const std::string& out, mocap::MarkerTrial& trial,
                              const MarkerWriteArgs& a, const MarkerWritePlan& plan);

}  // namespace rameno::cli
