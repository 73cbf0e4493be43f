// A barrier for the threads of one parallel region (sense-reversing, one atomic counter):
// on this project's 2-core VM it costs about 0.35 us where `#pragma omp barrier` of libgomp
// costs 1.5 us, and a threaded SLLOD step has two (Simulation::sllod_steps). A waiting thread
// spins briefly, then yields its core, so a team larger than the machine still progresses.
// The counter's release-acquire pairs order every write before wait() before every read after.
#pragma once
#include <atomic>
#include <thread>

namespace granular {

class TeamBarrier {
 public:
  explicit TeamBarrier(int threads) : threads_(threads) {}
  // `sense` is the calling thread's own, false before its first wait.
  void wait(bool& sense) {
    sense = !sense;
    if (arrived_.fetch_add(1, std::memory_order_acq_rel) == threads_ - 1) {
      arrived_.store(0, std::memory_order_relaxed);
      released_.store(sense, std::memory_order_release);
      return;
    }
    for (int spin = 0; released_.load(std::memory_order_acquire) != sense; ++spin) {
      if (spin >= kSpins) std::this_thread::yield();
    }
  }

 private:
  static constexpr int kSpins = 1 << 14;
  alignas(64) std::atomic<int> arrived_{0};
  alignas(64) std::atomic<bool> released_{false};
  int threads_;
};

}  // namespace granular
