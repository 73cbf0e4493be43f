// Bit-for-bit comparison of two HDF5 files: every group, dataset and attribute, by name,
// type, shape and raw bytes, so that "the same" means the same numbers down to the last bit
// (NaN payloads included), not the same printed digits.
#pragma once
#include <set>
#include <string>
#include <vector>

namespace granular::reliability {

// Objects and attributes to leave out, e.g. "/parameters/provenance@created_utc" (an
// attribute) or "/checkpoint" (a whole subtree).
using IgnoreList = std::set<std::string>;

// The differences, one line each ("/observables/pressure/value: bytes differ at element 17");
// empty when the files agree.
std::vector<std::string> compare_files(const std::string& a, const std::string& b, const IgnoreList& ignore);

// What legitimately differs between two runs of the same config: the wall-clock time stamp
// and the measured speed.
const IgnoreList& timing_attributes();
// Those plus the recorded command line, for two runs written to different paths.
const IgnoreList& call_attributes();

}  // namespace granular::reliability
