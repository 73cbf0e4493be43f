// LD_PRELOAD shim of the reliability tests (docs/RELIABILITY.md): holds a `granular` process
// at the n-th commit of an output file - the rename of PATH.tmp over PATH, or its exchange
// with PATH by renameat2(RENAME_EXCHANGE), in Writer::commit (sim/io/h5md.cpp) - until the
// test releases it. A kill or a stop signal then lands at a
// moment the test chose (replayable from a seed), never at one the simulator's speed chose.
// Inert unless GRANULAR_HOLD_DIR is set; it only counts when GRANULAR_HOLD_AT is 0 or unset.
//   GRANULAR_HOLD_DIR    folder of the counters and markers (the test's)
//   GRANULAR_HOLD_EVENT  "commit" (after the rename, default) or "precommit" (before it:
//                        PATH.tmp complete, PATH still the previous commit)
//   GRANULAR_HOLD_AT     hold at this commit (1 = the first), counted over all processes
//                        (a sweep's runs share DIR/count.EVENT) unless GRANULAR_HOLD_EACH=1,
//                        then every process holds at its own n-th commit
//   GRANULAR_HOLD_MATCH  a commit counts only if PATH ends with one of these suffixes,
//                        separated by ':' (default ".h5")
// A held process writes DIR/held.PID ("N PATH") and waits for DIR/release; a signal handled
// meanwhile (the run's stop handler) is noted as DIR/signalled.PID.
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <signal.h>
#include <string.h>
#include <sys/select.h>
#include <sys/mman.h>
#include <unistd.h>

static long own_count;

// DIR/NAME.PID holding "N PATH": which commit of which file.
static void touch(const char* dir, const char* name, long n, const char* committed) {
  char path[4096];
  snprintf(path, sizeof path, "%s/%s.%d", dir, name, (int)getpid());
  const int fd = open(path, O_CREAT | O_WRONLY | O_TRUNC, 0644);
  if (fd < 0) return;
  dprintf(fd, "%ld %s\n", n, committed);
  close(fd);
}

// The shared counter DIR/count.EVENT: 8 bytes, mapped by every process that commits.
static long next_shared(const char* dir, const char* event) {
  static long* counter;
  if (!counter) {
    char path[4096];
    snprintf(path, sizeof path, "%s/count.%s", dir, event);
    const int fd = open(path, O_CREAT | O_RDWR, 0644);
    if (fd < 0 || ftruncate(fd, sizeof(long)) != 0) abort();
    void* p = mmap(NULL, sizeof(long), PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
    close(fd);
    if (p == MAP_FAILED) abort();
    counter = (long*)p;
  }
  return __atomic_add_fetch(counter, 1, __ATOMIC_SEQ_CST);
}

// Signals are blocked from before the marker is written and taken only inside pselect, so a
// signal sent as soon as the marker exists is still seen as a pselect interrupted by it.
static void hold(const char* dir, long n, const char* committed) {
  sigset_t all, old;
  sigfillset(&all);
  sigprocmask(SIG_BLOCK, &all, &old);
  touch(dir, "held", n, committed);
  char release[4096];
  snprintf(release, sizeof release, "%s/release", dir);
  int signalled = 0;
  while (access(release, F_OK) != 0) {
    const struct timespec ms = {0, 1000000};
    if (pselect(0, NULL, NULL, NULL, &ms, &old) != 0 && errno == EINTR && !signalled) {
      signalled = 1;
      touch(dir, "signalled", n, committed);
    }
  }
  sigprocmask(SIG_SETMASK, &old, NULL);
}

// Only PATH itself (not PATH.tmp, nor a manifest or a log) counts: a suffix of the list.
static int ends_with_one_of(const char* path, const char* suffixes) {
  const size_t len = strlen(path);
  for (const char* s = suffixes; *s;) {
    const char* end = strchr(s, ':');
    const size_t n = end ? (size_t)(end - s) : strlen(s);
    if (n > 0 && n <= len && strncmp(path + len - n, s, n) == 0) return 1;
    if (!end) break;
    s = end + 1;
  }
  return 0;
}

static void on_commit(const char* path, const char* event) {
  const char* dir = getenv("GRANULAR_HOLD_DIR");
  if (!dir || !*dir) return;
  const char* want = getenv("GRANULAR_HOLD_EVENT");
  if (strcmp(want && *want ? want : "commit", event) != 0) return;
  const char* match = getenv("GRANULAR_HOLD_MATCH");
  if (!ends_with_one_of(path, match && *match ? match : ".h5")) return;
  const char* each = getenv("GRANULAR_HOLD_EACH");
  const long n = each && strcmp(each, "1") == 0 ? ++own_count : next_shared(dir, event);
  const char* at = getenv("GRANULAR_HOLD_AT");
  if (at && atol(at) == n) hold(dir, n, path);
}

int rename(const char* from, const char* to) {
  static int (*real)(const char*, const char*);
  if (!real) real = (int (*)(const char*, const char*))dlsym(RTLD_NEXT, "rename");
  on_commit(to, "precommit");
  const int rc = real(from, to);
  const int saved = errno;
  if (rc == 0) on_commit(to, "commit");
  errno = saved;
  return rc;
}

// The commits after a file's first exchange the spare with PATH (docs/FORMAT.md, "Commits").
int renameat2(int from_dir, const char* from, int to_dir, const char* to, unsigned int flags) {
  static int (*real)(int, const char*, int, const char*, unsigned int);
  if (!real) real = (int (*)(int, const char*, int, const char*, unsigned int))dlsym(RTLD_NEXT, "renameat2");
  on_commit(to, "precommit");
  const int rc = real(from_dir, from, to_dir, to, flags);
  const int saved = errno;
  if (rc == 0) on_commit(to, "commit");
  errno = saved;
  return rc;
}
