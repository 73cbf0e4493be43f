// Full disks and unwritable paths (issue: reliability): a run whose output cannot be written
// (file size limit as with `ulimit -f`, a small full tmpfs, a read-only directory) stops with
// a clear message naming the file, exit status 1, and leaves the previous commit (with its
// checkpoint) byte for byte intact; once space is back the run resumes and ends exactly like
// an uninterrupted run.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <thread>

#include "child_process.hpp"
#include "committed_prefix.hpp"
#include "file_compare.hpp"
#include "h5md.hpp"
#include "hold.hpp"

using namespace granular::reliability;
namespace fs = std::filesystem;

namespace {

const char* kConfig = R"([system]
N = 128
phi = 0.84
seed = 3
[protocol]
kind = "sllod"
shear_rate = 2e-3
steps = 1500
warmup_strain = 0.0
[output]
series_interval = 20
snapshot_interval = 300
checkpoint_interval = 100
)";

std::string bytes_of(const fs::path& p) { return read_text(p.string()); }

class FullDisk : public ::testing::Test {
 protected:
  fs::path dir;
  std::string config, reference;
  void SetUp() override {
    dir = fs::path(RELIABILITY_WORK_DIR) / ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir);
    fs::create_directories(dir);
    fs::permissions(dir, fs::perms::all);
    config = (dir / "run.toml").string();
    std::ofstream(config) << kConfig;
    fs::permissions(config, fs::perms::owner_all | fs::perms::group_read | fs::perms::others_read);
    reference = (dir / "reference.h5").string();
    ASSERT_EQ(run_child(args(reference)).status, 0);
  }
  std::vector<std::string> args(const std::string& out) const {
    return {GRANULAR_EXE, "run", config, "-o", out, "--threads", "1", "--quiet"};
  }
  // A run stopped by SIGTERM at its second commit (step 100 of 1500; held there by the hold
  // shim until its handler ran): a resumable file with a checkpoint, on any machine.
  void make_resumable(const std::string& out) {
    const Hold hold(dir / "hold");
    ChildOptions o;
    o.log = (dir / "stop.log").string();
    hold.arm(o, 2);
    ChildResult r;
    bool handled = false;
    {
      Child c(args(out), o);
      ASSERT_TRUE(hold.wait_held(c)) << "the run ended before its second commit\n" << read_text(o.log);
      c.signal(SIGTERM);
      handled = hold.wait_signalled(hold.held().front());
      hold.release();
      r = c.wait_for(std::chrono::seconds(60));
    }
    ASSERT_TRUE(handled) << "the held run never handled SIGTERM";
    ASSERT_TRUE(r.exited && r.status == 3) << r.describe() << "\n" << read_text(o.log);
    granular::h5md::Reader rd(out);
    ASSERT_TRUE(rd.has_checkpoint());
    ASSERT_EQ(rd.attrs("summary").count("completed"), 0u);
  }
  // Runs the resume under `o`, expects a clear failure and the file untouched (or, where
  // commits may still succeed before the limit is hit, `may_advance`: a committed prefix of
  // the uninterrupted run, no older than before).
  void expect_clean_failure(const std::string& out, ChildOptions o, const std::vector<std::string>& reasons,
                            bool may_advance = false) {
    const std::string before = bytes_of(out);
    const std::int64_t step_before = granular::reliability::expect_committed_prefix(out, reference).step;
    o.log = (dir / "failure.log").string();
    fs::remove(o.log);
    const ChildResult r = run_child(args(out), o);
    const std::string log = read_text(o.log);
    EXPECT_TRUE(r.exited) << r.describe() << "\n" << log;
    EXPECT_EQ(r.status, 1) << log;
    EXPECT_NE(log.find("granular: error:"), std::string::npos) << log;
    EXPECT_NE(log.find(out), std::string::npos) << "the message must name the file: " << log;
    bool reason = false;
    for (const auto& s : reasons) reason = reason || log.find(s) != std::string::npos;
    EXPECT_TRUE(reason) << "the message must say why: " << log;
    if (may_advance)
      EXPECT_GE(granular::reliability::expect_committed_prefix(out, reference).step, step_before);
    else
      EXPECT_EQ(bytes_of(out), before) << "the previous commit must stay intact";
    EXPECT_FALSE(fs::exists(out + ".tmp")) << "a failed commit must not leave its temporary file";
    granular::h5md::Reader rd(out);  // still opens, checkpoint and all
    EXPECT_TRUE(rd.has_checkpoint());
  }
  void expect_resumes_exactly(const std::string& out) {
    const ChildResult r = run_child(args(out));
    ASSERT_EQ(r.status, 0) << r.describe();
    const auto diffs = compare_files(reference, out, call_attributes());
    EXPECT_TRUE(diffs.empty()) << diffs.size() << " differences, first: " << (diffs.empty() ? "" : diffs.front());
  }
};

}  // namespace

