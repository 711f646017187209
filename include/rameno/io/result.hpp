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

}  // namespace rameno::io
