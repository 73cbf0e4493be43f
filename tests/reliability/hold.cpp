#include "hold.hpp"

#include <sys/wait.h>

#include <cerrno>
#include <fstream>
#include <stdexcept>
#include <thread>

namespace granular::reliability {
namespace fs = std::filesystem;

Hold::Hold(fs::path dir) : dir_(std::move(dir)) {
  fs::remove_all(dir_);
  fs::create_directories(dir_);
}

void Hold::arm(ChildOptions& o, long at, const std::string& event, bool each, const std::string& match) const {
  // An ASan build of the binary must accept a preloaded library ahead of its runtime.
  const char* asan = std::getenv("ASAN_OPTIONS");
  o.env["ASAN_OPTIONS"] = std::string(asan ? asan : "") + (asan && *asan ? ":" : "") + "verify_asan_link_order=0";
  o.env["LD_PRELOAD"] = GRANULAR_HOLD_SHIM;
  o.env["GRANULAR_HOLD_DIR"] = dir_.string();
  o.env["GRANULAR_HOLD_AT"] = std::to_string(at);
  o.env["GRANULAR_HOLD_EVENT"] = event;
  o.env["GRANULAR_HOLD_EACH"] = each ? "1" : "0";
  o.env["GRANULAR_HOLD_MATCH"] = match;
}

long Hold::count(const std::string& event) const {
  std::ifstream in(dir_ / ("count." + event), std::ios::binary);
  long n = 0;
  in.read(reinterpret_cast<char*>(&n), sizeof n);
  return in ? n : 0;
}

std::vector<pid_t> Hold::held() const {
  std::vector<pid_t> pids;
  for (const auto& e : fs::directory_iterator(dir_)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("held.", 0) == 0) pids.push_back(pid_t(std::stol(name.substr(5))));
  }
  return pids;
}

bool Hold::signalled(pid_t pid) const { return fs::exists(dir_ / ("signalled." + std::to_string(pid))); }

void Hold::release() const { std::ofstream(dir_ / "release") << "go\n"; }

bool Hold::wait_held(Child& child, std::size_t processes, std::chrono::milliseconds timeout) const {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (held().size() >= processes) return true;
    if (child.poll()) return held().size() >= processes;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  throw std::runtime_error("no process held and the child still runs after the timeout: " + dir_.string());
}

bool Hold::wait_signalled(pid_t pid, std::chrono::milliseconds timeout) const {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (signalled(pid)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return false;
}

bool wait_all_children(std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    int ws = 0;
    const pid_t r = ::waitpid(-1, &ws, WNOHANG);
    if (r < 0 && errno == ECHILD) return true;
    if (r == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return false;
}

}  // namespace granular::reliability
