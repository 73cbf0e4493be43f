// granular: one binary, one subcommand per job (run, config, export, fit, render, ...).
#include <cstdio>
#include <exception>
#include <fmt/format.h>

#include "commands.hpp"

namespace granular::cli {
Action g_action;
std::string g_command_line;
}  // namespace granular::cli

int main(int argc, char** argv) {
  for (int i = 0; i < argc; ++i) granular::cli::g_command_line += (i ? " " : "") + std::string(argv[i]);
  CLI::App app{"granular: sheared frictional granular disks near jamming "
               "(Otsuki & Hayakawa, PRE 83, 051301 (2011)), end to end"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("granular ") + GRANULAR_VERSION + " (" + GRANULAR_GIT_COMMIT + ")");
  register_run(app);
  register_config(app);
  register_export(app);
#ifdef GRANULAR_HAS_FIT
  register_fit(app);
#endif
#ifdef GRANULAR_HAS_FIGURE
  register_figure(app);
#endif
#ifdef GRANULAR_HAS_PAPER
  register_paper(app);
#endif
#ifdef GRANULAR_HAS_RENDER
  register_render(app);
#endif
#ifdef GRANULAR_HAS_PLAN
  register_plan(app);
#endif
#ifdef GRANULAR_HAS_SWEEP
  register_sweep(app);
#endif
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
