// `granular sweep` end to end with the real binary: the MPI farm gives the same files as
// the runs done one by one; a worker killed mid-run costs only that run, and a second
// invocation completes the set without recomputing finished runs; a malformed plan is
// rejected before anything runs.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "farm/manifest.hpp"
#include "farm/plan.hpp"
#include "farm/worker.hpp"
#include "h5md.hpp"

namespace fs = std::filesystem;
using namespace granular;
using nlohmann::json;

namespace {

const std::string kExe = FARM_GRANULAR_EXE;

// A fresh folder with a tiny base config: 64 disks, a few hundred SL steps.
// snapshot: steps between snapshots (0: first and last frame only; every commit copies the
// file, so long runs keep it small).
fs::path fresh(const std::string& name, int snapshot = 100) {
  const fs::path d = fs::path(FARM_TEST_DIR) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  std::ofstream(d / "base.toml") << "[system]\nN = 64\nphi = 0.84\nseed = 5\n"
                                    "[protocol]\nkind = \"sllod\"\nshear_rate = 1e-3\nsteps = 300\nwarmup_strain = 0\n"
                                    "[output]\nseries_interval = 20\ncheckpoint_interval = 2000\nsnapshot_interval = "
                                 << snapshot << "\n";
  return d;
}

using Env = std::map<std::string, std::string>;

pid_t spawn(const std::vector<std::string>& args, const fs::path& log, const Env& env = {}) {
  std::vector<std::string> a = args;
  std::vector<char*> argv;
  for (auto& s : a) argv.push_back(s.data());
  argv.push_back(nullptr);
  std::vector<std::string> kv;
  for (char** e = environ; *e; ++e)
    if (!env.count(std::string(*e).substr(0, std::string(*e).find('=')))) kv.emplace_back(*e);
  for (const auto& [k, v] : env) kv.push_back(k + "=" + v);
  std::vector<char*> envp;
  for (auto& s : kv) envp.push_back(s.data());
  envp.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    FILE* f = std::fopen(log.c_str(), "a");
    if (f) {
      dup2(fileno(f), 1);
      dup2(fileno(f), 2);
    }
    execve(argv[0], argv.data(), envp.data());
    _exit(127);
  }
  return pid;
}

std::string slurp(const fs::path& p);

// The hold shim (tests/reliability/hold_shim.c): every run whose file ends with one of
// `files` holds at its first commit until DIR/release exists. A hold is a state the run stays
// in, so the test needs no race with the run's own end.
struct Holds {
  fs::path dir;
  explicit Holds(const fs::path& d) : dir(d) {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  Env env(const std::vector<std::string>& files) const {
    std::string match;
    for (const auto& f : files) {  // appended: GCC 12 warns falsely on "/" + f (-Wrestrict, its bug 105329)
      if (!match.empty()) match += ':';
      match += '/';
      match += f;
    }
    return {{"LD_PRELOAD", FARM_HOLD_SHIM}, {"GRANULAR_HOLD_DIR", dir.string()}, {"GRANULAR_HOLD_AT", "1"},
            {"GRANULAR_HOLD_EACH", "1"}, {"GRANULAR_HOLD_EVENT", "commit"}, {"GRANULAR_HOLD_MATCH", match}};
  }
  // Held pid -> the file it committed.
  std::map<long, std::string> held() const {
    std::map<long, std::string> h;
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string name = e.path().filename().string();
      if (name.rfind("held.", 0) != 0) continue;
      std::istringstream in(slurp(e.path()));
      long n = 0;
      std::string path;
      if (in >> n >> path) h[std::stol(name.substr(5))] = fs::path(path).filename().string();
    }
    return h;
  }
  bool signalled(long pid) const { return fs::exists(dir / ("signalled." + std::to_string(pid))); }
  void release() const { std::ofstream(dir / "release") << "go\n"; }
};

ino_t inode(const fs::path& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 ? st.st_ino : 0;
}

