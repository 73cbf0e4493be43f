// A kill between a run's last checkpoint (at its final step) and the commit of its summary
// leaves a file with every row and frame but no /summary. Resuming it records no row, and
// must still write the summary the uninterrupted run wrote, the energy-balance residual
// (work done by the shear = dissipated + change of stored and kinetic energy) included.
// Found by the SIGKILL harness in the ASan tree (chain 5 of seed 20261213: residual 0
// instead of the run's -3.6e-3); this test makes that kill moment deterministic.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <filesystem>
#include <fstream>

#include "child_process.hpp"
#include "file_compare.hpp"
#include "h5.hpp"

using namespace granular;
using namespace granular::reliability;
namespace fs = std::filesystem;

namespace {

// At least 50 series rows: the energy balance is evaluated from the 50th row on.
const char* kConfig = R"([system]
N = 32
phi = 0.84
seed = 6
[contact]
mu = 0.5
[protocol]
kind = "sllod"
shear_rate = 2e-3
steps = 600
warmup_strain = 0.0
[output]
series_interval = 5
snapshot_interval = 300
checkpoint_interval = 100
)";

// The file as the kill leaves it: the summary's attributes were never committed.
void remove_summary(const std::string& path) {
  h5::Location f = h5::open_file(path, h5::Mode::read_write);
  const h5::Location summary = f.group("summary");
  for (const auto& name : summary.attr_names()) ASSERT_GE(H5Adelete(summary.id(), name.c_str()), 0) << name;
}

double residual(const std::string& path) {
  return h5::open_file(path, h5::Mode::read).group("summary").attr_double("energy_balance_residual");
}

}  // namespace

TEST(ResumeAtEnd, KilledBeforeTheSummaryCommitWritesTheSameSummary) {
  const fs::path dir = fs::path(RELIABILITY_WORK_DIR) / "resume_at_end";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string config = (dir / "run.toml").string();
  std::ofstream(config) << kConfig;
  const std::string reference = (dir / "reference.h5").string(), killed = (dir / "killed.h5").string();
  auto run = [&](const std::string& out) {
    return run_child({GRANULAR_EXE, "run", config, "-o", out, "--threads", "1", "--quiet"});
  };
  ASSERT_EQ(run(reference).status, 0);
  // The residual of a real run is small but not zero: a reset to 0 is visible.
  ASSERT_NE(residual(reference), 0.0);
  fs::copy_file(reference, killed);
  remove_summary(killed);
  const ChildResult resumed = run(killed);
  ASSERT_TRUE(resumed.exited && resumed.status == 0) << resumed.describe();
  EXPECT_EQ(residual(killed), residual(reference));
  const auto diffs = compare_files(reference, killed, call_attributes());
  EXPECT_TRUE(diffs.empty()) << diffs.size() << " differences, first: " << (diffs.empty() ? "" : diffs.front());
}
