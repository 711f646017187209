#include "rameno/io/result.hpp"

#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <system_error>

namespace rameno::io {

Result<std::string> read_file_bytes(const std::string& path, std::uint64_t max_bytes) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) return ParseError{path, 0, 0, {}, "cannot open: no such file"};
  if (fs::is_directory(st)) return ParseError{path, 0, 0, {}, "is a folder, expected a file"};
  if (!fs::is_regular_file(st)) return ParseError{path, 0, 0, {}, "is not a regular file"};
  const auto size = fs::file_size(path, ec);
  if (ec) return ParseError{path, 0, 0, {}, "cannot read its size: " + ec.message()};
  if (size > max_bytes)
    return ParseError{path, 0, 0, {}, "file is " + std::to_string(size) + " bytes, larger than the limit of " +
                                          std::to_string(max_bytes)};
  std::ifstream in(path, std::ios::binary);
  if (!in) return ParseError{path, 0, 0, {}, "cannot open for reading"};
  std::string data(static_cast<std::size_t>(size), '\0');
  in.read(data.data(), static_cast<std::streamsize>(size));
  if (static_cast<std::uint64_t>(in.gcount()) != size)
    return ParseError{path, 0, 0, {}, "read fewer bytes than the file's size"};
  return data;
}

namespace {

// The temporary of write_file_atomic: ".NAME.tmp.PID.RANDOM" beside NAME, hidden, and naming the
// process that writes it so that a later write can tell a live writer's from a dead one's.
std::string temporary_prefix(const std::string& filename) { return "." + filename + ".tmp."; }

// Removes the temporaries of `target` left by writers that no longer run (killed between creating
// their temporary and renaming it). A temporary of a running process is left alone, whoever it is.
void remove_stale_temporaries(const std::filesystem::path& dir, const std::string& filename) {
  namespace fs = std::filesystem;
  const std::string prefix = temporary_prefix(filename);
  std::error_code ec;
  fs::directory_iterator it(dir, ec), end;
  for (; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = name.substr(prefix.size());
    const auto dot = rest.find('.');
    if (dot == 0 || dot == std::string::npos || rest.find_first_not_of("0123456789") != dot) continue;
    const long pid = std::strtol(rest.substr(0, dot).c_str(), nullptr, 10);
    if (pid <= 0 || pid == static_cast<long>(::getpid())) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // alive (or not ours to know)
    std::error_code ignored;
    fs::remove(it->path(), ignored);
  }
}

}  // namespace

std::string folder_problem(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path d = dir.empty() ? fs::path(".") : fs::path(dir);
  // From the root down: the first part that is not a folder stands in the way; below the last
  // folder that exists, the rest can be created if that folder is writable.
  fs::path part, existing = d.is_absolute() ? d.root_path() : fs::path(".");
  for (const auto& piece : d) {
    if (piece.empty()) continue;  // a trailing separator
    part /= piece;
    const fs::file_status st = fs::status(part, ec);
    if (!fs::exists(st)) break;
    if (!fs::is_directory(st)) return part.string() + " is a file, not a folder";
    existing = part;
  }
  if (::access(existing.c_str(), W_OK | X_OK) != 0) return existing.string() + ": " + std::strerror(errno);
  return {};
}

Result<void> create_output_folder(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(dir, ec)) return {};
  if (std::string why = folder_problem(dir); !why.empty())
    return ParseError{dir, 0, 0, {}, "cannot create the output folder: " + why};
  fs::create_directories(dir, ec);
  if (ec) return ParseError{dir, 0, 0, {}, "cannot create the output folder: " + ec.message()};
  return {};
}

Result<void> create_folder_of(const std::string& file) {
  const std::filesystem::path dir = std::filesystem::path(file).parent_path();
  if (dir.empty()) return {};
  if (auto e = create_output_folder(dir.string()); !e) {
    const std::string why = folder_problem(dir.string());
    return ParseError{file, 0, 0, {}, "cannot write the file: " + (why.empty() ? e.error().message : why)};
  }
  return {};
}

Result<void> write_file_atomic(const std::string& path, const std::string& contents,
                                             const std::vector<std::string>& inputs) {
  namespace fs = std::filesystem;
  std::error_code ec;
  for (const auto& in : inputs) {
    if (fs::exists(in, ec) && fs::exists(path, ec) && fs::equivalent(in, path, ec))
      return ParseError{{}, 0, 0, {}, "refusing to overwrite the input file " + in};
  }
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  remove_stale_temporaries(dir, target.filename().string());
  std::random_device rd;
  const fs::path tmp =
      dir / (temporary_prefix(target.filename().string()) + std::to_string(::getpid()) + "." + std::to_string(rd()));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      const int err = errno;
      std::string why = std::filesystem::is_directory(dir, ec) ? std::string() : folder_problem(dir.string());
      if (why.empty()) why = std::strerror(err);
      return ParseError{path, 0, 0, {}, "cannot write the file: " + why};
    }
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    out.flush();
    if (!out) {
      fs::remove(tmp, ec);
      return ParseError{path, 0, 0, {}, "cannot write the file (disk full?)"};
    }
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    std::error_code ec2;
    fs::remove(tmp, ec2);
    return ParseError{{}, 0, 0, {}, "cannot rename " + tmp.string() + " to " + path + ": " + ec.message()};
  }
  return {};
}

}  // namespace rameno::io
