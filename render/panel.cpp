#include "panel.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "frame_list.hpp"
#include "peculiar_momentum.hpp"

namespace granular::render {

namespace {

// Z of the series row closest in step to the frame (series and snapshots are written on
// different intervals; the frame step is usually a series step too).
std::optional<double> coordination_at(const h5md::Reader& r, std::int64_t step) {
  if (!r.has_series("coordination_number")) return std::nullopt;
  const auto s = r.series("coordination_number");
  if (s.step.empty()) return std::nullopt;
  std::size_t best = 0;
  for (std::size_t i = 1; i < s.step.size(); ++i)
    if (std::llabs(s.step[i] - step) < std::llabs(s.step[best] - step)) best = i;
  return s.value[best];
}

std::string format(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

}  // namespace

Panel load_panel(const h5md::Reader& reader, long k) {
  // The arrows need velocities; say so in the user's words before reading the frame.
  if (reader.frame_count() > 0 && !reader.has_velocity())
    throw h5::Error(reader.path(), "/particles/all/velocity/value",
                    "file has no velocities (render draws the peculiar momentum of every particle)");
  const h5md::Frame f = reader.frame(k);  // throws for a frame out of range
  const long index = k < 0 ? long(reader.frame_count()) + k : k;
  const auto& particles = reader.particles();
  Panel p;
  p.box_length = reader.box_length();
  p.lees_edwards_offset = f.lees_edwards_offset;
  p.position = f.position;
  p.diameter = particles.diameter;
  p.species = particles.species;
  const auto m = scaled_peculiar_momenta(f.position, f.velocity, particles.mass, f.shear_rate);
  p.q = m.q;
  p.temperature = m.temperature;
  p.n = particles.size();
  p.phi = reader.run_number_if("phi");
  p.mu = reader.run_number_if("mu");
  p.shear_rate = f.shear_rate;
  p.strain = f.strain;
  p.coordination = coordination_at(reader, f.step);
  p.branch = sweep_branch(reader, index);
  if (reader.root().exists("parameters/run") && reader.root().group("parameters/run").has_attr("protocol"))
    p.protocol = reader.run_string("protocol");
  p.frame_index = index;
  return p;
}

std::vector<std::string> panel_caption(const Panel& p) {
  std::string l1 = p.tag.empty() ? "" : p.tag + "  ";
  l1 += "N = " + std::to_string(p.n);
  l1 += "  phi = " + (p.phi ? format("%.4f", *p.phi) : std::string("n/a"));
  l1 += "  mu = " + (p.mu ? format("%g", *p.mu) : std::string("n/a"));
  std::string l2 = "rate = " + format("%.3e", p.shear_rate);
  l2 += "  Z = " + (p.coordination ? format("%.3f", *p.coordination) : std::string("n/a"));
  l2 += "  branch: " + (p.branch.empty() ? std::string("-") : p.branch);
  std::string l3 = "frame " + std::to_string(p.frame_index) + "  strain = " + format("%.4g", p.strain);
  if (!p.protocol.empty()) l3 += "  protocol " + p.protocol;
  return {l1, l2, l3};
}

}  // namespace granular::render
