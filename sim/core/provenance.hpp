// Build and run provenance stamped into every output file (parameters/provenance).
#pragma once
#include <map>
#include <string>

namespace granular {
// version, git commit, compiler, build type, host, UTC time, command line, threads.
std::map<std::string, std::string> provenance(const std::string& command_line, int threads);
}  // namespace granular
