#include "sim/protocol/protocols.hpp"

#include <stdexcept>

#include "sim/protocol/quasistatic.hpp"
#include "sim/protocol/sllod_protocol.hpp"
#include "sim/protocol/stress_control.hpp"
#include "sim/protocol/sweep.hpp"

namespace granular {

int run_protocol(RunDriver& driver) {
  const std::string& kind = driver.config().protocol.kind;
  if (kind == "sllod") return run_sllod(driver);
  if (kind == "quasistatic") return run_quasistatic(driver);
  if (kind == "stress") return run_stress_control(driver);
  if (kind == "sweep") return run_sweep(driver);
  throw std::runtime_error("protocol.kind = \"" + kind + "\" is not a known protocol");
}

}  // namespace granular