// `ulimit -f` below the file's size: the copy of the atomic commit fails (EFBIG).
TEST_F(FullDisk, FileSizeLimitBelowFileSizeStopsCleanly) {
  const std::string out = (dir / "run.h5").string();
  make_resumable(out);
  ChildOptions o;
  o.file_size_limit = static_cast<long long>(fs::file_size(out) / 2);
  expect_clean_failure(out, o, {"File too large", "disk full"});
  expect_resumes_exactly(out);
}

// A limit just above the file's size: the first commit after the resume (a whole copy plus
// one checkpoint rewritten in place) may still fit, later appended frames do not; what is
// left is a committed prefix of the uninterrupted run (docs/FORMAT.md, "Commits").
TEST_F(FullDisk, FileSizeLimitHitWhileAppendingStopsCleanly) {
  const std::string out = (dir / "run.h5").string();
  make_resumable(out);
  ChildOptions o;
  o.file_size_limit = static_cast<long long>(fs::file_size(out) + 2048);
  expect_clean_failure(out, o, {"File too large", "disk full"}, true);
  expect_resumes_exactly(out);
}

// A fresh run that cannot write its first commit: nothing is left on disk.
TEST_F(FullDisk, FileSizeLimitOnFirstCommitLeavesNothing) {
  const std::string out = (dir / "fresh.h5").string();
  ChildOptions o;
  o.file_size_limit = 4096;
  o.log = (dir / "fresh.log").string();
  const ChildResult r = run_child(args(out), o);
  const std::string log = read_text(o.log);
  EXPECT_TRUE(r.exited && r.status == 1) << r.describe() << "\n" << log;
  EXPECT_NE(log.find(out), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out + ".tmp"));
}

// A small tmpfs filled up to half the file's size: ENOSPC during the commit.
TEST_F(FullDisk, SmallFullTmpfsStopsCleanly) {
  const fs::path mnt = dir / "tmpfs";
  fs::create_directories(mnt);
  if (::mount("tmpfs", mnt.c_str(), "tmpfs", 0, "size=4m") != 0)
    GTEST_SKIP() << "cannot mount a tmpfs here (needs CAP_SYS_ADMIN); the ulimit -f tests cover ENOSPC's path";
  struct Unmount {
    fs::path p;
    ~Unmount() { ::umount2(p.c_str(), MNT_DETACH); }
  } unmount{mnt};
  const std::string out = (mnt / "run.h5").string();
  make_resumable(out);
  struct statvfs st {};
  ASSERT_EQ(::statvfs(mnt.c_str(), &st), 0);
  const auto free_bytes = static_cast<long long>(st.f_bavail) * static_cast<long long>(st.f_frsize);
  const auto size = static_cast<long long>(fs::file_size(out));
  {
    std::ofstream filler(mnt / "filler", std::ios::binary);
    const std::string block(4096, 'x');
    for (long long w = 0; w + 4096 <= free_bytes - size / 2; w += 4096) filler << block;
  }
  expect_clean_failure(out, {}, {"No space left", "disk full"});
  fs::remove(mnt / "filler");
  expect_resumes_exactly(out);
}

// A directory the run may not write to: the commit cannot create its temporary file.
TEST_F(FullDisk, ReadOnlyDirectoryStopsCleanly) {
  const fs::path ro = dir / "readonly";
  fs::create_directories(ro);
  const std::string out = (ro / "run.h5").string();
  make_resumable(out);
  ChildOptions o;
  if (::geteuid() == 0) {
    o.run_as_uid = 65534;  // root writes anywhere: run as nobody in a directory owned by root
    // nobody must be able to reach the binary: a clone under a 0700 folder (mktemp -d) is not.
    for (fs::path p = fs::path(GRANULAR_EXE).parent_path(); !p.empty() && p != p.root_path(); p = p.parent_path())
      if ((fs::status(p).permissions() & fs::perms::others_exec) == fs::perms::none)
        GTEST_SKIP() << p << " is not searchable by others: cannot run the binary as nobody";
  }
  fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read | fs::perms::group_exec |
                          fs::perms::others_read | fs::perms::others_exec);
  fs::permissions(out, fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
  expect_clean_failure(out, o, {"Permission denied", "not writable", "cannot create"});
  fs::permissions(ro, fs::perms::owner_all);
  fs::permissions(out, fs::perms::owner_read | fs::perms::owner_write);
  expect_resumes_exactly(out);
}
