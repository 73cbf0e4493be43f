#include "sim/protocol/protocols.hpp"

#include <stdexcept>

#include "sim/protocol/sllod_protocol.hpp"

namespace granular {

int run_protocol(RunDriver& driver) {
  const std::string& kind = driver.config().protocol.kind;
  if (kind == "sllod") return run_sllod(driver);
  throw std::runtime_error("protocol.kind = \"" + kind + "\" is not available in this build yet");
}

}  // namespace granular
