// A `granular` with only the subcommands the sweep tests need (run, plan, sweep), used while
// the main binary is built without cmd_sweep.cpp; the tests prefer the real binary.
#include <exception>
#include <fmt/format.h>

#include "commands.hpp"

void register_plan(CLI::App& app);
void register_sweep(CLI::App& app);

namespace granular::cli {
Action g_action;
std::string g_command_line;
}  // namespace granular::cli

int main(int argc, char** argv) {
  for (int i = 0; i < argc; ++i) granular::cli::g_command_line += (i ? " " : "") + std::string(argv[i]);
  CLI::App app{"granular (farm test build)"};
  app.require_subcommand(1);
  register_run(app);
  register_plan(app);
  register_sweep(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    return granular::cli::g_action ? granular::cli::g_action() : 0;
  } catch (const std::exception& e) {
    fmt::print(stderr, "granular: error: {}\n", e.what());
    return 1;
  }
}
