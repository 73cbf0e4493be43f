// SL: constant shear rate under SLLOD + Lees-Edwards (docs/MODEL.md section 4.1).
#pragma once
#include "sim/protocol/run_driver.hpp"

namespace granular {
// Runs to protocol.strain (or protocol.steps); averages after protocol.warmup_strain.
// Returns the process exit status (0, or kExitInterrupted).
int run_sllod(RunDriver& driver);
}  // namespace granular
