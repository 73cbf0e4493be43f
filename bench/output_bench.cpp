// granular_output_bench [--particles N] [--frames F] [--dir DIR]
// Times each commit of a file written as `granular run` writes it with a snapshot at every
// commit (a frame, a series row and a checkpoint the size of make_checkpoint's for N grains)
// and prints one JSON object: the median commit time over frames 1-10 and over the last 10,
// their ratio (issue 27: within 1.5), the commits that copied the whole file and the size.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "sim/io/h5md.hpp"

namespace {
using namespace granular;

// Time spent in each stage of a commit (h5md::Writer::commit_stage_hook), summed.
std::vector<std::pair<std::string, double>> g_stage_ms;
std::chrono::steady_clock::time_point g_last;
void on_stage(const char* stage) {
  const auto now = std::chrono::steady_clock::now();
  if (std::string(stage) != "begin") {
    auto it = std::find_if(g_stage_ms.begin(), g_stage_ms.end(), [&](const auto& p) { return p.first == stage; });
    if (it == g_stage_ms.end()) it = g_stage_ms.insert(g_stage_ms.end(), {stage, 0.0});
    it->second += std::chrono::duration<double, std::milli>(now - g_last).count();
  }
  g_last = now;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

h5md::FileHeader header(std::size_t n) {
  h5md::FileHeader h;
  h.config_toml = "[system]\n";
  h.box_length = 100.0;
  for (std::size_t i = 0; i < n; ++i) {
    h.particles.diameter.push_back(1.0);
    h.particles.mass.push_back(1.0);
    h.particles.species.push_back(0);
    h.particles.id.push_back(std::int64_t(i));
  }
  for (int s = 0; s < 14; ++s) h.series.push_back({"s" + std::to_string(s), "1"});  // series_specs' count
  return h;
}
}  // namespace

int main(int argc, char** argv) {
  std::size_t n = 8000, frames = 1000;
  std::string dir = std::filesystem::temp_directory_path().string();
  for (int a = 1; a + 1 < argc; a += 2) {
    const std::string k = argv[a], v = argv[a + 1];
    if (k == "--particles") n = std::stoul(v);
    else if (k == "--frames") frames = std::stoul(v);
    else if (k == "--dir") dir = v;
  }
  if (frames < 20) frames = 20;
  const std::string path = dir + "/granular_output_bench.h5";
  std::filesystem::remove(path);
  h5md::Frame f;
  f.position.assign(2 * n, 0.5);
  f.velocity.assign(2 * n, 1e-3);
  f.angular_velocity.assign(n, 1e-4);
  h5md::Checkpoint c;
  for (const char* k : {"x", "y", "ux", "uy", "omega", "fx", "fy", "torque", "radius", "inv_inertia", "build_x", "build_y"})
    c.real[k].assign(n, 0.25);
  c.integer["id"].assign(n, 0);
  c.integer["species"].assign(n, 0);
  c.integer["list_start"].assign(n + 1, 0);
  c.integer["list_partner"].assign(4 * n, 0);  // about four listed partners per grain at phi = 0.82
  c.real["list_tangential_displacement"].assign(4 * n, 0.0);
  c.text["format"] = "bench";
  std::vector<double> ms;
  const std::vector<double> row(14, 1.0);
  h5md::Writer::commit_stage_hook = on_stage;
  {
    h5md::Writer w(path, header(n));
    for (std::size_t k = 0; k < frames; ++k) {
      f.step = std::int64_t(100 * k);
      c.scalar["step"] = double(f.step);
      const auto t0 = std::chrono::steady_clock::now();
      w.add_series(f.step, double(k), row);
      w.add_frame(f);
      w.set_checkpoint(c);
      w.commit();
      ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    const double first = median({ms.begin() + 1, ms.begin() + 11});  // frames 1-10 (0 creates the file)
    const double last = median({ms.end() - 10, ms.end()});
    std::printf("{\"particles\": %zu, \"frames\": %zu, \"commit_ms_frames_1_10\": %.3f, \"commit_ms_last_10\": %.3f, "
                "\"ratio\": %.3f, \"full_copies\": %zu, \"file_mb\": %.1f, \"ms_per_commit_to\": {",
                n, frames, first, last, last / first, w.full_copies(),
                double(std::filesystem::file_size(path)) / 1e6);
    for (std::size_t i = 0; i < g_stage_ms.size(); ++i)
      std::printf("%s\"%s\": %.3f", i ? ", " : "", g_stage_ms[i].first.c_str(), g_stage_ms[i].second / double(frames));
    std::printf("}}\n");
  }
  std::filesystem::remove(path);
  return 0;
}
