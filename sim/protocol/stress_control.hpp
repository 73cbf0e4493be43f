// SC: stress control (docs/MODEL.md section 4.3, paper Sec. II B): SLLOD with the shear rate as a
// dynamical variable, d(gamma_dot)/dt = (S0 - S) / Q, S the contact shear stress (paper
// Eq. 1) of the current step.
#pragma once
#include "sim/protocol/run_driver.hpp"

namespace granular {
// Starts at protocol.initial_shear_rate; runs protocol.steps if > 0, else until the strain
// reaches protocol.strain. Averages over rows past warmup_strain (runs by strain) and past
// warmup_steps. The series column shear_rate holds the rate of each recorded step.
int run_stress_control(RunDriver& driver);
}  // namespace granular
