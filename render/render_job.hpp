// What `granular render` does, as a library call: the command line fills a RenderJob and
// run_render_job does the work, so tests go through the same entry point as users.
#pragma once
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "gl_context.hpp"
#include "scene.hpp"

namespace granular::render {

struct PanelSpec {
  std::string path;
  long frame = -1;
};
// "A.h5:K" (the last ':' separates the frame, so paths may contain ':'); "A.h5" = last frame.
PanelSpec parse_panel_spec(const std::string& spec);

struct RenderJob {
  std::string snapshot;            // one file ...
  long frame = -1;                 // ... its frame (negative counts from the end)
  bool all = false;                // ... or all its frames into the directory `output`
  bool list = false;               // ... or only list its frames (index, step, strain, rate, branch)
  std::vector<std::string> panels; // or several files side by side: "A.h5:K", "B.h5:K"
  std::string output;              // OUT.png, or OUT_DIR with --all
  int width = 1024, height = 1024;
  std::optional<Backend> backend;  // unset: GRANULAR_RENDER_BACKEND, else OSMesa
  RenderStyle style;
};

// Checks the job, renders, writes the PNG(s); progress lines (or the --list table) go to
// `log` if given.
// Errors: std::invalid_argument for a bad job, h5::Error (file and dataset named) for a bad
// snapshot, a frame out of range or a file without velocities, std::runtime_error for GL/PNG.
void run_render_job(const RenderJob& job, std::ostream* log = nullptr);

// The file name of frame k in a --all directory: frame_00042.png.
std::string movie_frame_name(long k);

}  // namespace granular::render
