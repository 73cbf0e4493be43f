// The MPI task farm. Rank 0 is the coordinator: it keeps the ledger (the only writer of
// sweep.json) and answers each idle worker with the longest run left. Every other rank runs
// one run at a time as a child process: the rank stays alive when its run crashes or is
// killed and reports the outcome; when the rank itself is killed the launcher ends the job,
// the child gets SIGTERM (it checkpoints), and the same command resumes the rest.
#include "farm/farm.hpp"

#ifdef GRANULAR_HAVE_MPI
#include <mpi.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fmt/format.h>
#include <memory>
#include <thread>

#include "farm/ledger.hpp"
#include "sim/protocol/run_driver.hpp"

namespace granular::farm {
namespace {

enum Tag : int { kReady = 1, kAssign = 2, kStop = 3, kStarted = 4, kResult = 5 };

// What a worker tells the coordinator (both ends run the same binary: plain bytes).
struct Report {
  int run = -1;
  int pid = 0;
  int exit_status = 0;
  int signal = 0;
  int resumed = 0;
  int leaving = 0;  // the worker stops after this report (it was signalled)
  char host[MPI_MAX_PROCESSOR_NAME] = {};
};

void send(const Report& r, int tag) { MPI_Send(&r, sizeof r, MPI_BYTE, 0, tag, MPI_COMM_WORLD); }

int coordinate(const Plan& plan, const FarmOptions& o, int size) {
  std::unique_ptr<Ledger> ledger;
  int ok = 1;
  try {
    ledger = std::make_unique<Ledger>(plan, o.dir, "mpi", size - 1, o.threads, o.command_line);
  } catch (const std::exception& e) {
    fmt::print(stderr, "granular: error: {}\n", e.what());
    ok = 0;
  }
  MPI_Bcast(&ok, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (!ok) return 1;
  const auto& todo = ledger->todo();
  std::size_t next = 0;
  int active = size - 1;
  while (active > 0) {
    int flag = 0;
    MPI_Status st;
    // Polling instead of a blocking receive lets a SIGINT/SIGTERM stop the hand-out.
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
    if (!flag) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      continue;
    }
    Report r;
    MPI_Recv(&r, sizeof r, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (st.MPI_TAG == kStarted) {
      ledger->started(std::size_t(r.run), st.MPI_SOURCE, r.host, r.pid, r.resumed != 0);
      continue;
    }
    if (st.MPI_TAG == kResult) {
      ledger->finished(std::size_t(r.run), Outcome{r.exit_status, r.signal});
      if (r.leaving) {
        --active;
        continue;
      }
    }
    // kReady, or a result (the worker is idle again).
    if (!stop_requested() && next < todo.size()) {
      const int run = int(todo[next++]);
      MPI_Send(&run, 1, MPI_INT, st.MPI_SOURCE, kAssign, MPI_COMM_WORLD);
    } else {
      const int none = -1;
      MPI_Send(&none, 1, MPI_INT, st.MPI_SOURCE, kStop, MPI_COMM_WORLD);
      --active;
    }
  }
  return ledger->close();
}

int work(const Plan& plan, const FarmOptions& o) {
  int ok = 0;
  MPI_Bcast(&ok, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (!ok) return 1;
  const std::string exe = o.executable.empty() ? self_executable() : o.executable;
  Report me;
  int len = 0;
  MPI_Get_processor_name(me.host, &len);
  send(me, kReady);
  for (;;) {
    int run = -1;
    MPI_Status st;
    MPI_Recv(&run, 1, MPI_INT, 0, MPI_ANY_TAG, MPI_COMM_WORLD, &st);
    if (st.MPI_TAG == kStop) break;
    const PlanRun& pr = plan.runs.at(std::size_t(run));
    const auto out = (std::filesystem::path(o.dir) / pr.file()).string();
    const auto log = (std::filesystem::path(o.dir) / "logs" / (pr.name + ".log")).string();
    Report r = me;
    r.run = run;
    r.resumed = std::filesystem::exists(out) ? 1 : 0;
    ChildRun child(exe, run_arguments(plan, pr, out, o.threads), log, o.threads);
    r.pid = int(child.pid());
    send(r, kStarted);
    bool stop_sent = false;
    std::optional<Outcome> outcome;
    while (!(outcome = child.poll())) {
      if (stop_requested() && !stop_sent) {
        child.request_stop();
        stop_sent = true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    r.exit_status = outcome->exit_status;
    r.signal = outcome->signal;
    r.leaving = stop_requested() ? 1 : 0;
    send(r, kResult);
    if (r.leaving) break;
  }
  return 0;
}

}  // namespace

int run_mpi_farm(const Plan& plan, const FarmOptions& o) {
  MPI_Init(nullptr, nullptr);
  install_stop_handlers();
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  int status = 0;
  try {
    if (size == 1) {
      status = run_local_pool(plan, o);  // one rank: nobody to farm out to
    } else {
      if (rank == 0)
        fmt::print("granular sweep: {} runs over {} MPI worker ranks ({} threads per run)\n", plan.runs.size(),
                   size - 1, o.threads);
      status = rank == 0 ? coordinate(plan, o, size) : work(plan, o);
    }
  } catch (const std::exception& e) {
    fmt::print(stderr, "granular: error on rank {}: {}\n", rank, e.what());
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  MPI_Finalize();
  return status;
}

}  // namespace granular::farm

#else

#include <stdexcept>

namespace granular::farm {
int run_mpi_farm(const Plan&, const FarmOptions&) {
  throw std::runtime_error("this granular was built without MPI");
}
}  // namespace granular::farm

#endif
