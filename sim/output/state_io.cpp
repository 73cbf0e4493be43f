#include "sim/output/state_io.hpp"

#include <cmath>
#include <fmt/format.h>
#include <functional>
#include <stdexcept>

#include "sim/core/initial_state.hpp"

namespace granular {
namespace {
constexpr const char* kStress = "k_n/sigma_0";
constexpr const char* kEnergy = "k_n sigma_0^2";

}  // namespace

const std::vector<h5md::SeriesSpec>& series_specs() {
  static const std::vector<h5md::SeriesSpec> s = {
      {"shear_stress", kStress},        {"pressure", kStress},
      {"kinetic_shear_stress", kStress}, {"kinetic_pressure", kStress},
      {"coordination_number", "1"},     {"coordination_number_nonrattler", "1"},
      {"temperature", kEnergy},         {"shear_rate", "sqrt(k_n/m)"},
      {"strain", "1"},                  {"kinetic_energy", kEnergy},
      {"rotational_energy", kEnergy},   {"elastic_energy", kEnergy},
      {"shear_work", kEnergy},          {"dissipated_energy", kEnergy},
      {"tangential_energy", kEnergy},  // the tangential springs' part of elastic_energy
  };
  return s;
}

std::vector<double> series_row(const Observables& o, const Simulation& sim) {
  return {o.shear_stress,        o.pressure,     o.kinetic_shear_stress, o.kinetic_pressure,
          o.coordination_number, o.coordination_number_nonrattler,       o.temperature,
          sim.shear_rate,        sim.strain,     o.kinetic_energy,       o.rotational_energy,
          o.elastic_energy,      sim.shear_work, sim.dissipated_energy, o.tangential_energy};
}

SimulationParams simulation_params(const RunConfig& config, int threads) {
  SimulationParams sp;
  sp.contact = config.contact;
  sp.dt = config.integrator.dt;
  sp.skin = config.integrator.skin;
  sp.threads = threads;
  return sp;
}

h5md::FileHeader make_header(const RunConfig& config, const Simulation& sim,
                             const std::map<std::string, std::string>& provenance) {
  h5md::FileHeader h;
  h.config_toml = config.resolved_toml;
  h.provenance = provenance;
  h.run_numbers = {{"N", double(config.system.N)},
                   {"phi", config.system.phi},
                   {"mu", config.contact.mu},
                   {"seed", double(config.system.seed)},
                   {"sample", double(config.system.sample)},
                   {"shear_rate", config.protocol.shear_rate},
                   {"kn", config.contact.kn},
                   {"kt", config.contact.kt},
                   {"eta_n", config.contact.eta_n},
                   {"eta_t", config.contact.eta_t},
                   {"dt", config.integrator.dt}};
  h.run_strings = {{"protocol", config.protocol.kind},
                   {"normal_force", config.contact.normal_force == NormalForce::clipped ? "clipped" : "unclipped"}};
  h.box_length = sim.box().length;
  const Particles& p = sim.particles();
  const std::size_t n = p.size();
  h.particles.diameter.assign(n, 0);
  h.particles.mass.assign(n, p.mass);
  h.particles.species.assign(n, 0);
  h.particles.id.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(p.id[i]);
    h.particles.diameter[k] = 2.0 * p.radius[i];
    h.particles.species[k] = p.species[i];
    h.particles.id[k] = p.id[i];
  }
  h.series = series_specs();
  return h;
}

h5md::Frame make_frame(const Simulation& sim) {
  const Particles& p = sim.particles();
  const std::size_t n = p.size();
  h5md::Frame f;
  f.step = sim.step;
  f.time = sim.time;
  f.strain = sim.strain;
  f.shear_rate = sim.shear_rate;
  f.lees_edwards_offset = sim.box().offset;
  f.position.assign(2 * n, 0);
  f.velocity.assign(2 * n, 0);
  f.angular_velocity.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(p.id[i]);
    f.position[2 * k] = p.x[i];
    f.position[2 * k + 1] = p.y[i];
    f.velocity[2 * k] = p.ux[i] + sim.shear_rate * p.y[i];  // lab frame
    f.velocity[2 * k + 1] = p.uy[i];
    f.angular_velocity[k] = p.omega[i];
  }
  return f;
}

