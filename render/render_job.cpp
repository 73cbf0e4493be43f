#include "render_job.hpp"

#include <cstdio>
#include <filesystem>
#include <ostream>
#include <stdexcept>

#include "frame_list.hpp"
#include "h5md.hpp"
#include "renderer.hpp"

namespace granular::render {

PanelSpec parse_panel_spec(const std::string& spec) {
  PanelSpec p;
  const auto colon = spec.rfind(':');
  p.path = spec;
  if (colon != std::string::npos && colon + 1 < spec.size()) {
    const std::string tail = spec.substr(colon + 1);
    std::size_t used = 0;
    long k = 0;
    try {
      k = std::stol(tail, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == tail.size()) {
      p.path = spec.substr(0, colon);
      p.frame = k;
    }
  }
  if (p.path.empty()) throw std::invalid_argument("--panel '" + spec + "': expected FILE.h5:FRAME");
  return p;
}

std::string movie_frame_name(long k) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "frame_%05ld.png", k);
  return buf;
}

namespace {

void check(const RenderJob& job) {
  if (job.snapshot.empty() == job.panels.empty())
    throw std::invalid_argument("render: give either one SNAPSHOT.h5 or --panel FILE:FRAME options");
  if (job.all && !job.panels.empty()) throw std::invalid_argument("render: --all renders one snapshot, not panels");
  if (job.list) return;
  if (job.output.empty()) throw std::invalid_argument("render: -o OUT.png (or OUT_DIR with --all) is required");
  if (job.width < 16 || job.height < 16) throw std::invalid_argument("render: --width and --height must be >= 16");
}

}  // namespace

void run_render_job(const RenderJob& job, std::ostream* log) {
  check(job);
  if (job.list) {
    if (job.snapshot.empty()) throw std::invalid_argument("render: --list needs one SNAPSHOT.h5");
    const h5md::Reader r(job.snapshot);
    if (log) {
      *log << "frame        step       strain   shear_rate  branch\n";
      char line[160];
      for (const FrameInfo& f : list_frames(r)) {
        std::snprintf(line, sizeof line, "%5ld %11lld %12.6g %12.4e  %s\n", f.index, static_cast<long long>(f.step),
                      f.strain, f.shear_rate, f.branch.empty() ? "-" : f.branch.c_str());
        *log << line;
      }
    }
    return;
  }
  // Open and validate the inputs before creating a GL context, so that a bad file fails fast.
  std::vector<Panel> panels;
  std::optional<h5md::Reader> movie;
  if (job.all) {
    movie.emplace(job.snapshot);
    if (movie->frame_count() == 0) throw h5::Error(job.snapshot, "particles/all/position", "file holds no frames");
    if (!movie->has_velocity())
      throw h5::Error(job.snapshot, "/particles/all/velocity/value",
                      "file has no velocities (render draws the peculiar momentum of every particle)");
    std::filesystem::create_directories(job.output);
  } else if (!job.snapshot.empty()) {
    panels.push_back(load_panel(h5md::Reader(job.snapshot), job.frame));
  } else {
    for (std::size_t k = 0; k < job.panels.size(); ++k) {
      const PanelSpec spec = parse_panel_spec(job.panels[k]);
      panels.push_back(load_panel(h5md::Reader(spec.path), spec.frame));
      panels.back().tag = std::string("(") + char('a' + k % 26) + ")";
    }
  }
  Renderer renderer(job.backend.value_or(default_backend()));
  if (!job.all) {
    const Image img = renderer.draw(build_scene(panels, job.width, job.height, job.style));
    write_png(job.output, img);
    if (log) *log << "wrote " << job.output << " (" << img.width << " x " << img.height << ", "
                  << backend_name(renderer.backend()) << ")\n";
    return;
  }
  const long frames = long(movie->frame_count());
  for (long k = 0; k < frames; ++k) {
    const Image img = renderer.draw(build_scene({load_panel(*movie, k)}, job.width, job.height, job.style));
    const std::string path = (std::filesystem::path(job.output) / movie_frame_name(k)).string();
    write_png(path, img);
    if (log) *log << "wrote " << path << "\n";
  }
}

}  // namespace granular::render
