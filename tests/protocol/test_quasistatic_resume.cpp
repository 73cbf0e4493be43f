// QS killed with SIGKILL (checkpoints fall inside relaxations, FIRE state included) resumes
// from its file and ends with exactly the file of an uninterrupted run.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include "commit_hook.hpp"
#include "protocol_test_util.hpp"

namespace granular {
namespace {

RunConfig qs_resume_config() {
  return parse_config(R"(
[system]
N = 256
phi = 0.87
seed = 6
[contact]
mu = 0.5
[protocol]
kind = "quasistatic"
strain = 0.2
warmup_strain = 0.05
strain_step = 1e-4
relax = "fire"
qs_variant = "paper"
[output]
series_interval = 5
checkpoint_interval = 997
)",
                      "qs resume test");
}

// Step of the file's checkpoint (0 while unreadable or replaced).
double checkpoint_step(const std::string& path) {
  try {
    h5md::Reader r(path);
    return r.has_checkpoint() ? r.checkpoint().scalar.at("step") : 0.0;
  } catch (const std::exception&) {
    return 0.0;
  }
}

TEST(QuasistaticResume, KilledFireRunResumesBitForBit) {
  const std::string whole = test::temp_path("qs_whole.h5"), killed = test::temp_path("qs_killed.h5");
  std::filesystem::remove(killed);
  // The child SIGKILLs itself at its first commit past step 3000 (commit_hook.hpp: no race
  // with the run's end).
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    test::on_commit([&](const std::string& path) {
      if (path == killed && checkpoint_step(killed) >= 3000) raise(SIGKILL);
    });
    int rc = 1;
    try {
      rc = test::run_config(qs_resume_config(), killed);
    } catch (...) {
    }
    _exit(rc);
  }
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "the child was not killed at its commit";
  {
    RunDriver d(qs_resume_config(), test::quiet_options(killed, false));
    ASSERT_TRUE(d.prepare());
    ASSERT_TRUE(d.resumed());
    EXPECT_GT(d.protocol_state.at("qs_steps_done"), 0.0);
    EXPECT_LT(d.protocol_state.at("qs_steps_done"), 2000.0);
    ASSERT_EQ(run_protocol(d), 0);
  }
  ASSERT_EQ(test::run_config(qs_resume_config(), whole), 0);
  h5md::Reader a(whole), b(killed);
  const h5md::Frame fa = a.frame(-1), fb = b.frame(-1);
  EXPECT_EQ(fa.step, fb.step);
  for (std::size_t k = 0; k < fa.position.size(); ++k) ASSERT_EQ(fa.position[k], fb.position[k]) << k;
  const auto sa = a.series("shear_stress"), sb = b.series("shear_stress");
  ASSERT_EQ(sa.value.size(), sb.value.size());
  for (std::size_t k = 0; k < sa.value.size(); ++k) ASSERT_EQ(sa.value[k], sb.value[k]) << k;
  for (const char* key : {"S_mean", "relax_steps_mean", "relax_steps_max"})
    EXPECT_EQ(a.attrs("summary").at(key), b.attrs("summary").at(key)) << key;
}

}  // namespace
}  // namespace granular
