// A sweep killed with SIGKILL part way resumes from its file without redoing finished rates
// and ends with exactly the file an uninterrupted run writes (the checkpoint restores the
// memory order, the neighbour list and the contact history, docs/MODEL.md section 4.4 / FORMAT).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include "commit_hook.hpp"
#include "protocol_test_util.hpp"

namespace granular {
namespace {

RunConfig resume_config() {
  return parse_config(R"(
[system]
N = 128
phi = 0.82
seed = 9
[contact]
mu = 1.0
[protocol]
kind = "sweep"
rate_max = 4e-3
rate_min = 1e-3
step_factor = 2.0
wait_strain = 0.1
measure_strain = 0.4
[output]
series_interval = 50
checkpoint_interval = 1500
)",
                      "sweep resume test");
}

// Rows of the sweep table already in the file (0 while it has none or is being replaced).
std::size_t table_rows(const std::string& path) {
  try {
    h5md::Reader r(path);
    if (!r.has_table("sweep")) return 0;
    return r.table("sweep").columns.at("S").size();
  } catch (const std::exception&) {
    return 0;
  }
}

TEST(SweepResume, KilledSweepResumesBitForBit) {
  const std::string whole = test::temp_path("sweep_whole.h5"), killed = test::temp_path("sweep_killed.h5");
  std::filesystem::remove(killed);
  // The killed run: a child process writes the file and SIGKILLs itself at the first commit
  // that holds two rates (commit_hook.hpp: no race with the run's end).
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    test::on_commit([&](const std::string& path) {
      if (path == killed && table_rows(killed) >= 2) raise(SIGKILL);
    });
    int rc = 1;
    try {
      rc = test::run_config(resume_config(), killed);
    } catch (...) {
    }
    _exit(rc);
  }
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "the child was not killed at its commit";
  const std::size_t done = table_rows(killed);
  ASSERT_GE(done, 2u);
  ASSERT_LT(done, 6u);
  {
    h5md::Reader r(killed);
    EXPECT_EQ(r.attrs("summary").count("completed"), 0u);
  }

  // Resume: the finished rates are not redone (the run starts past their windows).
  {
    RunDriver d(resume_config(), test::quiet_options(killed, false));
    ASSERT_TRUE(d.prepare());
    ASSERT_TRUE(d.resumed());
    EXPECT_GE(d.protocol_state.at("sweep_point"), double(done));
    h5md::Reader r0(killed);
    const double last_end = r0.table("sweep").columns.at("strain_end").back();
    EXPECT_GE(d.sim().strain, last_end);
    ASSERT_EQ(run_protocol(d), 0);
  }
  ASSERT_EQ(test::run_config(resume_config(), whole), 0);

  h5md::Reader a(whole), b(killed);
  const auto ta = a.table("sweep"), tb = b.table("sweep");
  ASSERT_EQ(ta.columns.size(), tb.columns.size());
  for (const auto& [name, col] : ta.columns) {
    ASSERT_EQ(col.size(), 6u) << name;
    for (std::size_t k = 0; k < col.size(); ++k) EXPECT_EQ(col[k], tb.columns.at(name)[k]) << name << " row " << k;
  }
  const h5md::Frame fa = a.frame(-1), fb = b.frame(-1);
  EXPECT_EQ(fa.step, fb.step);
  for (std::size_t k = 0; k < fa.position.size(); ++k) ASSERT_EQ(fa.position[k], fb.position[k]) << k;
  for (std::size_t k = 0; k < fa.velocity.size(); ++k) ASSERT_EQ(fa.velocity[k], fb.velocity[k]) << k;
  const auto sa = a.series("shear_stress"), sb = b.series("shear_stress");
  ASSERT_EQ(sa.value.size(), sb.value.size());
  for (std::size_t k = 0; k < sa.value.size(); ++k) ASSERT_EQ(sa.value[k], sb.value[k]) << k;
  EXPECT_EQ(a.attrs("summary").at("S_mean"), b.attrs("summary").at("S_mean"));
}

}  // namespace
}  // namespace granular
