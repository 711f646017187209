// rameno — inverse kinematics of an anatomically realistic H-Anim humanoid (see README.md).
#include <algorithm>
#include <iostream>

#include "command.hpp"

int main(int argc, char** argv) {
  using namespace rameno::cli;
  CLI::App app{"rameno: motion-capture markers to joint rotations of an anatomically realistic H-Anim humanoid,\n"
               "by inverse kinematics, with a sternoclavicular-acromioclavicular-glenohumeral shoulder.\n"
               "Lengths are metres inside, angles are degrees in files and on the command line.",
               "rameno"};
  app.set_version_flag("--version", std::string("rameno ") + RAMENO_VERSION);
  app.require_subcommand(1);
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
  try {
    if (action) action();
  } catch (const UsageError& e) {
    std::cerr << "rameno: " << e.what() << "\nRun 'rameno " << chosen << " --help' for the options.\n";
    return 2;
  } catch (const Failure& e) {
    std::cerr << "rameno: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "rameno: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
