#pragma once
/// \file
/// Marker-set files (JSON, specified in docs/MARKERSETS.md). Binding a set to a skeleton and a
/// trial is mocap/binding.hpp.
/// Bundled sets: data/markersets/thesis.json (SPEC §4, thesis §7.2.1) and data/markersets/isb.json
/// (ISB landmarks, Wu et al. 2005).

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rameno/io/result.hpp"
#include "rameno/mocap/marker_set.hpp"

namespace rameno::io {

/// Reads a marker-set file. Errors (syntax, wrong types, duplicate names, bad weights, unknown
/// role) name the file, line and column. Unknown keys are warnings (appended to *warnings), so a
/// misspelt "wieght" does not pass silently.
Result<mocap::MarkerSet> load_marker_set(const std::string& path, std::vector<Warning>* warnings = nullptr);

/// The same from JSON text in memory; `file` names it in messages and becomes source_path.
Result<mocap::MarkerSet> parse_marker_set(std::string_view json, const std::string& file,
                                          std::vector<Warning>* warnings = nullptr);

/// The set as JSON text in the documented format (only non-default fields are written);
/// parse_marker_set() reads it back equal. Throws std::invalid_argument when set.validate() fails.
std::string format_marker_set(const mocap::MarkerSet& set);

}  // namespace rameno::io
