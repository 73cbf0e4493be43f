// libFuzzer target: the H5MD reader on arbitrary bytes. The input is written to a file and
// read the way `fit`, `render` and `run --initial` read it; it must either read or throw
// h5::Error naming the file. Seeds: small files written by `granular run` (corpus/h5md).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "h5md.hpp"

namespace {
std::string scratch_path() {
  const char* dir = std::getenv("TMPDIR");
  return std::string(dir ? dir : "/tmp") + "/granular_fuzz_h5md_" + std::to_string(::getpid()) + ".h5";
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = scratch_path();
  if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(data, 1, size, f);
    std::fclose(f);
  } else {
    return 0;
  }
  try {
    granular::h5md::Reader r(path);
    for (long k = 0; k < long(r.frame_count()); ++k) (void)r.frame(k);
    (void)r.config_toml();
    (void)r.provenance();
    (void)r.run_number_if("N");
    for (const auto& name : r.series_names()) (void)r.series(name);
    if (r.has_table("sweep")) (void)r.table("sweep");
    (void)r.attrs("summary");
    if (r.has_checkpoint()) (void)r.checkpoint();
  } catch (const granular::h5::Error& e) {
    if (e.file() != path) __builtin_trap();  // every error names the file
  }
  return 0;
}
