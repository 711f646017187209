#pragma once
// The CLI is thin: one subcommand per file (apps/rameno/<name>.cpp). Each file registers itself
// with register_command() from a static initialiser; main.cpp builds the CLI11 app from the list.
// Exit codes: 0 success, 1 a file or data error (message on stderr), 2 bad usage.

#include <CLI/CLI.hpp>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "rameno/core/result.hpp"

namespace rameno::cli {

/// Thrown by a subcommand for an error in a file or in the data: exit code 1, message on stderr.
struct Failure : std::runtime_error {
  using std::runtime_error::runtime_error;
};
/// Thrown for bad usage found after parsing (e.g. a value the parser could not check): exit code 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A library error as the CLI reports it: UsageError for an argument the user gave
/// (ParseError::argument), Failure for a file or the data.
[[noreturn]] inline void throw_error(const ParseError& e) {
  if (e.argument) throw UsageError(e.to_string());
  throw Failure(e.to_string());
}

struct Command {
  std::string name;
  std::string description;
  /// Adds options to `sub` and returns the action to run when the subcommand was chosen.
  std::function<std::function<void()>(CLI::App& sub)> setup;
};

std::vector<Command>& commands();
bool register_command(Command c);

/// The folder of rameno's bundled data (models, marker sets, trials): $RAMENO_DATA_DIR, else the
/// folder set_data_dir gave (the Python module's), else the installed share/rameno next to the
/// program, else the source tree's data/.
std::string data_dir();
void set_data_dir(std::string dir);

}  // namespace rameno::cli
