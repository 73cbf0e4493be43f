// Each subcommand of `granular` lives in its own cmd_<name>.cpp and registers itself here.
#pragma once
#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace granular::cli {
// A subcommand's action returns the process exit status.
using Action = std::function<int()>;
// Set by a subcommand's callback; main() runs it after parsing.
extern Action g_action;
// The full command line, for provenance.
extern std::string g_command_line;
}  // namespace granular::cli

void register_run(CLI::App& app);
void register_config(CLI::App& app);
void register_export(CLI::App& app);
// Optional parts (compiled in when their library is built; see cli/CMakeLists.txt).
void register_fit(CLI::App& app);
void register_figure(CLI::App& app);
void register_paper(CLI::App& app);
void register_render(CLI::App& app);
void register_plan(CLI::App& app);
void register_sweep(CLI::App& app);
