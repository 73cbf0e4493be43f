// Render-time benchmark (not a test): a random bidisperse packing (diameters 1 and 1.4,
// 50:50, phi = 0.84) of N disks with Gaussian peculiar velocities on top of a linear shear
// profile, drawn at W x H. Prints the time of each stage, best of R repeats.
//   render_bench [N=30000] [W=2048] [H=W] [osmesa|egl] [repeats=5] [out.png]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <random>
#include <string>

#include "peculiar_momentum.hpp"
#include "renderer.hpp"

using namespace granular::render;

namespace {

Panel random_packing(std::size_t n, double phi, double rate, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(0, 1);
  std::normal_distribution<double> gauss(0, 1);
  Panel p;
  double area = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = i % 2 ? 1.4 : 1.0;
    p.diameter.push_back(d);
    p.species.push_back(std::int64_t(i % 2));
    area += std::numbers::pi * d * d / 4;
  }
  p.box_length = std::sqrt(area / phi);
  std::vector<double> v, m(n, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = uni(rng) * p.box_length, y = uni(rng) * p.box_length;
    p.position.push_back(x);
    p.position.push_back(y);
    v.push_back(rate * y + 1e-3 * gauss(rng));
    v.push_back(1e-3 * gauss(rng));
  }
  const auto q = scaled_peculiar_momenta(p.position, v, m, rate);
  p.q = q.q;
  p.temperature = q.temperature;
  p.n = n;
  p.phi = phi;
  p.mu = 1.0;
  p.shear_rate = rate;
  p.strain = 1.0;
  p.lees_edwards_offset = 0.3 * p.box_length;
  p.coordination = 3.2;
  return p;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  const std::size_t n = argc > 1 ? std::stoul(argv[1]) : 30000;
  const int w = argc > 2 ? std::stoi(argv[2]) : 2048;
  const int h = argc > 3 ? std::stoi(argv[3]) : w;
  const Backend backend = argc > 4 ? parse_backend(argv[4]) : default_backend();
  const int repeats = argc > 5 ? std::stoi(argv[5]) : 5;
  const std::string out = argc > 6 ? argv[6] : "";

  const Panel panel = random_packing(n, 0.84, 1e-4, 7);
  const auto t_ctx = std::chrono::steady_clock::now();
  Renderer renderer(backend);
  const double context_s = seconds_since(t_ctx);
  RenderStyle style;
  double best_scene = 1e9, best_draw = 1e9, best_png = 1e9;
  Image img;
  for (int r = 0; r < repeats; ++r) {
    auto t0 = std::chrono::steady_clock::now();
    const Scene scene = build_scene({panel}, w, h, style);
    best_scene = std::min(best_scene, seconds_since(t0));
    t0 = std::chrono::steady_clock::now();
    img = renderer.draw(scene);  // GL draw + glReadPixels (waits for the frame)
    best_draw = std::min(best_draw, seconds_since(t0));
    if (!out.empty()) {
      t0 = std::chrono::steady_clock::now();
      write_png(out, img);
      best_png = std::min(best_png, seconds_since(t0));
    }
  }
  std::printf("render_bench: N = %zu, %d x %d, backend %s, %s\n", n, w, h, backend_name(backend).c_str(),
              renderer.gl_renderer().c_str());
  std::printf("  context creation   %8.3f s (once)\n", context_s);
  std::printf("  scene (CPU)        %8.3f s (best of %d)\n", best_scene, repeats);
  std::printf("  draw + read back   %8.3f s (best of %d)\n", best_draw, repeats);
  std::printf("  render time        %8.3f s (scene + draw + read back)\n", best_scene + best_draw);
  if (!out.empty()) std::printf("  PNG write          %8.3f s (%s)\n", best_png, out.c_str());
  return 0;
}
