#include "commit_hook.hpp"

#include <dlfcn.h>

#include <cerrno>
#include <cstdio>

namespace granular::test {
std::function<void(const std::string&)>& commit_hook() {
  static std::function<void(const std::string&)> h;
  return h;
}

void on_commit(std::function<void(const std::string&)> h) { commit_hook() = std::move(h); }

}  // namespace granular::test

// Replaces libc's rename and renameat2 (a commit after a file's first exchanges the spare
// with the file, docs/FORMAT.md) for this executable (the simulator is linked statically into it).
extern "C" int rename(const char* from, const char* to) noexcept {
  static const auto real = reinterpret_cast<int (*)(const char*, const char*)>(dlsym(RTLD_NEXT, "rename"));
  const int rc = real(from, to);
  if (rc == 0 && granular::test::commit_hook()) {
    const int saved = errno;
    granular::test::commit_hook()(to);
    errno = saved;
  }
  return rc;
}

extern "C" int renameat2(int from_dir, const char* from, int to_dir, const char* to, unsigned int flags) noexcept {
  using Fn = int (*)(int, const char*, int, const char*, unsigned int);
  static const auto real = reinterpret_cast<Fn>(dlsym(RTLD_NEXT, "renameat2"));
  const int rc = real(from_dir, from, to_dir, to, flags);
  if (rc == 0 && granular::test::commit_hook()) {
    const int saved = errno;
    granular::test::commit_hook()(to);
    errno = saved;
  }
  return rc;
}
