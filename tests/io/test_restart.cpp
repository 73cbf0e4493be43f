// Exact restart: a run stopped (its process "killed" after a checkpoint) and resumed from the
// file continues bit for bit like the straight run.
#include <gtest/gtest.h>

#include <filesystem>

#include "h5md.hpp"
#include "sim/config/config.hpp"
#include "sim/protocol/protocols.hpp"
#include "sim/protocol/run_driver.hpp"

using namespace granular;

namespace {
RunConfig small_config(int threads_tag = 0) {
  (void)threads_tag;
  return parse_config(R"(
[system]
N = 200
phi = 0.84
seed = 11
[contact]
mu = 0.5
[protocol]
kind = "sllod"
shear_rate = 2e-3
steps = 1000
warmup_strain = 0.0
[output]
series_interval = 50
snapshot_interval = 500
checkpoint_interval = 300
)", "test");
}

RunOptions opts(const std::string& path, int threads) {
  RunOptions o;
  o.output = path;
  o.threads = threads;
  o.quiet = true;
  o.overwrite = false;
  return o;
}

void expect_same_files(const std::string& a, const std::string& b) {
  h5md::Reader ra(a), rb(b);
  ASSERT_EQ(ra.frame_count(), rb.frame_count());
  for (long k = 0; k < long(ra.frame_count()); ++k) {
    auto fa = ra.frame(k), fb = rb.frame(k);
    EXPECT_EQ(fa.step, fb.step);
    EXPECT_EQ(fa.position, fb.position) << "frame " << k;
    EXPECT_EQ(fa.velocity, fb.velocity) << "frame " << k;
    EXPECT_EQ(fa.angular_velocity, fb.angular_velocity) << "frame " << k;
    EXPECT_EQ(fa.lees_edwards_offset, fb.lees_edwards_offset);
  }
  for (const auto& name : ra.series_names()) {
    auto sa = ra.series(name), sb = rb.series(name);
    EXPECT_EQ(sa.step, sb.step) << name;
    EXPECT_EQ(sa.value, sb.value) << name;
  }
  EXPECT_EQ(ra.attrs("summary").at("S_mean"), rb.attrs("summary").at("S_mean"));
}

void run_straight(const std::string& path, int threads) {
  std::filesystem::remove(path);
  RunDriver d(small_config(), opts(path, threads));
  ASSERT_TRUE(d.prepare());
  ASSERT_EQ(run_protocol(d), 0);
}

// Steps the SL protocol by hand to `stop_at`, then drops the driver without finishing:
// like a SIGKILL, everything after the last commit is lost.
void run_killed(const std::string& path, int threads, std::int64_t stop_at) {
  std::filesystem::remove(path);
  RunDriver d(small_config(), opts(path, threads));
  ASSERT_TRUE(d.prepare());
  Simulation& sim = d.sim();
  while (sim.step < stop_at) {
    const bool observe = d.observe_due(sim.step + 1);
    sim.sllod_step(d.config().protocol.shear_rate, observe);
    if (observe) d.record(measure(sim));
    d.end_of_step();
  }
}
}  // namespace

class Restart : public ::testing::TestWithParam<int> {};

TEST_P(Restart, KilledAndResumedRunMatchesStraightRunBitForBit) {
  const int threads = GetParam();
  const std::string dir = ::testing::TempDir();
  const std::string straight = dir + "/straight_" + std::to_string(threads) + ".h5";
  const std::string resumed = dir + "/resumed_" + std::to_string(threads) + ".h5";
  run_straight(straight, threads);
  run_killed(resumed, threads, 650);  // last commit at step 600
  {
    h5md::Reader r(resumed);
    EXPECT_EQ(r.series("shear_stress").step.back(), 600);
    EXPECT_FALSE(r.attrs("summary").count("completed"));
  }
  RunDriver d(small_config(), opts(resumed, threads));
  ASSERT_TRUE(d.prepare());
  EXPECT_TRUE(d.resumed());
  EXPECT_EQ(d.sim().step, 600);
  ASSERT_EQ(run_protocol(d), 0);
  expect_same_files(straight, resumed);
  // A completed file is not run again.
  RunDriver again(small_config(), opts(resumed, threads));
  EXPECT_FALSE(again.prepare());
}

INSTANTIATE_TEST_SUITE_P(Threads, Restart, ::testing::Values(1, 2));

TEST(Restart, ChangedConfigIsRefused) {
  const std::string path = ::testing::TempDir() + "/changed.h5";
  run_killed(path, 1, 320);
  RunConfig c = parse_config("[system]\nN = 200\nphi = 0.84\nseed = 12\n[protocol]\nsteps = 1000\n", "test");
  RunDriver d(c, opts(path, 1));
  try {
    d.prepare();
    FAIL() << "a file written with another config must not be resumed";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("different config"), std::string::npos) << e.what();
  }
}

TEST(Restart, Format1CheckpointResumesWithAValidList) {
  // A checkpoint of format 1 (summed displacements disp_x/disp_y, not the positions of the
  // last build) does not say where its list was built: the resume builds the list again, and
  // no contact may then be missing from it.
  const std::string path = ::testing::TempDir() + "/format1.h5";
  run_killed(path, 1, 650);  // last commit at step 600
  std::int64_t builds_saved = 0;
  {
    h5::Location f = h5::open_file(path, h5::Mode::read_write);
    h5::Location c = f.group("checkpoint");
    const std::size_t n = c.read_double("build_x").size();
    for (const char* name : {"build_x", "build_y"}) ASSERT_GE(H5Ldelete(c.id(), name, H5P_DEFAULT), 0);
    c.write("disp_x", std::vector<double>(n, 0.0), {n});
    c.write("disp_y", std::vector<double>(n, 0.0), {n});
    H5Adelete(c.id(), "format");
    c.attr("format", std::string(h5md::kCheckpointFormat1));
    builds_saved = std::int64_t(c.attr_double("list_builds"));
  }
  RunDriver d(small_config(), opts(path, 1));
  ASSERT_TRUE(d.prepare());
  ASSERT_TRUE(d.resumed());
  EXPECT_EQ(d.sim().step, 600);
  EXPECT_GT(d.sim().neighbors().builds(), builds_saved);
  auto all_contacts_listed = [](const Simulation& sim) {
    const Particles& p = sim.particles();
    const auto& start = sim.neighbors().start();
    const auto& partner = sim.neighbors().partner();
    for (std::size_t i = 0; i < p.size(); ++i)
      for (std::size_t j = i + 1; j < p.size(); ++j) {
        double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j];
        sim.box().minimum_image(dx, dy);
        const double sigma = p.radius[i] + p.radius[j];
        if (dx * dx + dy * dy >= sigma * sigma) continue;
        bool listed = false;
        for (auto k = start[i]; k < start[i + 1]; ++k) listed |= std::size_t(partner[std::size_t(k)]) == j;
        if (!listed) return false;
      }
    return true;
  };
  EXPECT_TRUE(all_contacts_listed(d.sim()));
  ASSERT_EQ(run_protocol(d), 0);
  EXPECT_EQ(d.sim().step, 1000);
  EXPECT_TRUE(all_contacts_listed(d.sim()));
}