int wait_for(pid_t pid) {
  int st = 0;
  waitpid(pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

// As wait_for, but a process still there after `limit` (a hung launcher) is SIGKILLed and
// reported as -1: the test fails instead of hanging.
int wait_for(pid_t pid, std::chrono::milliseconds limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  int st = 0;
  while (std::chrono::steady_clock::now() < end) {
    if (waitpid(pid, &st, WNOHANG) == pid) return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  kill(pid, SIGKILL);
  waitpid(pid, &st, 0);
  return -1;
}

int run(const std::vector<std::string>& args, const fs::path& log) { return wait_for(spawn(args, log)); }

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Every frame and every series of two files, bit for bit, and the same completed summary.
void expect_same_run(const std::string& a, const std::string& b) {
  h5md::Reader ra(a), rb(b);
  ASSERT_EQ(ra.frame_count(), rb.frame_count()) << a;
  ASSERT_GE(ra.frame_count(), 2u);
  for (std::size_t k = 0; k < ra.frame_count(); ++k) {
    const auto fa = ra.frame(long(k)), fb = rb.frame(long(k));
    EXPECT_EQ(fa.step, fb.step);
    EXPECT_EQ(fa.strain, fb.strain);
    EXPECT_EQ(fa.lees_edwards_offset, fb.lees_edwards_offset);
    EXPECT_EQ(fa.position, fb.position) << a << " frame " << k;
    EXPECT_EQ(fa.velocity, fb.velocity) << a << " frame " << k;
    EXPECT_EQ(fa.angular_velocity, fb.angular_velocity) << a << " frame " << k;
  }
  ASSERT_EQ(ra.series_names(), rb.series_names());
  for (const auto& n : ra.series_names()) {
    const auto sa = ra.series(n), sb = rb.series(n);
    EXPECT_EQ(sa.step, sb.step) << n;
    EXPECT_EQ(sa.value, sb.value) << a << " series " << n;
  }
  EXPECT_EQ(ra.attrs("summary").at("completed"), 1.0);
  EXPECT_EQ(ra.attrs("summary").at("S_mean"), rb.attrs("summary").at("S_mean"));
}

// Runs one run of the plan on its own, as a user would with `granular run`.
void run_serially(const farm::Plan& plan, const farm::PlanRun& r, const fs::path& out) {
  std::vector<std::string> a = {kExe};
  for (const auto& s : farm::run_arguments(plan, r, out.string(), 1)) a.push_back(s);
  ASSERT_EQ(run(a, out.string() + ".log"), 0) << slurp(out.string() + ".log");
}

// The fields of /proc/PID/stat after the command name (which may hold spaces): state, ppid, ...
std::string stat_fields(long pid) {
  std::ifstream stat(fmt::format("/proc/{}/stat", pid));
  std::string line;
  if (!std::getline(stat, line)) return "";
  const auto close = line.rfind(')');
  return close == std::string::npos || close + 2 >= line.size() ? "" : line.substr(close + 2);
}

// The state letter ('R', 'S', 'T' stopped, 'Z' zombie), or 0 if gone.
char process_state(long pid) {
  const std::string f = stat_fields(pid);
  return f.empty() ? 0 : f[0];
}

pid_t parent_of(long pid) {
  std::istringstream rest(stat_fields(pid));
  std::string state;
  pid_t ppid = 0;
  rest >> state >> ppid;
  return ppid;
}

json manifest(const fs::path& dir) { return json::parse(slurp(dir / "sweep.json")); }

const json& entry(const json& m, const std::string& name) {
  for (const auto& r : m["runs"])
    if (r["name"] == name) return r;
  throw std::runtime_error("no run " + name);
}

}  // namespace

TEST(Sweep, MpiFarmOfSixRunsEqualsTheSerialRuns) {
  const std::string mpirun = FARM_MPIRUN;
  if (mpirun.empty()) GTEST_SKIP() << "built without MPI";
  const fs::path d = fresh("mpi_equals_serial");
  std::ofstream(d / "plan.toml") << "base = \"base.toml\"\n[grid]\n\"contact.mu\" = [0.0, 2.0]\n"
                                    "\"protocol.steps\" = [200, 400, 300]\n";
  setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
  setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  const int rc = run({mpirun, "--oversubscribe", "-n", "3", kExe, "sweep", (d / "plan.toml").string(), "-o",
                      (d / "out").string(), "--threads", "1"},
                     d / "mpirun.log");
  ASSERT_EQ(rc, 0) << slurp(d / "mpirun.log");
  const farm::Plan plan = farm::load_plan((d / "plan.toml").string());
  ASSERT_EQ(plan.runs.size(), 6u);
  const json m = manifest(d / "out");
  ASSERT_EQ(m["invocations"].size(), 1u);
  EXPECT_EQ(m["invocations"][0]["mode"], "mpi");
  EXPECT_EQ(m["invocations"][0]["workers"], 2);
  std::vector<std::pair<double, std::int64_t>> starts;  // (start, steps)
  for (const auto& r : plan.runs) {
    const json& e = entry(m, r.name);
    EXPECT_EQ(e["state"], "done") << r.name;
    ASSERT_EQ(e["attempts"].size(), 1u) << r.name;
    const json& a = e["attempts"][0];
    EXPECT_GE(a["rank"].get<int>(), 1);  // rank 0 only hands out
    EXPECT_LE(a["rank"].get<int>(), 2);
    EXPECT_EQ(a["exit_status"], 0);
    EXPECT_FALSE(a["resumed"].get<bool>());
    EXPECT_GE(a["end_epoch"].get<double>(), a["start_epoch"].get<double>());
    starts.emplace_back(a["start_epoch"].get<double>(), r.config.protocol.steps);
    run_serially(plan, r, d / ("serial_" + r.file()));
    expect_same_run((d / "out" / r.file()).string(), (d / ("serial_" + r.file())).string());
  }
  // Longest first: the two 400-step runs are the first two handed out.
  std::sort(starts.begin(), starts.end());
  EXPECT_EQ(starts[0].second, 400);
  EXPECT_EQ(starts[1].second, 400);
  EXPECT_EQ(starts[5].second, 200);
}

// The long run is held at its first commit (the hold shim) and killed (SIGKILL) once the
// short runs are done: no race with the run's own end, however fast or loaded the machine.
TEST(Sweep, KilledWorkerLosesOnlyItsRunAndTheSecondInvocationCompletesTheSet) {
  const fs::path d = fresh("kill_and_resume", 0);
  // One long run (started first) and three short ones that finish while it is held.
  std::ofstream(d / "plan.toml") << "base = \"base.toml\"\n[grid]\n\"protocol.steps\" = [300, 200, 400, 200000]\n";
  const farm::Plan plan = farm::load_plan((d / "plan.toml").string());
  const std::string long_run = plan.runs[3].name;
  const fs::path out = d / "out";
  const std::vector<std::string> sweep = {kExe, "sweep", (d / "plan.toml").string(), "-o", out.string(),
                                          "--jobs", "2", "--local"};
  const Holds holds(d / "hold");
  const pid_t farm = spawn(sweep, d / "sweep1.log", holds.env({plan.runs[3].file()}));
  auto read_manifest = [&](json& m) {
    if (!fs::exists(out / "sweep.json")) return false;
    try {
      m = manifest(out);
    } catch (const std::exception&) {
      return false;  // never expected (atomic writes), but do not fail the wait on it
    }
    return true;
  };
  // Wait for the hold of the long run and for the other worker to finish the three short
  // runs; both are states that last (the held run cannot end), the bound only guards a hang.
  long victim = 0;
  int done = 0;
  for (int i = 0; i < 36000 && (victim == 0 || done < 3); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    for (const auto& [pid, file] : holds.held())
      if (file == plan.runs[3].file()) victim = pid;
    json m;
    if (!read_manifest(m)) continue;
    done = 0;
    for (const auto& r : m["runs"]) done += r["state"] == "done";
  }
  ASSERT_GT(victim, 0) << "the long run never held at its first commit\n" << slurp(d / "sweep1.log");
  ASSERT_EQ(done, 3) << slurp(d / "sweep1.log");
  ASSERT_EQ(kill(pid_t(victim), SIGKILL), 0);
  EXPECT_EQ(wait_for(farm), 1) << slurp(d / "sweep1.log");  // a run failed
  json m1 = manifest(out);
  EXPECT_EQ(entry(m1, long_run)["state"], "failed");
  EXPECT_EQ(entry(m1, long_run)["attempts"][0]["signal"], SIGKILL);
  EXPECT_EQ(m1["invocations"][0]["runs_done"], 3);
  // A rewrite renames a new file over the old one: the inode tells, whatever the clock.
  std::map<std::string, ino_t> inodes;
  std::map<std::string, std::string> bytes;
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(entry(m1, plan.runs[k].name)["state"], "done");
    inodes[plan.runs[k].name] = inode(out / plan.runs[k].file());
    bytes[plan.runs[k].name] = slurp(out / plan.runs[k].file());
  }
  const h5md::Reader partial((out / plan.runs[3].file()).string());
  ASSERT_TRUE(partial.has_checkpoint());
  EXPECT_EQ(partial.attrs("summary").count("completed"), 0u);

  // Second invocation: only the killed run runs again, from its checkpoint.
  ASSERT_EQ(run(sweep, d / "sweep2.log"), 0) << slurp(d / "sweep2.log");
  const json m2 = manifest(out);
  ASSERT_EQ(m2["invocations"].size(), 2u);
  EXPECT_EQ(m2["invocations"][1]["runs_to_do"], 1);
  EXPECT_EQ(m2["invocations"][1]["runs_already_done"], 3);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(entry(m2, plan.runs[k].name)["attempts"].size(), 1u);
    EXPECT_EQ(inode(out / plan.runs[k].file()), inodes[plan.runs[k].name]) << plan.runs[k].name << " was rewritten";
    EXPECT_EQ(slurp(out / plan.runs[k].file()), bytes[plan.runs[k].name]) << plan.runs[k].name << " was changed";
  }
  const json& e = entry(m2, long_run);
  EXPECT_EQ(e["state"], "done");
  ASSERT_EQ(e["attempts"].size(), 2u);
  EXPECT_TRUE(e["attempts"][1]["resumed"].get<bool>());
  EXPECT_NE(slurp(out / "logs" / (long_run + ".log")).find("resuming"), std::string::npos);
  // The resumed run is the run: the same file as the long run done without a kill.
  run_serially(plan, plan.runs[3], d / "serial_long.h5");
  expect_same_run((out / plan.runs[3].file()).string(), (d / "serial_long.h5").string());
}

