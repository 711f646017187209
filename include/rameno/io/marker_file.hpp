#pragma once
/// \file
/// One entry point for every marker-trajectory format rameno reads: Qualisys TSV, OpenSim TRC and
/// C3D, chosen by the file's content (C3D's parameter-block signature) or its extension.

#include <optional>
#include <string>
#include <vector>

#include "rameno/io/marker_read_options.hpp"
#include "rameno/io/result.hpp"
#include "rameno/mocap/marker_trial.hpp"

namespace rameno::io {

enum class MarkerFileFormat { qualisys_tsv, opensim_trc, c3d };

/// The format of `path` from its first bytes and extension; nullopt (and *why) when unknown.
std::optional<MarkerFileFormat> detect_marker_format(const std::string& path, std::string* why = nullptr);

struct MarkerFileOptions {
  MarkerReadOptions read;
  /// C3D: drop "Subject:" prefixes of the labels.
  bool strip_prefix = false;
};

/// Reads any supported marker file into a MarkerTrial (metres, model space, gaps NaN).
Result<mocap::MarkerTrial> read_marker_file(const std::string& path, const MarkerFileOptions& options = {},
                                            std::vector<Warning>* warnings = nullptr);

}  // namespace rameno::io
