#pragma once
/// \file
/// OpenSim TRC marker files (Track Row Column): reader and writer.
///
/// Layout read:
///   1  `PathFileType<d>4<d>(X/Y/Z)<d>file name`
///   2  keys: DataRate, CameraRate, NumFrames, NumMarkers, Units, OrigDataRate, OrigDataStartFrame,
///      OrigNumFrames (any order; DataRate, NumFrames, NumMarkers and Units are required)
///   3  their values
///   4  `Frame#<d>Time<d>name1<d><d><d>name2…` (a name every third column)
///   5  `<d><d>X1<d>Y1<d>Z1<d>X2…` (coordinate labels)
///   then, after an optional blank line, `frame<d>time<d>x<d>y<d>z…` per frame.
/// The delimiter <d> is a tab (OpenSim) or a comma (CSV-style writers): a tab when line 1 holds
/// one, else a comma. Units mm, cm or m (also spelled out: millimeters…); gaps are empty fields or
/// NaN, and exact (0, 0, 0) when MarkerReadOptions::zero_is_gap. Lines may end in extra empty
/// fields. Frame numbers come from the Frame# column, times from Time, the rate from DataRate.
///
/// Errors (file, line, column, what was expected): empty, binary or UTF-16 files; a first line
/// that is not PathFileType; a header cut short; a missing or unreadable required key; unknown
/// units; NumMarkers disagreeing with the names on line 4; a data line with fewer fields than
/// 2 + 3·NumMarkers (reported as truncated when it is the file's unterminated last line), with
/// extra non-empty fields, or with a field that is not a number; more data lines than NumFrames.
/// Warnings: fewer complete data lines than NumFrames declares (the trial keeps those present),
/// partial points (read as gaps).

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rameno/io/marker_read_options.hpp"
#include "rameno/io/result.hpp"
#include "rameno/mocap/marker_trial.hpp"

namespace rameno::io {

/// Reads a TRC file. Positions come out in metres in model space (the file's Units -> m, then the
/// lab-to-model mapping, default mocap::LabAxes::y_up(), OpenSim's own +Y up). MarkerTrial::format
/// is "opensim-trc", source_units the Units value as written, metadata every key of lines 2-3 and
/// "PathFileType" (the rest of line 1). Warnings are appended to *warnings when given.
Result<mocap::MarkerTrial> read_trc(const std::string& path, const MarkerReadOptions& options = {},
                                    std::vector<Warning>* warnings = nullptr);

/// The same from a buffer in memory; `file` names it in errors and warnings.
Result<mocap::MarkerTrial> parse_trc(std::string_view text, const std::string& file,
                                     const MarkerReadOptions& options = {}, std::vector<Warning>* warnings = nullptr);

/// Length units a TRC file can state.
enum class TrcUnits { mm, cm, m };

struct TrcWriteOptions {
  TrcUnits units = TrcUnits::mm;
  /// Digits after the decimal point in `units`; nullopt = 0.1 µm resolution (mm 4, cm 5, m 7).
  std::optional<int> decimals;
  /// Lab axes to write in. nullopt = the trial's own MarkerTrial::lab_axes (the inverse of the
  /// mapping applied when it was read). mocap::LabAxes::y_up() writes model space as is, which is
  /// OpenSim's convention.
  std::optional<mocap::LabAxes> axes;
  /// Name written in the PathFileType line; write_trc() uses the target's file name when empty.
  std::string file_name;
  bool crlf = false;
};

/// Why `trial` cannot be written as TRC (inconsistent sizes, rate not a positive number, a name
/// that is empty or holds a tab or line break, decimals out of 0–12, a coordinate that is not finite
/// in the written unit), or nullopt when it can.
std::optional<std::string> trc_unwritable_reason(const mocap::MarkerTrial& trial, const TrcWriteOptions& options = {});

/// The TRC text (tab-delimited, OpenSim layout with the blank line 6). Gaps are empty fields; times
/// are written in the shortest form that reads back exactly. A point whose rounded coordinates are
/// all zero reads back as a gap by default (MarkerReadOptions::zero_is_gap). Throws std::invalid_argument with
/// trc_unwritable_reason() when the trial cannot be written.
std::string format_trc(const mocap::MarkerTrial& trial, const TrcWriteOptions& options = {});

/// Writes format_trc() to `path` atomically, refusing to overwrite any of `inputs`.
/// Returns the error, if any.
Result<void> write_trc(const std::string& path, const mocap::MarkerTrial& trial,
                                     const TrcWriteOptions& options = {}, const std::vector<std::string>& inputs = {});

}  // namespace rameno::io
