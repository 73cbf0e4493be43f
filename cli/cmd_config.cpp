// granular config --defaults | --check CONFIG.toml [--set ...]
#include <fmt/format.h>

#include "commands.hpp"
#include "sim/config/config.hpp"

void register_config(CLI::App& app) {
  auto defaults = std::make_shared<bool>(false);
  auto check = std::make_shared<std::string>();
  auto sets = std::make_shared<std::vector<std::string>>();
  CLI::App* c = app.add_subcommand("config", "print the default config, or check and resolve a config");
  c->add_flag("--defaults", *defaults, "print every key with its default, range and unit as commented TOML");
  c->add_option("--check", *check, "validate CONFIG.toml and print it fully resolved");
  c->add_option("--set", *sets, "override a key: section.key=value (repeatable)");
  c->callback([=] {
    granular::cli::g_action = [=]() -> int {
      if (*defaults) {
        fmt::print("{}", granular::defaults_toml());
        return 0;
      }
      if (!check->empty()) {
        fmt::print("{}", granular::load_config(*check, *sets).resolved_toml);
        return 0;
      }
      fmt::print(stderr, "granular config: give --defaults or --check CONFIG.toml\n");
      return 2;
    };
  });
}
