// `granular run` with a snapshot every 10 steps (held in memory between commits every 50),
// SIGKILLed after the k-th commit it is seen
// to make (inotify: the file's name moved into place), killed again after resuming, then
// resumed to the end: each killed file opens in the toolkit, h5dump and h5py with every
// frame and row of a prefix of the uninterrupted run, and the end equals that run bit for
// bit (h5diff, less the run's speed and provenance). And a file written before the spare
// design (tests/io/data, by main ef52e50) resumes and reads.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/inotify.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "h5md.hpp"

using namespace granular;
namespace fs = std::filesystem;

namespace {

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

const char* kConfig = R"([system]
N = 128
phi = 0.84
seed = 5
[contact]
mu = 0.5
[protocol]
kind = "sllod"
shear_rate = 2e-3
steps = 3000
warmup_strain = 0.0
[output]
series_interval = 10
snapshot_interval = 10
checkpoint_interval = 50
)";

// Both halves of a move are watched: inotify merges two identical events in a row, and
// "moved to run.h5" twice in a row (the moves from between them unwatched) would count once.
constexpr std::uint32_t kMoves = IN_MOVED_TO | IN_MOVED_FROM;

pid_t start(const std::vector<std::string>& args) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

int wait_status(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

// Starts the command and SIGKILLs it once `commits` commits have moved `name` into place in
// `dir`; returns false if the command ended first.
bool run_and_kill_after(const std::vector<std::string>& args, const fs::path& dir, const std::string& name,
                        int commits) {
  const int fd = ::inotify_init1(IN_CLOEXEC);
  if (fd < 0 || ::inotify_add_watch(fd, dir.c_str(), kMoves) < 0) return false;
  const pid_t pid = start(args);
  int seen = 0;
  alignas(inotify_event) char buf[4096];
  while (seen < commits) {
    const ssize_t len = ::read(fd, buf, sizeof buf);
    if (len <= 0) break;
    for (ssize_t off = 0; off < len;) {
      const auto* e = reinterpret_cast<const inotify_event*>(buf + off);
      if ((e->mask & IN_MOVED_TO) && e->len > 0 && name == e->name) ++seen;
      off += ssize_t(sizeof(inotify_event) + e->len);
    }
  }
  ::kill(pid, SIGKILL);
  const int status = wait_status(pid);
  ::close(fd);
  return WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
}

// Runs the command to its end and counts the commits that moved `name` into place in `dir`.
int commits_of_run(const std::vector<std::string>& args, const fs::path& dir, const std::string& name) {
  const int fd = ::inotify_init1(IN_CLOEXEC | IN_NONBLOCK);
  if (fd < 0 || ::inotify_add_watch(fd, dir.c_str(), kMoves) < 0) return -1;
  const int status = wait_status(start(args));
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return -1;
  int seen = 0;
  alignas(inotify_event) char buf[4096];
  for (ssize_t len; (len = ::read(fd, buf, sizeof buf)) > 0;)
    for (ssize_t off = 0; off < len;) {
      const auto* e = reinterpret_cast<const inotify_event*>(buf + off);
      if ((e->mask & IN_MOVED_TO) && e->len > 0 && name == e->name) ++seen;
      off += ssize_t(sizeof(inotify_event) + e->len);
    }
  ::close(fd);
  return seen;
}

int shell(const std::string& cmd) { return std::system(cmd.c_str()); }

// Every frame and series row of `partial` equals the reference's at the same index.
void expect_prefix(const std::string& partial, const std::string& reference) {
  h5md::Reader p(partial), r(reference);
  ASSERT_LE(p.frame_count(), r.frame_count());
  ASSERT_GT(p.frame_count(), 0u);
  for (std::size_t k = 0; k < p.frame_count(); ++k) {
    EXPECT_EQ(p.frame(long(k)).position, r.frame(long(k)).position) << partial << " frame " << k;
    EXPECT_EQ(p.frame(long(k)).velocity, r.frame(long(k)).velocity) << partial << " frame " << k;
  }
  for (const auto& name : r.series_names()) {
    const auto ps = p.series(name), rs = r.series(name);
    ASSERT_LE(ps.value.size(), rs.value.size());
    for (std::size_t k = 0; k < ps.value.size(); ++k) EXPECT_EQ(ps.value[k], rs.value[k]) << name << " row " << k;
  }
  // The checkpoint is at the last frame's step (a snapshot commits with every checkpoint here).
  EXPECT_EQ(p.checkpoint().scalar.at("step"), double(p.frame(-1).step));
}

void expect_opens_elsewhere(const std::string& path) {
  EXPECT_EQ(shell("h5dump '" + path + "' > /dev/null 2>&1"), 0) << "h5dump cannot read " << path;
  EXPECT_EQ(shell("/usr/bin/python3 -c \"import h5py, sys; f = h5py.File(sys.argv[1], 'r'); "
                  "[f[p][...] for p in ('particles/all/position/value', 'observables/strain/value')]\" '" +
                  path + "'"),
            0)
      << "h5py cannot read " << path;
}

}  // namespace

