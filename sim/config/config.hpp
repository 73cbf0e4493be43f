// The run configuration: one table of keys (type, default, range, unit, doc) that both the
// loader validates against and `granular config --defaults` prints, so docs cannot drift.
#pragma once
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/contact/contact_law.hpp"

namespace granular {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class KeyType { integer, real, string };

struct KeySpec {
  std::string section, key;
  KeyType type;
  std::string default_toml;          // TOML literal of the default
  double min = -1e300, max = 1e300;  // allowed range for numbers
  bool min_open = false, max_open = false;
  std::vector<std::string> choices;  // allowed strings (empty = any)
  std::string unit, doc;
  std::string dotted() const { return section + "." + key; }
  std::string range_text() const;
};

const std::vector<KeySpec>& config_keys();
const KeySpec* find_key(const std::string& dotted);

struct RunConfig {
  struct System {
    std::int64_t N = 1000;
    double phi = 0.82;
    std::int64_t seed = 1;
    std::string initial = "random";
    std::int64_t samples = 1;
    std::int64_t sample = 0;
    double inertia_factor = 0.125;
  } system;
  ContactParams contact;
  struct Integrator {
    double dt = 0.05, skin = 0.2;
    double relax_tolerance = 1e-6;
    std::int64_t relax_max_iterations = 20000;
  } integrator;
  struct Protocol {
    std::string kind = "sllod";
    double shear_rate = 1e-4, strain = 1.0;
    std::int64_t steps = 0;
    double warmup_strain = 0.2;
    std::int64_t warmup_steps = 0;
    double strain_step = 1e-6, energy_threshold = 1e-7;
    // QS stop rule (docs/MODEL.md section 4.2): "equilibrium" also asks for force balance,
    // max_i |F_i| and 2 |tau_i| / sigma_i below force_tolerance; "paper" is the paper's
    // literal kinetic-energy test alone.
    std::string qs_variant = "equilibrium";
    double force_tolerance = 1e-8;
    std::string relax = "fire";
    std::int64_t relax_max_steps = 1000000;
    double target_stress = 1e-7, Q = 1e4, initial_shear_rate = 1e-5;
    double rate_max = 5e-4, rate_min = 5e-6, step_factor = 1.2589254117941673;
    double wait_strain = 0.4, measure_strain = 2.0;
  } protocol;
  struct Output {
    std::string file = "run.h5";
    std::int64_t series_interval = 100, snapshot_interval = 0, checkpoint_interval = 200000;
  } output;

  std::string resolved_toml;  // every key with its value, as TOML (stored in output files)
};

// Loads CONFIG.toml (or only defaults when path is empty), applies `section.key=value`
// overrides, validates every key and the cross-key rules. Throws ConfigError naming the key
// and the allowed range; nothing is created on disk.
RunConfig load_config(const std::string& path, const std::vector<std::string>& overrides = {});
// Same from TOML text (used for the config stored in output files and for fuzzing).
RunConfig parse_config(const std::string& toml_text, const std::string& source_name,
                       const std::vector<std::string>& overrides = {});

// The `section.key` entries whose values differ between two resolved configs, each as
// `section.key = A vs B` (an absent key shown as "absent"), sorted by key.
std::vector<std::string> config_differences(const std::string& resolved_a, const std::string& resolved_b);

// A commented TOML document of every key with its default, range and unit.
std::string defaults_toml();

// Shortest head-on collision time of the linear spring-dashpot, pi / sqrt(2 k_n/m - (eta_n/m)^2)
// for the reduced mass m/2 (docs/MODEL.md section 2; about pi with the defaults).
double collision_time(const ContactParams& c, double mass);
// Largest accepted dt: 0.2 of the shortest of the collision time, the tangential oscillation
// time and the explicit-dashpot times 2 m_e/eta (0.0667 with the defaults).
double max_time_step(const ContactParams& c, double mass, double inertia_factor);

}  // namespace granular
