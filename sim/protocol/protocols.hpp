// Dispatch on protocol.kind (docs/MODEL.md section 4): each protocol is its own small file.
#pragma once
#include "sim/protocol/run_driver.hpp"

namespace granular {
// Runs the configured protocol on a prepared driver; returns the process exit status.
int run_protocol(RunDriver& driver);
}  // namespace granular
