// QS: quasi-static shear (MODEL.md section 4.2, paper Sec. II B): an affine strain step
// x_i += d_gamma y_i, offset += d_gamma L, then relaxation under the contact forces alone
// until the kinetic energy per particle is below E_th; repeated up to protocol.strain.
#pragma once
#include "sim/protocol/run_driver.hpp"

namespace granular {
// Records S, P, Z of the relaxed state after every output.series_interval-th strain step
// (series_interval counts strain steps here, not MD steps). Returns the exit status.
int run_quasistatic(RunDriver& driver);
}  // namespace granular