h5md::Checkpoint make_checkpoint(const Simulation& sim, const std::map<std::string, double>& protocol_state) {
  const Particles& p = sim.particles();
  h5md::Checkpoint c;
  c.real = {{"x", p.x},         {"y", p.y},           {"ux", p.ux},         {"uy", p.uy},
            {"omega", p.omega}, {"fx", p.fx},         {"fy", p.fy},         {"torque", p.torque},
            {"radius", p.radius}, {"inv_inertia", p.inv_inertia}, {"build_x", p.build_x}, {"build_y", p.build_y}};
  c.integer["id"].assign(p.id.begin(), p.id.end());
  c.integer["species"].assign(p.species.begin(), p.species.end());
  const auto saved = sim.neighbors().save();
  c.integer["list_start"] = saved.start;
  c.integer["list_partner"] = saved.partner;
  c.real["list_tangential_displacement"] = saved.ut;
  c.scalar = {{"step", double(sim.step)},
              {"time", sim.time},
              {"strain", sim.strain},
              {"shear_rate", sim.shear_rate},
              {"lees_edwards_offset", sim.box().offset},
              {"box_length", sim.box().length},
              {"mass", p.mass},
              {"list_strain_at_build", saved.strain_at_build},
              {"list_builds", double(saved.builds)},
              {"shear_work", sim.shear_work},
              {"dissipated_energy", sim.dissipated_energy}};
  for (const auto& [k, v] : protocol_state) c.scalar["protocol_" + k] = v;
  // Format 2: the positions at the last list build (build_x, build_y) replace format 1's
  // summed displacements (disp_x, disp_y).
  c.text["format"] = h5md::kCheckpointFormat;
  return c;
}

Simulation restore_checkpoint(const h5md::Checkpoint& c, const RunConfig& config, double box_length,
                              std::map<std::string, double>& protocol_state) {
  auto need_real = [&](const char* k) -> const std::vector<double>& {
    auto it = c.real.find(k);
    if (it == c.real.end()) throw std::runtime_error(std::string("checkpoint: dataset ") + k + " missing");
    return it->second;
  };
  auto need_int = [&](const char* k) -> const std::vector<std::int64_t>& {
    auto it = c.integer.find(k);
    if (it == c.integer.end()) throw std::runtime_error(std::string("checkpoint: dataset ") + k + " missing");
    return it->second;
  };
  auto need_scalar = [&](const char* k) {
    auto it = c.scalar.find(k);
    if (it == c.scalar.end()) throw std::runtime_error(std::string("checkpoint: attribute ") + k + " missing");
    return it->second;
  };
  auto fmt_it = c.text.find("format");
  if (fmt_it == c.text.end() || (fmt_it->second != h5md::kCheckpointFormat && fmt_it->second != h5md::kCheckpointFormat1))
    throw std::runtime_error("checkpoint: unknown format (written by another version?)");
  const bool format1 = fmt_it->second == h5md::kCheckpointFormat1;
  const auto& ids = need_int("id");
  const std::size_t n = ids.size();
  if (static_cast<std::int64_t>(n) != config.system.N)
    throw std::runtime_error(fmt::format("checkpoint holds {} particles, config system.N = {}", n, config.system.N));
  Particles p;
  p.resize(n);
  p.mass = need_scalar("mass");
  std::pair<const char*, std::vector<double>*> arrays[] = {
      {"x", &p.x},           {"y", &p.y},           {"ux", &p.ux},         {"uy", &p.uy},
      {"omega", &p.omega},   {"fx", &p.fx},         {"fy", &p.fy},         {"torque", &p.torque},
      {"radius", &p.radius}, {"inv_inertia", &p.inv_inertia},
      {format1 ? "disp_x" : "build_x", &p.build_x}, {format1 ? "disp_y" : "build_y", &p.build_y}};
  for (auto& [name, dst] : arrays) {
    const auto& v = need_real(name);
    if (v.size() != n) throw std::runtime_error(std::string("checkpoint: dataset ") + name + " has the wrong length");
    *dst = v;
  }
  const auto& species = need_int("species");
  if (species.size() != n) throw std::runtime_error("checkpoint: dataset species has the wrong length");
  for (std::size_t i = 0; i < n; ++i) {
    if (ids[i] < 0 || ids[i] >= static_cast<std::int64_t>(n)) throw std::runtime_error("checkpoint: bad particle id");
    p.id[i] = static_cast<std::int32_t>(ids[i]);
    p.species[i] = static_cast<std::int32_t>(species[i]);
  }
  LeesEdwardsBox box{box_length, need_scalar("lees_edwards_offset")};
  NeighborList::Saved saved;
  saved.start = need_int("list_start");
  saved.partner = need_int("list_partner");
  saved.ut = need_real("list_tangential_displacement");
  saved.strain_at_build = need_scalar("list_strain_at_build");
  saved.builds = static_cast<std::int64_t>(need_scalar("list_builds"));
  if (saved.start.size() != n + 1 || saved.partner.size() != saved.ut.size() ||
      saved.start.back() != static_cast<std::int64_t>(saved.partner.size()))
    throw std::runtime_error("checkpoint: neighbour list is inconsistent");
  for (auto j : saved.partner)
    if (j < 0 || j >= static_cast<std::int64_t>(n)) throw std::runtime_error("checkpoint: bad neighbour index");
  Simulation sim(std::move(p), box, simulation_params(config, 1), false);
  sim.neighbors().restore(saved, sim.particles(), box);
  // A format-1 checkpoint does not say where the list was built (its disp_x/disp_y, read into
  // build_x/build_y above, are overwritten here): build it again (the history
  // is carried over), so the list is valid; the run goes on as exactly as that allows.
  if (format1) sim.rebuild();
  sim.step = static_cast<std::int64_t>(need_scalar("step"));
  sim.time = need_scalar("time");
  sim.strain = need_scalar("strain");
  sim.shear_rate = need_scalar("shear_rate");
  sim.shear_work = need_scalar("shear_work");
  sim.dissipated_energy = need_scalar("dissipated_energy");
  protocol_state.clear();
  for (const auto& [k, v] : c.scalar)
    if (k.rfind("protocol_", 0) == 0) protocol_state[k.substr(9)] = v;
  return sim;
}