TEST(CommitKill, SnapshotsOnKilledAfterObservedCommitsResumesBitForBit) {
  const fs::path dir = fs::path(::testing::TempDir()) / "commit_kill";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string config = (dir / "run.toml").string();
  std::ofstream(config) << kConfig;
  const std::string reference = (dir / "reference.h5").string(), out = (dir / "run.h5").string();
  auto args = [&](const std::string& o) {
    return std::vector<std::string>{GRANULAR_EXE, "run", config, "-o", o, "--threads", "1", "--quiet"};
  };
  const int ref = wait_status(start(args(reference)));
  ASSERT_TRUE(WIFEXITED(ref) && WEXITSTATUS(ref) == 0);
  // 61 commits in all: killed after the 3rd, then after 7 more of the resumed run.
  for (int commits : {3, 7}) {
    ASSERT_TRUE(run_and_kill_after(args(out), dir, "run.h5", commits)) << "the run ended before " << commits << " commits";
    expect_prefix(out, reference);
    expect_opens_elsewhere(out);
  }
  const int end = wait_status(start(args(out)));
  ASSERT_TRUE(WIFEXITED(end) && WEXITSTATUS(end) == 0);
  EXPECT_FALSE(fs::exists(out + ".tmp")) << "a finished run left its spare behind";
  EXPECT_EQ(shell("h5diff --exclude-path /summary --exclude-path /parameters/provenance '" + reference + "' '" + out +
                  "'"),
            0)
      << "the resumed run differs from the uninterrupted one";
}

// An old-format file (every commit a whole copy, written before the spare design and before
// the passive tangential spring and force-balance QS changed the model's defaults): it reads
// with this reader, and `granular run` refuses to resume it, naming the file, the keys whose
// resolved values differ and what to do (issue 27: resume or refuse clearly). Resuming it
// would continue a run of the old model with the new one.
TEST(CommitKill, FileWrittenBeforeTheSpareDesignReadsAndIsRefusedClearly) {
  const fs::path dir = fs::path(::testing::TempDir()) / "old_format";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path data = fs::path(IO_TEST_DATA);
  fs::copy_file(data / "old_format_run.toml", dir / "old.toml");
  fs::copy_file(data / "old_format_run.h5", dir / "old.h5");
  const std::string out = (dir / "old.h5").string(), log = (dir / "run.log").string();
  {
    h5md::Reader before(out);
    ASSERT_EQ(before.frame_count(), 32u) << "the fixture is not the one described in its commit";
    EXPECT_EQ(before.frame(-1).step, 6200);
    EXPECT_EQ(before.series("strain").value.size(), 125u);
    EXPECT_TRUE(before.has_checkpoint());
  }
  const std::string before_bytes = read_bytes(out);
  const std::string cmd = std::string(GRANULAR_EXE) + " run " + (dir / "old.toml").string() + " -o " + out +
                          " --quiet > " + log + " 2>&1";
  const int rc = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 1) << read_bytes(log);
  const std::string msg = read_bytes(log);
  EXPECT_NE(msg.find(out), std::string::npos) << msg;
  EXPECT_NE(msg.find("--overwrite"), std::string::npos) << msg;
  EXPECT_NE(msg.find("protocol.relax"), std::string::npos) << "the changed default must be named: " << msg;
  EXPECT_EQ(read_bytes(out), before_bytes) << "a refused resume must leave the file alone";
  expect_opens_elsewhere(out);
}

// Snapshots held for the next commit are bounded: with no checkpoint due (the default
// interval, 200000 steps, beyond the run), 501 frames of 41000 bytes at N = 1024 (20.5 MB)
// commit once when they reach RunDriver::kCommitBytes (16 MiB, at frame 410), besides the
// first commit and the last.
TEST(CommitKill, SnapshotsHeldInMemoryCommitAtTheByteBound) {
  const fs::path dir = fs::path(::testing::TempDir()) / "byte_bound";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string config = (dir / "run.toml").string(), out = (dir / "run.h5").string();
  std::ofstream(config) << "[system]\nN = 1024\nphi = 0.84\nseed = 2\n[protocol]\nkind = \"sllod\"\n"
                           "shear_rate = 2e-3\nsteps = 500\nwarmup_strain = 0.0\n[output]\nsnapshot_interval = 1\n";
  const int commits = commits_of_run({GRANULAR_EXE, "run", config, "-o", out, "--threads", "1", "--quiet"}, dir, "run.h5");
  EXPECT_EQ(commits, 3) << "first commit, one at 16 MiB of frames, the last";
  h5md::Reader r(out);
  EXPECT_EQ(r.frame_count(), 501u);
}
