// libFuzzer target: the TOML config loader. The input is a config file; after a NUL byte,
// each line is a `--set section.key=value` override. Every input must either load or throw
// ConfigError (a message naming the source and the key); nothing else may escape.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/config/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const auto nul = input.find('\0');
  const std::string text = input.substr(0, nul);
  std::vector<std::string> overrides;
  if (nul != std::string::npos) {
    std::size_t start = nul + 1;
    while (start <= input.size()) {
      auto end = input.find('\n', start);
      if (end == std::string::npos) end = input.size();
      overrides.push_back(input.substr(start, end - start));
      start = end + 1;
    }
  }
  try {
    const granular::RunConfig c = granular::parse_config(text, "fuzz.toml", overrides);
    // A config that loads must load again from its resolved form, to the same thing: that is
    // how a resumed run checks that its file was written with the same config.
    const granular::RunConfig again = granular::parse_config(c.resolved_toml, "resolved");
    if (again.resolved_toml != c.resolved_toml) __builtin_trap();
  } catch (const granular::ConfigError&) {
  }
  return 0;
}
