#pragma once
/// \file
/// C3D motion-capture files (c3d.org, "The C3D File Format User Guide"): reading the 3D point data
/// of any C3D file into a mocap::MarkerTrial, and writing marker data back.
///
/// The reader follows the format's specification: a 512-byte header, a parameter section of group
/// and parameter records (groups carry negative ids, their parameters the matching positive id),
/// then frames of 4-word point records (X, Y, Z, residual/camera word) followed by analog samples.
/// All three processor types are read — Intel (84: little-endian, IEEE-754), DEC (85:
/// little-endian integers, VAX F_floating floats) and SGI/MIPS (86: big-endian, IEEE-754) — with
/// integer storage (16-bit words times POINT:SCALE) or float storage (POINT:SCALE negative).
/// A point is a gap when its residual is negative (the format's "not measured"), when a
/// coordinate is not finite (some writers store NaN), or, unless asked to keep them, when it is
/// exactly (0, 0, 0). Analog samples are skipped. Positions come out in metres, in model space
/// through C3dReadOptions::lab_axes (default +Z up, SPEC §2).
///
/// Malformed input never crashes, hangs or allocates beyond the file's size: every count is checked
/// against the bytes present before anything is allocated, the parameter records must move forward
/// (no cycles), and the error names the byte offset (ParseError::byte_offset) where the file stopped
/// making sense.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rameno/io/result.hpp"
#include "rameno/mocap/lab_axes.hpp"
#include "rameno/mocap/marker_trial.hpp"

namespace rameno::io {

struct C3dReadOptions {
  /// How the file's axes map to model space (SPEC §2: C3D labs are taken as +Z up).
  mocap::LabAxes lab_axes = mocap::LabAxes::z_up();
  /// "Daphnee:CLAV_SC" -> "CLAV_SC": drop everything up to the last ':' of each label. Where that
  /// would give two markers the same name (two subjects with the same marker set), those keep
  /// their full labels and a warning says so.
  bool strip_prefix = false;
  /// A point stored as exactly (0, 0, 0) is taken as a gap (many writers fill gaps that way);
  /// false keeps it as a measured point at the lab's origin.
  bool zero_is_gap = true;
  /// Length unit assumed when POINT:UNITS is missing or empty ("mm", "cm" or "m").
  std::string default_units = "mm";
};

/// Processor type byte of the parameter section (83 + type).
enum class C3dProcessor : std::uint8_t { intel = 84, dec = 85, mips = 86 };

/// One event, from the header's event block or from the EVENT parameter group.
struct C3dEvent {
  std::string label;
  std::string context;      ///< EVENT:CONTEXTS ("Left", "Right", "General"); empty for header events
  std::string description;  ///< EVENT:DESCRIPTIONS; empty for header events
  double time_s = 0.0;      ///< seconds from the start of the capture (frame 1 at 0 s)
  bool from_header = false;
};

/// How the file was laid out (for `rameno info` and diagnostics).
struct C3dLayout {
  C3dProcessor processor = C3dProcessor::intel;
  bool float_storage = true;        ///< POINT:SCALE < 0
  double point_scale = 0.0;         ///< POINT:SCALE as stored (signed)
  std::uint64_t data_offset = 0;    ///< byte offset of the first frame
  std::uint64_t frame_bytes = 0;    ///< bytes per frame (points and analog samples)
  std::size_t analog_channels = 0;  ///< ANALOG:USED
  std::size_t analog_values_per_frame = 0;  ///< channels x samples per point frame (skipped)
  double analog_rate_hz = 0.0;
};

/// What a C3D file holds: the markers, the events and how it was laid out.
struct C3dContents {
  /// format "c3d"; frame numbers from the first frame of the file (header word 4, or
  /// TRIAL:ACTUAL_START_FIELD when present); times (frame number - 1) / rate, the clock the event
  /// times use. metadata holds the short parameters as "GROUP:NAME" -> text, plus "C3D:PROCESSOR"
  /// and "C3D:STORAGE".
  mocap::MarkerTrial trial;
  /// Marker descriptions (POINT:DESCRIPTIONS, + DESCRIPTIONS2…), one per marker, may be empty.
  std::vector<std::string> descriptions;
  std::vector<C3dEvent> events;
  C3dLayout layout;
  std::vector<Warning> warnings;
};

/// Reads a C3D file. Errors carry the file name and the byte offset of the problem.
Result<C3dContents> read_c3d(const std::string& path, const C3dReadOptions& options = {});

/// Parses C3D bytes already in memory; `name` is used in errors and warnings.
Result<C3dContents> parse_c3d(std::string_view bytes, const C3dReadOptions& options = {},
                              const std::string& name = {});

struct C3dWriteOptions {
  /// Length unit written: "mm" (the common lab unit) or "m".
  std::string units = "mm";
};

/// Encodes a marker trial as a C3D file: Intel processor, float storage (POINT:SCALE negative),
/// the POINT group (USED, FRAMES, SCALE, RATE, DATA_START, UNITS, LABELS/LABELS2…, DESCRIPTIONS…),
/// TRIAL:ACTUAL_START_FIELD/ACTUAL_END_FIELD (so trials longer than 65535 frames survive), no
/// analog data. Positions go back to the trial's lab axes (trial.lab_axes.to_lab) and unit.
/// Residual word 0 for a measured point, -1 for a gap (written as 0, 0, 0). Filled-sample flags
/// are not stored (C3D has no such flag per sample apart from the residual, which real files set
/// to 0 for measured points too).
///
/// Round trip: coordinates pass through float32 in the written unit. Reading the result back
/// gives positions equal to float32(value_in_unit) converted to metres, so a trial that came from
/// a float C3D in the same unit round-trips exactly; any other trial round-trips within float32
/// precision (relative 6e-8 of the coordinate in the written unit).
///
/// Fails (returns the reason) when the trial cannot be encoded: frame numbers not consecutive,
/// rate not positive, a label longer than 255 bytes, more than 32767 markers, frames without any
/// marker (they would read back as none), or non-finite coordinates other than gaps.
std::optional<std::string> encode_c3d(const mocap::MarkerTrial& trial, const C3dWriteOptions& options,
                                      std::string& out);

/// encode_c3d, then write_file_atomic. Never overwrites `inputs` nor the trial's own source_path.
Result<void> write_c3d(const std::string& path, const mocap::MarkerTrial& trial,
                                     const C3dWriteOptions& options = {},
                                     const std::vector<std::string>& inputs = {});

}  // namespace rameno::io