Simulation simulation_from_seed(const RunConfig& config, std::int64_t* relax_iterations) {
  LeesEdwardsBox box;
  const auto seed = static_cast<std::uint64_t>(config.system.seed);
  Particles p = random_particles(config.system.N, config.system.phi, seed, config.system.inertia_factor, box);
  Simulation sim(std::move(p), box, simulation_params(config, 1));
  const auto it = relax_overlaps(sim, config.integrator.relax_tolerance, config.integrator.relax_max_iterations);
  if (relax_iterations) *relax_iterations = it;
  return sim;
}

Simulation simulation_from_file(const std::string& path, const RunConfig& config) {
  h5md::Reader r(path);
  const auto n = static_cast<std::int64_t>(r.particle_count());
  if (n != config.system.N)
    throw std::runtime_error(fmt::format("{}: holds {} particles but system.N = {}", path, n, config.system.N));
  const h5md::Frame f = r.frame(-1);
  const auto& sp = r.particles();
  Particles p;
  p.resize(static_cast<std::size_t>(n));
  double area = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    p.id[k] = static_cast<std::int32_t>(sp.id[k]);
    p.species[k] = static_cast<std::int32_t>(sp.species[k]);
    p.radius[k] = 0.5 * sp.diameter[k];
    const double d = sp.diameter[k];
    p.inv_inertia[k] = 1.0 / (config.system.inertia_factor * p.mass * d * d);
    area += M_PI * d * d / 4.0;
    p.x[k] = f.position[2 * k];
    p.y[k] = f.position[2 * k + 1];
    p.ux[k] = f.velocity[2 * k] - f.shear_rate * p.y[k];  // back to peculiar velocity
    p.uy[k] = f.velocity[2 * k + 1];
    p.omega[k] = f.angular_velocity[k];
  }
  const double phi_file = area / (r.box_length() * r.box_length());
  if (std::fabs(phi_file - config.system.phi) > 1e-6)
    throw std::runtime_error(fmt::format("{}: its area fraction is {:.6f} but system.phi = {:.6f}; set system.phi to match",
                                         path, phi_file, config.system.phi));
  LeesEdwardsBox box{r.box_length(), f.lees_edwards_offset};
  Simulation sim(std::move(p), box, simulation_params(config, 1));
  if (r.has_checkpoint()) {
    auto c = r.checkpoint();
    // Contact history by ids, from the checkpoint's list (memory order there). A damaged
    // list is an error naming the file and dataset, not an out-of-range read.
    auto bad = [&](const char* name, const std::string& why) {
      return h5::Error(path, std::string("/checkpoint/") + name, why);
    };
    auto need_int = [&](const char* name) {
      auto it = c.integer.find(name);
      if (it == c.integer.end()) throw bad(name, "integer dataset missing");
      return it->second;
    };
    const auto ids = need_int("id");
    const auto start = need_int("list_start");
    const auto partner = need_int("list_partner");
    const auto ut_it = c.real.find("list_tangential_displacement");
    if (ut_it == c.real.end()) throw bad("list_tangential_displacement", "dataset missing");
    const auto& ut = ut_it->second;
    const std::size_t count = sim.particles().size();
    const auto nn = static_cast<std::int64_t>(count);
    if (ids.size() != count) throw bad("id", fmt::format("expected {} ids", count));
    for (auto id : ids)
      if (id < 0 || id >= nn) throw bad("id", "id out of range");
    if (start.size() != count + 1 || start.front() != 0 || start.back() != std::int64_t(partner.size()))
      throw bad("list_start", "inconsistent with list_partner");
    for (std::size_t i = 0; i + 1 < start.size(); ++i)
      if (start[i] > start[i + 1]) throw bad("list_start", "not non-decreasing");
    if (ut.size() != partner.size()) throw bad("list_tangential_displacement", "length differs from list_partner");
    for (auto j : partner)
      if (j < 0 || j >= nn) throw bad("list_partner", "index out of range");
    std::vector<std::int64_t> pairs;
    std::vector<double> hist;
    for (std::size_t i = 0; i + 1 < start.size(); ++i)
      for (auto k = start[i]; k < start[i + 1]; ++k)
        if (ut[static_cast<std::size_t>(k)] != 0.0) {
          pairs.push_back(ids[i]);
          pairs.push_back(ids[static_cast<std::size_t>(partner[static_cast<std::size_t>(k)])]);
          hist.push_back(ut[static_cast<std::size_t>(k)]);
        }
    sim.neighbors().import_history(pairs, hist, sim.particles().size());
    sim.rebuild();
  }
  sim.shear_rate = f.shear_rate;
  sim.refresh_forces(f.shear_rate, true);
  return sim;
}

}  // namespace granular
