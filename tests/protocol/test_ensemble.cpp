// Ensembles ([system] samples = K): one file per sample, seed + k, each from its own random
// state; a finished ensemble is not rerun. Below jamming every sample's QS stress is < S_th.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>
#include <iterator>

#include "commit_hook.hpp"
#include "protocol_test_util.hpp"
#include "sim/protocol/ensemble.hpp"

namespace granular {
namespace {

TEST(Ensemble, SamplePathsAndConfigs) {
  EXPECT_EQ(sample_path("/tmp/out/run.h5", 3), "/tmp/out/run.sample0003.h5");
  EXPECT_EQ(sample_path("run", 12), "run.sample0012.h5");
  const RunConfig base = parse_config("[system]\nseed = 40\nsamples = 5\n", "ensemble test");
  const RunConfig c = sample_config(base, 2);
  EXPECT_EQ(c.system.seed, 42);
  EXPECT_EQ(c.system.sample, 2);
  EXPECT_EQ(c.system.samples, 5);
  EXPECT_EQ(c.system.N, base.system.N);
}

TEST(Ensemble, OneFilePerSampleFromItsOwnState) {
  const RunConfig base = parse_config(R"(
[system]
N = 64
phi = 0.70
seed = 100
samples = 3
[contact]
mu = 1.0
[protocol]
kind = "quasistatic"
strain = 0.002
warmup_strain = 0.001
strain_step = 1e-6
)",
                                      "ensemble test");
  const std::string out = test::temp_path("ensemble.h5");
  for (int k = 0; k < 3; ++k) std::filesystem::remove(sample_path(out, k));
  ASSERT_EQ(run_ensemble(base, test::quiet_options(out, false), 0, 3), 0);
  std::vector<std::vector<double>> first_positions;
  for (int k = 0; k < 3; ++k) {
    const std::string path = sample_path(out, k);
    ASSERT_TRUE(std::filesystem::exists(path)) << path;
    h5md::Reader r(path);
    EXPECT_EQ(r.run_number("seed"), 100.0 + k);
    EXPECT_EQ(r.run_number("sample"), double(k));
    EXPECT_EQ(r.run_string("protocol"), "quasistatic");
    EXPECT_EQ(r.attrs("summary").at("completed"), 1.0);
    EXPECT_LT(std::fabs(r.attrs("summary").at("S_mean")), 1e-7);  // unjammed: below S_th
    first_positions.push_back(r.frame(0).position);
  }
  EXPECT_NE(first_positions[0], first_positions[1]);
  EXPECT_NE(first_positions[1], first_positions[2]);
  // Running the ensemble again finds every sample complete and leaves the files alone: no
  // commit at all (a rewrite renames a new file over the old one, whatever the clock's
  // resolution), the same inode and the same bytes.
  std::vector<ino_t> inodes;
  std::vector<std::string> bytes;
  for (int k = 0; k < 3; ++k) {
    struct stat st {};
    ASSERT_EQ(::stat(sample_path(out, k).c_str(), &st), 0);
    inodes.push_back(st.st_ino);
    std::ifstream in(sample_path(out, k), std::ios::binary);
    bytes.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  std::vector<std::string> commits;
  test::on_commit([&](const std::string& path) { commits.push_back(path); });
  const int rc = run_ensemble(base, test::quiet_options(out, false), 0, 3);
  test::on_commit({});
  ASSERT_EQ(rc, 0);
  EXPECT_TRUE(commits.empty()) << commits.size() << " commits, first " << (commits.empty() ? "" : commits.front());
  for (int k = 0; k < 3; ++k) {
    struct stat st {};
    ASSERT_EQ(::stat(sample_path(out, k).c_str(), &st), 0);
    EXPECT_EQ(st.st_ino, inodes[k]) << "sample " << k << " was replaced";
    std::ifstream in(sample_path(out, k), std::ios::binary);
    EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()), bytes[k])
        << "sample " << k << " was changed";
  }
}

}  // namespace
}  // namespace granular