// Two long runs on two ranks are held at their first commit (the hold shim) until a third
// rank has done the short runs; then one rank is SIGKILLed. The launcher tears down the
// other ranks by process group (SIGTERM, then SIGKILL after odls_base_sigkill_timeout = 1 s);
// each run, in a process group of its own, gets SIGTERM (parent death or its worker) but not
// that SIGKILL. Once both have handled it they are let go: each writes its checkpoint, and
// the same command resumes both. No step of this races a run's own end.
TEST(Sweep, KilledMpiRankLosesOnlyItsRunAndTheSameCommandResumesIt) {
  const std::string mpirun = FARM_MPIRUN;
  if (mpirun.empty()) GTEST_SKIP() << "built without MPI";
  const fs::path d = fresh("mpi_rank_killed", 0);
  std::ofstream(d / "plan.toml") << "base = \"base.toml\"\n[grid]\n\"protocol.steps\" = [300, 200, 200000, 200010]\n";
  const farm::Plan plan = farm::load_plan((d / "plan.toml").string());
  const std::vector<const farm::PlanRun*> long_runs = {&plan.runs[2], &plan.runs[3]};
  const fs::path out = d / "out";
  setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
  setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  const Holds holds(d / "hold");
  // The shim goes to the ranks (and the runs they start) only, not into mpirun itself.
  Env env = holds.env({long_runs[0]->file(), long_runs[1]->file()});
  std::vector<std::string> launch = {mpirun, "--oversubscribe", "-n", "4"};
  for (const auto& [k, v] : env) launch.insert(launch.end(), {"-x", k + "=" + v});
  env.clear();
  const std::vector<std::string> tail = {kExe, "sweep", (d / "plan.toml").string(), "-o", out.string()};
  const std::vector<std::string> sweep = [&] {
    std::vector<std::string> a = {mpirun, "--oversubscribe", "-n", "4"};
    a.insert(a.end(), tail.begin(), tail.end());
    return a;
  }();
  launch.insert(launch.end(), tail.begin(), tail.end());
  const pid_t job = spawn(launch, d / "mpirun1.log", env);
  std::vector<long> child(2, 0);
  bool short_done = false;
  for (int i = 0; i < 36000 && !(child[0] && child[1] && short_done); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    for (const auto& [pid, file] : holds.held())
      for (std::size_t k = 0; k < 2; ++k)
        if (file == long_runs[k]->file()) child[k] = pid;
    if (!fs::exists(out / "sweep.json")) continue;
    json m;
    try {
      m = manifest(out);
    } catch (const std::exception&) {
      continue;
    }
    short_done = entry(m, plan.runs[0].name)["state"] == "done" && entry(m, plan.runs[1].name)["state"] == "done";
  }
  ASSERT_TRUE(child[0] && child[1] && short_done) << slurp(d / "mpirun1.log");
  // The rank of the first long run is that run's parent.
  const pid_t rank = parent_of(child[0]);
  ASSERT_GT(rank, 1);
  ASSERT_EQ(kill(rank, SIGKILL), 0);
  // Both held runs get SIGTERM (their handler runs while held), then go on to their stop.
  for (long c : child) {
    for (int i = 0; i < 12000 && !holds.signalled(c); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    EXPECT_TRUE(holds.signalled(c)) << "run " << c << " never got SIGTERM";
  }
  holds.release();
  const int launcher = wait_for(job, std::chrono::minutes(2));
  EXPECT_NE(launcher, -1) << "mpirun did not end within 2 min of its rank's kill\n" << slurp(d / "mpirun1.log");
  EXPECT_NE(launcher, 0);  // the launcher ends the job
  for (long c : child) {
    for (int i = 0; i < 12000 && process_state(c) != 0 && process_state(c) != 'Z'; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    ASSERT_TRUE(process_state(c) == 0 || process_state(c) == 'Z') << "an orphaned run did not stop";
  }
  std::map<std::string, ino_t> inodes;
  std::map<std::string, std::string> bytes;
  for (std::size_t k = 0; k < 2; ++k) {
    inodes[plan.runs[k].name] = inode(out / plan.runs[k].file());
    bytes[plan.runs[k].name] = slurp(out / plan.runs[k].file());
  }
  for (const auto* r : long_runs) {
    // The run got SIGTERM through its parent-death signal, not SIGKILL: a checkpoint.
    const h5md::Reader partial((out / r->file()).string());
    ASSERT_TRUE(partial.has_checkpoint()) << r->name;
    EXPECT_EQ(partial.attrs("summary").count("completed"), 0u) << r->name;
    EXPECT_NE(slurp(out / "logs" / (r->name + ".log")).find("checkpoint written"), std::string::npos) << r->name;
  }
  ASSERT_EQ(run(sweep, d / "mpirun2.log"), 0) << slurp(d / "mpirun2.log");
  const json m = manifest(out);
  EXPECT_EQ(m["invocations"][1]["runs_to_do"], 2);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(entry(m, plan.runs[k].name)["attempts"].size(), 1u);
    EXPECT_EQ(inode(out / plan.runs[k].file()), inodes[plan.runs[k].name]) << plan.runs[k].name << " was rewritten";
    EXPECT_EQ(slurp(out / plan.runs[k].file()), bytes[plan.runs[k].name]) << plan.runs[k].name << " was changed";
  }
  for (const auto* r : long_runs) {
    const json& e = entry(m, r->name);
    EXPECT_EQ(e["state"], "done");
    ASSERT_EQ(e["attempts"].size(), 2u);
    if (r == long_runs[0]) {
      EXPECT_TRUE(e["attempts"][0].value("lost", false));
    }
    // The killed rank's attempt lost its coordinator; the other rank may have reported its
    // run as interrupted (exit 3) before the launcher's SIGKILL.
    const json& first = e["attempts"][0];
    EXPECT_TRUE(first.value("lost", false) || first.value("exit_status", -1) == 3) << first.dump();
    EXPECT_TRUE(e["attempts"][1]["resumed"].get<bool>());
    const h5md::Reader done((out / r->file()).string());
    EXPECT_EQ(done.attrs("summary").at("completed"), 1.0);
    EXPECT_EQ(done.frame(-1).step, r->config.protocol.steps);
  }
}

TEST(Sweep, MalformedPlanIsRejectedBeforeAnythingRuns) {
  const fs::path d = fresh("malformed");
  const std::map<std::string, std::string> bad = {
      {"unknown_key", "[grid]\n\"contact.friction\" = [0.0, 1.0]\n"},
      {"empty_range", "[grid]\n\"system.phi\" = {start = 0.84, stop = 0.80, step = 0.01}\n"},
      {"phi_out_of_range", "[grid]\n\"contact.mu\" = [0.0, 1.0]\n\"system.phi\" = [0.80, 0.92]\n"}};
  for (const auto& [name, grid] : bad) {
    std::ofstream(d / (name + ".toml")) << "base = \"base.toml\"\n" << grid;
    const fs::path out = d / ("out_" + name);
    const fs::path log = d / (name + ".log");
    EXPECT_EQ(run({kExe, "sweep", (d / (name + ".toml")).string(), "-o", out.string(), "--local"}, log), 1) << name;
    EXPECT_FALSE(fs::exists(out)) << name << ": something was created";
    EXPECT_NE(slurp(log).find("error"), std::string::npos) << slurp(log);
  }
  EXPECT_NE(slurp(d / "phi_out_of_range.log").find("system.phi = 0.92 is out of range"), std::string::npos);
  EXPECT_NE(slurp(d / "unknown_key.log").find("contact.friction"), std::string::npos);
  EXPECT_NE(slurp(d / "empty_range.log").find("empty range"), std::string::npos);
}
