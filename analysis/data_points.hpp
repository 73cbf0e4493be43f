// The measurements the fits consume, as plain structs: one steady state per (run, rate) and
// one quasi-static sample per QS file. Filled by the file-reading layer (run_set.hpp) or, in
// the tests, directly from planted values.
#pragma once
#include <cstddef>
#include <string>

#include "analysis/estimate.hpp"

namespace granular::analysis {

// Which process a steady state belongs to (docs/MODEL.md 4.4): the decreasing-rate process of a
// sweep is the solid branch, the increasing one the liquid branch. A constant-rate run of
// unknown history is `steady` unless its file says otherwise (parameters/run@branch).
enum class Branch { solid, liquid, steady };
// The protocol that produced the point (docs/MODEL.md 4.1-4.4).
enum class Method { sllod, quasistatic, stress, sweep };

const char* name_of(Branch b);
const char* name_of(Method m);

// A steady-state mean over a measuring window: shear stress S, pressure P (contact parts,
// paper Eqs. 1-2), coordination number Z, at shear rate `rate`.
struct StatePoint {
  double mu = 0, phi = 0, N = 0;
  Branch branch = Branch::steady;
  Method method = Method::sllod;
  double rate = 0;
  Estimate S, P, Z;
  std::size_t block_size = 0;  // rows per block behind the errors (0: unknown)
  std::string file;
};

// One quasi-static sample: the window-averaged S decides whether it is jammed (S > S_th).
struct QsSample {
  double mu = 0, phi = 0, N = 0;
  double sample = 0;
  Estimate S, P, Z;
  std::string file;
};

}  // namespace granular::analysis
