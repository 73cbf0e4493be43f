// The summary a run prints and the one it stores agree: the speed is that of the steps, fixed
// before the final checkpoint is written (which, for a short run of many grains, takes a good
// part of the run's time and would lower a speed read after it).
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <string>

#include "protocol_test_util.hpp"

namespace granular {
namespace {

TEST(RunSummary, PrintedSpeedIsTheStoredOne) {
  const std::string path = test::temp_path("summary_speed.h5");
  const RunConfig c = parse_config(R"(
[system]
N = 2000
phi = 0.80
seed = 3
[protocol]
kind = "sllod"
shear_rate = 1e-3
steps = 20
warmup_strain = 0
)",
                                   "summary test");
  ::testing::internal::CaptureStdout();
  const int rc = test::run_config(c, path);
  const std::string out = ::testing::internal::GetCapturedStdout();
  ASSERT_EQ(rc, 0);
  const double stored = test::summary(path, "particle_steps_per_second");
  ASSERT_GT(stored, 0.0);
  EXPECT_NE(out.find(fmt::format("  speed: {:.4g} particle-steps/s\n", stored)), std::string::npos)
      << "printed:\n" << out << "stored: " << stored;
}

}  // namespace
}  // namespace granular
