// quadloop: closed-loop physics testbed for quadrotor motion planning. One program, subcommands.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <string>

#include "planner/map_file.h"
#include "sim/app/commands.h"
#include "sim/scenario/errors.h"

int main(int argc, char** argv) {
  CLI::App app{"quadloop: closed-loop physics testbed for quadrotor motion planning"};
  app.require_subcommand(1);
  quadloop::app::RegisterCommands(app);
  std::string allowed;
  bool known = false;
  for (const CLI::App* sub : app.get_subcommands({})) {
    allowed += (allowed.empty() ? "" : ", ") + sub->get_name();
    known = known || (argc > 1 && sub->get_name() == argv[1]);
  }
  if (argc > 1 && argv[1][0] != '-' && !known) {
    std::fprintf(stderr, "quadloop: error: unknown subcommand '%s': allowed %s\n", argv[1],
                 allowed.c_str());
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::RuntimeError& e) {
    return e.get_exit_code();  // a command's own non-zero status, its message already printed
  } catch (const CLI::ParseError& e) {
    // --help prints and exits 0; any other command-line error is bad input: status 2.
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const quadloop::sim::UserError& e) {
    std::fprintf(stderr, "quadloop: error: %s\n", e.what());
    return 2;
  } catch (const quadloop::planner::MapError& e) {
    std::fprintf(stderr, "quadloop: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quadloop: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}
