#include "farm/manifest.hpp"

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <stdexcept>

namespace granular::farm {
using nlohmann::json;

std::string to_string(RunState s) {
  switch (s) {
    case RunState::pending: return "pending";
    case RunState::running: return "running";
    case RunState::done: return "done";
    case RunState::failed: return "failed";
    case RunState::interrupted: return "interrupted";
  }
  return "pending";
}

RunState run_state_from(const std::string& s) {
  for (auto r : {RunState::pending, RunState::running, RunState::done, RunState::failed, RunState::interrupted})
    if (to_string(r) == s) return r;
  throw std::runtime_error("sweep.json: unknown run state \"" + s + "\"");
}

double now_epoch() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string utc_text(double t) {
  const auto secs = static_cast<std::time_t>(t);
  std::tm tm{};
  gmtime_r(&secs, &tm);
  const int ms = static_cast<int>((t - double(secs)) * 1000.0);
  return fmt::format("{:04d}-{:02d}-{:02d}T{:02d}:{:02d}:{:02d}.{:03d}Z", tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday,
                     tm.tm_hour, tm.tm_min, tm.tm_sec, ms);
}

json to_json(const Attempt& a) {
  json j = {{"host", a.host}, {"rank", a.rank}, {"pid", a.pid}, {"start", utc_text(a.start)},
            {"start_epoch", a.start}, {"resumed", a.resumed}};
  if (a.end > 0) {
    j["end"] = utc_text(a.end);
    j["end_epoch"] = a.end;
    j["wall_seconds"] = a.end - a.start;
    j["exit_status"] = a.exit_status;
    if (a.signal) j["signal"] = a.signal;
  }
  return j;
}

Attempt attempt_from(const json& j) {
  Attempt a;
  a.host = j.value("host", "");
  a.rank = j.value("rank", 0);
  a.pid = j.value("pid", 0L);
  a.start = j.value("start_epoch", 0.0);
  a.end = j.value("end_epoch", 0.0);
  a.exit_status = j.value("exit_status", -1);
  a.signal = j.value("signal", 0);
  a.resumed = j.value("resumed", false);
  return a;
}

std::string manifest_path(const std::string& dir) { return (std::filesystem::path(dir) / "sweep.json").string(); }

json read_manifest(const std::string& dir) {
  const std::string path = manifest_path(dir);
  if (!std::filesystem::exists(path)) return nullptr;
  std::ifstream in(path);
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw std::runtime_error(path + ": not a valid manifest: " + e.what());
  }
}

void write_manifest(const std::string& dir, const json& m) {
  const std::string path = manifest_path(dir), tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << m.dump(1) << "\n";
    out.flush();
    if (!out) throw std::runtime_error(tmp + ": cannot write the manifest");
  }
  std::filesystem::rename(tmp, path);  // atomic on POSIX: readers see the old or the new one
}

json make_manifest(const Plan& plan, const std::vector<RunCost>& costs, const json& previous) {
  json m = {{"format", "granular sweep manifest 1"}, {"plan", plan.path}, {"base", plan.base},
            {"samples", plan.samples}, {"invocations", json::array()}, {"runs", json::array()}};
  json grid = json::object();
  for (const auto& [k, v] : plan.grid) grid[k] = v;
  m["grid"] = grid;
  m["set"] = plan.set;
  if (previous.is_object() && previous.contains("invocations")) m["invocations"] = previous["invocations"];
  std::map<std::string, const json*> before;
  if (previous.is_object() && previous.contains("runs"))
    for (const auto& r : previous["runs"]) before[r.value("name", "")] = &r;
  for (const auto& run : plan.runs) {
    json params = json::object();
    for (const auto& [k, v] : run.params) params[k] = v;
    json r = {{"name", run.name}, {"file", run.file()}, {"params", params}, {"sample", run.sample},
              {"seed", run.config.system.seed}, {"overrides", run.overrides},
              {"estimate", {{"steps", costs.at(run.index).steps}, {"particle_steps", costs.at(run.index).particle_steps}}},
              {"state", "pending"}, {"attempts", json::array()}};
    auto it = before.find(run.name);
    if (it != before.end() && it->second->value("overrides", json::array()) == r["overrides"]) {
      r["state"] = it->second->value("state", "pending");
      r["attempts"] = it->second->value("attempts", json::array());
    }
    m["runs"].push_back(std::move(r));
  }
  return m;
}

std::vector<SweepRun> sweep_runs(const std::string& dir) {
  const json m = read_manifest(dir);
  if (m.is_null()) throw std::runtime_error(dir + ": no sweep.json (not a sweep directory)");
  std::vector<SweepRun> out;
  for (const auto& r : m.at("runs")) {
    SweepRun s;
    s.name = r.at("name");
    s.file = (std::filesystem::path(dir) / r.at("file").get<std::string>()).string();
    for (const auto& [k, v] : r.at("params").items()) s.params.emplace_back(k, v.get<std::string>());
    s.sample = r.value("sample", 0);
    s.state = run_state_from(r.value("state", "pending"));
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace granular::farm
