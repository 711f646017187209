// The subcommand registry and the bundled data folder (command.hpp), shared by the command-line
// tool and the Python module (python/), which parse the same options.
#include <cstdlib>
#include <filesystem>

#include "command.hpp"

namespace rameno::cli {

std::vector<Command>& commands() {
  static std::vector<Command> list;
  return list;
}

bool register_command(Command c) {
  commands().push_back(std::move(c));
  return true;
}

namespace {
std::string& data_dir_override() {
  static std::string dir;
  return dir;
}
}  // namespace

void set_data_dir(std::string dir) { data_dir_override() = std::move(dir); }

std::string data_dir() {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("RAMENO_DATA_DIR"); env && *env) return env;
  if (!data_dir_override().empty()) return data_dir_override();
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "rameno";
    if (fs::exists(installed / "models", ec)) return installed.string();
  }
  return RAMENO_DATA_DIR;
}

}  // namespace rameno::cli
