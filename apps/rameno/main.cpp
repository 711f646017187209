// rameno — inverse kinematics of an anatomically realistic H-Anim humanoid (see README.md).
#include <algorithm>
#include <iostream>

#include "command.hpp"
#include "common.hpp"
#include "rameno/io/result.hpp"

int main(int argc, char** argv) {
  using namespace rameno::cli;
  CLI::App app{"rameno: motion-capture markers to joint rotations of an anatomically realistic H-Anim humanoid,\n"
               "by inverse kinematics, with a sternoclavicular-acromioclavicular-glenohumeral shoulder.\n"
               "Lengths are metres inside, angles are degrees in files and on the command line.",
               "rameno"};
  app.set_version_flag("--version", std::string("rameno ") + RAMENO_VERSION);
  app.require_subcommand(1);
  // Logging, before or after the subcommand (the subcommands fall through to these).
  std::string log_level = "warn";
  app.add_option("--log-level", log_level,
                 "What goes to stderr: error (errors only), warn (and warnings, at most 10 of a batch; the default), "
                 "info (every warning), debug (and solve's per-frame lines)")
      ->check(CLI::IsMember({"error", "warn", "info", "debug"}))
      ->capture_default_str();
  app.add_option("--log-json", run_log().json_path,
                 "Also write every warning and error of the run to FILE, one JSON object a line (level, command, "
                 "message, file, line; the last line the exit code), whatever --log-level");
  app.fallthrough();
  app.failure_message([](const CLI::App* failed, const CLI::Error& e) {
    std::string path;
    for (const CLI::App* a = failed; a; a = a->get_parent()) path = a->get_name() + (path.empty() ? "" : " " + path);
    // A subcommand's missing positional is reported by the top-level app: point at the subcommand's help.
    if (!failed->get_parent() && !failed->get_subcommands().empty()) path += " " + failed->get_subcommands().front()->get_name();
    return "rameno: " + std::string(e.what()) + "\nRun '" + path + " --help' for the options.\n";
  });
  std::function<void()> action;
  std::string chosen;  // the subcommand, for the --help hint of a usage error found after parsing
  std::sort(commands().begin(), commands().end(), [](const Command& a, const Command& b) { return a.name < b.name; });
  for (auto& c : commands()) {
    CLI::App* sub = app.add_subcommand(c.name, c.description);
    auto run = c.setup(*sub);
    sub->callback([&action, &chosen, run, name = c.name] {
      action = run;
      chosen = name;
    });
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  RunLog& log = run_log();
  log.level = log_level == "error" ? LogLevel::error
              : log_level == "info" ? LogLevel::info
              : log_level == "debug" ? LogLevel::debug
                                     : LogLevel::warn;
  log.command = chosen;
  int rc = 0;
  try {
    if (action) action();
  } catch (const UsageError& e) {
    std::cerr << "rameno: " << e.what() << "\nRun 'rameno " << chosen << " --help' for the options.\n";
    log.record("error", e.what());
    rc = 2;
  } catch (const Failure& e) {
    std::cerr << "rameno: " << e.what() << "\n";
    log.record("error", e.what());
    rc = 1;
  } catch (const std::exception& e) {
    std::cerr << "rameno: error: " << e.what() << "\n";
    log.record("error", e.what());
    rc = 1;
  }
  if (!log.json_path.empty()) {
    std::string text;
    for (const auto& l : log.lines) text += l + "\n";
    text += "{\"level\":\"info\",\"command\":\"" + chosen + "\",\"message\":\"exit\",\"exit_code\":" + std::to_string(rc) + "}\n";
    if (auto e = rameno::io::write_file_atomic(log.json_path, text); !e) {
      std::cerr << "rameno: --log-json: " << e.error().to_string() << "\n";
      if (rc == 0) rc = 1;
    }
  }
  return rc;
}
