#include "sim/core/provenance.hpp"

#include <unistd.h>

#include <array>
#include <ctime>

namespace granular {

std::map<std::string, std::string> provenance(const std::string& command_line, int threads) {
  std::array<char, 256> host{};
  gethostname(host.data(), host.size() - 1);
  std::time_t now = std::time(nullptr);
  std::array<char, 32> stamp{};
  std::strftime(stamp.data(), stamp.size(), "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  const char* user = std::getenv("USER");
  return {{"version", GRANULAR_VERSION},
          {"git_commit", GRANULAR_GIT_COMMIT},
          {"compiler", GRANULAR_COMPILER},
          {"build_type", GRANULAR_BUILD_TYPE},
          {"host", host.data()},
          {"created_utc", stamp.data()},
          {"command_line", command_line},
          {"threads", std::to_string(threads)},
          {"author", user ? user : "unknown"}};
}

}  // namespace granular
