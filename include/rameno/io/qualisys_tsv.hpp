#pragma once
/// \file
/// Qualisys Track Manager 3D TSV exports (SPEC §4, thesis §7.2.2): reading every layout QTM has
/// written, and writing the layout of the thesis's 2005 export (or the newer Frame/Time layout).
///
/// Accepted input:
/// - a header of `KEY<TAB>value` lines: NO_OF_FRAMES, NO_OF_CAMERAS, NO_OF_MARKERS, FREQUENCY,
///   NO_OF_ANALOG, ANALOG_FREQUENCY, DESCRIPTION, TIME_STAMP (one field, or date and a number of
///   seconds), DATA_INCLUDED (must be 3D), MARKER_NAMES (tab-separated; names may contain
///   spaces), and from newer QTM versions FILE_VERSION, TRAJECTORY_TYPES and EVENT lines. Keys
///   rameno does not know are kept in MarkerTrial::metadata;
/// - optionally a column header line `Frame<TAB>Time<TAB>name X<TAB>name Y<TAB>name Z…`; other
///   columns it names (e.g. SMPTE) are skipped with a warning;
/// - then one line per frame: X Y Z per marker in MARKER_NAMES order in millimetres, preceded by
///   Frame and Time when the column header names them. Without a column header, a first data line
///   of 3·N + 2 fields (N markers) means leading Frame and Time columns, 3·N fields bare
///   coordinates;
/// - gaps written as 0 0 0 (when MarkerReadOptions::zero_is_gap), empty fields or NaN. A point
///   with only some of its three coordinates present is a gap too, reported in one warning per
///   marker;
/// - LF, CRLF or CR line ends, an optional UTF-8 byte-order mark, blank lines anywhere.
///
/// Errors (a ParseError naming file, line, column and what was expected): a file that is empty,
/// binary or UTF-16; data before MARKER_NAMES; NO_OF_MARKERS disagreeing with MARKER_NAMES;
/// a data line with fewer fields than the layout needs (a line cut short at the end of the file
/// is reported as truncated), with extra non-empty fields, or with a field that is not a number;
/// more data lines than NO_OF_FRAMES declares; DATA_INCLUDED other than 3D.
/// Warnings: fewer complete data lines than NO_OF_FRAMES declares (the trial keeps the lines
/// present), TRAJECTORY_TYPES with a different count than MARKER_NAMES, skipped columns, partial
/// points. The reader never allocates more than the file's size justifies, whatever the header says.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rameno/io/marker_read_options.hpp"
#include "rameno/io/result.hpp"
#include "rameno/mocap/marker_trial.hpp"

namespace rameno::io {

/// Reads a QTM 3D TSV export. Positions come out in metres in model space (mm -> m, then the
/// lab-to-model mapping, default mocap::LabAxes::z_up()); MarkerTrial::format is "qualisys-tsv",
/// source_units "mm", metadata holds every header key but MARKER_NAMES verbatim (the rest of the
/// line after the key's tab; repeated keys such as EVENT joined with '\n').
/// Warnings are appended to *warnings when it is given.
Result<mocap::MarkerTrial> read_qualisys_tsv(const std::string& path, const MarkerReadOptions& options = {},
                                             std::vector<Warning>* warnings = nullptr);

/// The same from a buffer already in memory; `file` names it in errors and warnings.
Result<mocap::MarkerTrial> parse_qualisys_tsv(std::string_view text, const std::string& file,
                                              const MarkerReadOptions& options = {},
                                              std::vector<Warning>* warnings = nullptr);

/// Layouts the writer can produce.
enum class TsvLayout {
  /// The thesis's 2005 export (SPEC §4): the ten header keys in order, then bare X Y Z rows.
  qtm_2005,
  /// Newer QTM: the same keys, TRAJECTORY_TYPES, a column header `Frame Time name X …`, and
  /// Frame and Time columns before the coordinates.
  qtm_frame_time,
};

/// How the writer marks a gap.
enum class TsvGapStyle {
  zeros,  ///< 0 0 0, as older QTM (read back as a gap when zero_is_gap, the default)
  empty,  ///< three empty fields, as newer QTM
};

struct TsvWriteOptions {
  TsvLayout layout = TsvLayout::qtm_2005;
  TsvGapStyle gaps = TsvGapStyle::zeros;
  /// Digits after the decimal point of each coordinate in millimetres (0–9); 3 = 1 µm, as QTM.
  int decimals = 3;
  /// Lab axes to write in. nullopt = the trial's own MarkerTrial::lab_axes, i.e. the inverse of
  /// the mapping applied when it was read, so a file read and written keeps its lab's axes.
  std::optional<mocap::LabAxes> axes;
  /// Windows line ends ("\r\n", as QTM writes) instead of "\n".
  bool crlf = false;
};

/// Why `trial` cannot be written as TSV (inconsistent sizes, a rate that is not a positive
/// number, a marker name that is empty or holds a tab or line break, decimals out of 0–9), or
/// nullopt when it can.
std::optional<std::string> tsv_unwritable_reason(const mocap::MarkerTrial& trial, const TsvWriteOptions& options = {});

/// The TSV text of `trial`. The 2005 layout has no Frame or Time column, so frame numbers and
/// times are not written: a reader numbers the frames 1… and times them from FREQUENCY. Header values rameno does not compute (NO_OF_CAMERAS, DESCRIPTION,
/// TIME_STAMP) come from the trial's metadata, else 0 / "--" / "--"; NO_OF_ANALOG and
/// ANALOG_FREQUENCY are 0 (no analog data is written). TRAJECTORY_TYPES says Measured, Gap-filled
/// or Mixed from MarkerTrial::filled. Coordinates are rounded to `decimals`; a point whose rounded
/// lab coordinates are all zero reads back as a gap (the format cannot tell them apart).
/// Throws std::invalid_argument with tsv_unwritable_reason() when the trial cannot be written.
std::string format_qualisys_tsv(const mocap::MarkerTrial& trial, const TsvWriteOptions& options = {});

/// Writes format_qualisys_tsv() to `path` atomically, refusing to overwrite any of `inputs`.
/// Returns the error, if any.
Result<void> write_qualisys_tsv(const std::string& path, const mocap::MarkerTrial& trial,
                                              const TsvWriteOptions& options = {},
                                              const std::vector<std::string>& inputs = {});

}  // namespace rameno::io
