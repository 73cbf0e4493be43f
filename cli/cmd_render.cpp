// `granular render`: draw H5MD snapshots off-screen (OSMesa or EGL surfaceless) as PNG.
// Parsing only; the work is render::run_render_job (render/render_job.hpp), which the tests
// call through this same subcommand. Errors propagate as exceptions to main().
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "render_job.hpp"

void register_render(CLI::App& app) {
  using namespace granular::render;
  struct Args {
    RenderJob job;
    std::string backend, colour = "direction";
  };
  auto a = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "render", "Draw snapshots as PNG off-screen: disks at their diameters, arrows of p/sqrt(mT)");
  sub->add_option("snapshot", a->job.snapshot, "SNAPSHOT.h5 (H5MD file written by granular run)");
  auto* frame = sub->add_option("--frame", a->job.frame, "frame index K; negative counts from the end")
                    ->default_val(-1);
  sub->add_flag("--all", a->job.all, "render every frame into OUT_DIR/frame_00000.png, ... (a movie)")
      ->excludes(frame);
  sub->add_flag("--list", a->job.list, "list the frames (index, step, strain, shear rate, sweep branch) and exit");
  sub->add_option("--panel", a->job.panels,
                  "FILE.h5:K, given twice draws panels (a) and (b) side by side (e.g. decreasing and "
                  "increasing branch at one rate)");
  sub->add_option("-o,--output", a->job.output, "OUT.png, or OUT_DIR with --all");
  sub->add_option("--width", a->job.width, "image width in pixels")->default_val(1024)->check(CLI::Range(16, 16384));
  sub->add_option("--height", a->job.height, "image height in pixels")->default_val(1024)->check(CLI::Range(16, 16384));
  sub->add_option("--backend", a->backend,
                  std::string("OpenGL context: osmesa or egl (default: $") + kBackendEnv + ", else osmesa)")
      ->check(CLI::IsMember({"osmesa", "egl"}));
  sub->add_option("--colour,--color", a->colour, "arrow colour by direction or magnitude")
      ->check(CLI::IsMember({"direction", "magnitude"}))
      ->capture_default_str();
  sub->add_option("--arrow-scale", a->job.style.arrow_scale,
                  "arrow length in sigma_0 per unit of |p|/sqrt(mT)")
      ->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--max-magnitude", a->job.style.max_magnitude,
                  "|p|/sqrt(mT) at the top of the colour bar (magnitude colouring)")
      ->capture_default_str()->check(CLI::PositiveNumber);
  sub->callback([a] {
    granular::cli::g_action = [a]() -> int {
      RenderJob job = a->job;
      if (!a->backend.empty()) job.backend = parse_backend(a->backend);
      job.style.colouring = parse_colouring(a->colour);
      run_render_job(job, &std::cout);
      return 0;
    };
  });
}
