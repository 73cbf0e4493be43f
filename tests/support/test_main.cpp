// main() of every test program. Each process gets a scratch directory of its own, removed at
// exit, as ::testing::TempDir() (TEST_TMPDIR) and std::filesystem::temp_directory_path()
// (TMPDIR): test programs of two build trees, or two ctest runs, on one machine then never
// write the same file.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cstdio>
#include <filesystem>
#include <string>

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  const char* base = std::getenv("TMPDIR");
  std::string dir = std::string(base && *base ? base : "/tmp") + "/granular-test-XXXXXX";
  const bool own = ::mkdtemp(dir.data()) != nullptr;
  if (own) {
    ::setenv("TEST_TMPDIR", dir.c_str(), 1);
    ::setenv("TMPDIR", dir.c_str(), 1);
  } else {
    std::fprintf(stderr, "test_main: no scratch directory under %s; using it as it is\n", base ? base : "/tmp");
  }
  const int rc = RUN_ALL_TESTS();
  if (own) {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
  return rc;
}
