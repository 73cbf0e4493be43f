// QS: quasi-static shear (docs/MODEL.md section 4.2, paper Sec. II B): an affine strain step
// x_i += d_gamma y_i, offset += d_gamma L that also loads the tangential springs (stick rule),
// then relaxation under the contact forces alone until force balance and KE/N < E_th
// (qs_variant "equilibrium") or KE/N < E_th alone ("paper"); repeated up to protocol.strain.
#pragma once
#include "sim/protocol/run_driver.hpp"

namespace granular {
// Records S, P, Z of the relaxed state after every output.series_interval-th strain step
// (series_interval counts strain steps here, not MD steps). Returns the exit status.
int run_quasistatic(RunDriver& driver);
}  // namespace granular
