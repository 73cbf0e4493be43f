// A barrier for the threads of one parallel region (sense-reversing, one atomic counter):
// on this project's 2-core VM it costs about 0.35 us where `#pragma omp barrier` of libgomp
// costs 1.5 us, and a threaded SLLOD step has one (Simulation::sllod_steps). A waiting thread
// spins briefly, then yields its core, so a team larger than the machine still progresses.
// The counter's release-acquire pairs order every write before wait() before every read after.
#pragma once
#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

namespace granular {

// Spins on `done()` briefly, then yields the core between tries (a team larger than the
// machine must let the thread it waits for run).
template <class Done>
void spin_until(Done&& done) {
  constexpr int kSpins = 1 << 14;
  for (int spin = 0; !done(); ++spin) {
    if (spin >= kSpins) std::this_thread::yield();
  }
}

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
    spin_until([&] { return released_.load(std::memory_order_acquire) == sense; });
  }

 private:
  alignas(64) std::atomic<int> arrived_{0};
  alignas(64) std::atomic<bool> released_{false};
  int threads_;
};

// One counter per thread, for waits on particular threads instead of all: thread t publishes
// how many steps' force loops it has finished; another waits until that count is reached. The
// release-acquire pair orders the publisher's writes before the waiter's reads.
class TeamFlags {
 public:
  explicit TeamFlags(int threads) : flags_(static_cast<std::size_t>(threads)) {}
  void publish(int t, std::int64_t value) { flags_[static_cast<std::size_t>(t)].v.store(value, std::memory_order_release); }
  void wait_for(int t, std::int64_t value) const {
    const auto& f = flags_[static_cast<std::size_t>(t)].v;
    spin_until([&] { return f.load(std::memory_order_acquire) >= value; });
  }

 private:
  struct alignas(64) Flag {
    std::atomic<std::int64_t> v{0};
  };
  std::vector<Flag> flags_;
};

}  // namespace granular
