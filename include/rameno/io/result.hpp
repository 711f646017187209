#pragma once
/// \file
/// Whole-file input and output with the error policy of rameno/core/result.hpp: reading a file
/// with a size bound, writing one atomically and never over an input.

#include <cstdint>
#include <string>
#include <vector>

#include "rameno/core/result.hpp"

namespace rameno::io {

/// Reads a whole file into memory, refusing files larger than max_bytes (default 2 GiB) so that a
/// wrong path (a device, a huge binary) cannot exhaust memory.
Result<std::string> read_file_bytes(const std::string& path,
                                    std::uint64_t max_bytes = (std::uint64_t{2} << 30));

/// Writes `contents` to `path` atomically: a temporary file in the same folder, then rename, so that
/// `path` is at every moment either its old contents (or absent) or the new ones, never part of
/// them, even when the process is killed (docs/RELIABILITY.md). The temporary is hidden and names
/// the writer, ".NAME.tmp.PID.RANDOM"; a process killed before its rename leaves it behind, and the
/// next write of the same NAME removes those of processes no longer running. (No fsync: a power
/// cut right after a write may still lose it.) Refuses to overwrite any path listed in `inputs`
/// (never write over an input). Returns the error, if any.
Result<void> write_file_atomic(const std::string& path, const std::string& contents,
                                             const std::vector<std::string>& inputs = {});

/// Why the folder `dir` cannot be written into or created — "afile is a file, not a folder",
/// "/data: Permission denied" — or "" when nothing obvious stands in the way (missing folders
/// below a writable one can be created). The path named is the user's (the part of `dir` in the
/// way), never a temporary's. For checks before the work (solve, experiment, calibrate).
std::string folder_problem(const std::string& dir);

/// Creates the output folder `dir` and its parents when missing. The error names `dir` and the
/// cause ("cannot create the output folder: afile is a file, not a folder").
Result<void> create_output_folder(const std::string& dir);

/// Creates the folder of the output file `file` when missing; the error names `file` and the
/// cause ("afile/x.x3d: cannot write the file: afile is a file, not a folder").
Result<void> create_folder_of(const std::string& file);

}  // namespace rameno::io
