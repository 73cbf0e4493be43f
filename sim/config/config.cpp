#include "sim/config/config.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <fmt/format.h>
#include <map>
#include <set>
#include <sstream>

namespace granular {
namespace {

constexpr double kInf = 1e300;
// Close packing of monodisperse disks: no area fraction can exceed it.
constexpr double kPhiMax = 0.9069;

KeySpec integer(std::string s, std::string k, std::int64_t def, double lo, double hi, std::string unit,
                std::string doc) {
  KeySpec spec{std::move(s), std::move(k), KeyType::integer, std::to_string(def), lo, hi, false, false, {},
               std::move(unit), std::move(doc)};
  return spec;
}
KeySpec real(std::string s, std::string k, std::string def, double lo, double hi, bool lo_open, bool hi_open,
             std::string unit, std::string doc) {
  return KeySpec{std::move(s), std::move(k), KeyType::real, std::move(def), lo, hi, lo_open, hi_open, {},
                 std::move(unit), std::move(doc)};
}
KeySpec text(std::string s, std::string k, std::string def, std::vector<std::string> choices, std::string doc) {
  return KeySpec{std::move(s), std::move(k), KeyType::string, "\"" + def + "\"", -kInf, kInf, false, false,
                 std::move(choices), "", std::move(doc)};
}

std::vector<KeySpec> make_keys() {
  return {
      integer("system", "N", 1000, 4, 1e8, "", "number of disks; a multiple of 4 (N/4 of each diameter 0.7, 0.8, 0.9, 1.0)"),
      real("system", "phi", "0.82", 0, kPhiMax, true, true, "", "area fraction; sets the square box side L"),
      integer("system", "seed", 1, 0, 9.2e18, "", "random seed of the initial state (splitmix64)"),
      text("system", "initial", "random", {}, "\"random\", or the path of an H5MD file whose last frame starts the run"),
      integer("system", "samples", 1, 1, 1e6, "", "independent samples; sample k uses seed + k (one file per sample)"),
      integer("system", "sample", 0, 0, 1e6, "", "index of this sample in an ensemble (set by the ensemble runner)"),
      real("system", "inertia_factor", "0.125", 0, 10, true, false, "m sigma^2", "moment of inertia I = factor m sigma_i^2 (uniform disk: 1/8)"),

      real("contact", "kn", "1.0", 0, kInf, true, false, "k_n", "normal spring constant (the unit of stiffness)"),
      real("contact", "kt", "0.2", 0, kInf, false, false, "k_n", "tangential spring constant"),
      real("contact", "eta_n", "1.0", 0, kInf, false, false, "sqrt(m k_n)", "normal dashpot"),
      real("contact", "eta_t", "1.0", 0, kInf, false, false, "sqrt(m k_n)", "tangential dashpot"),
      real("contact", "mu", "1.0", 0, 100, false, false, "", "friction coefficient (paper: 0 to 2)"),
      text("contact", "normal_force", "clipped", {"clipped", "unclipped"},
           "\"clipped\": f_n = max(h_n, 0) (paper); \"unclipped\": f_n = h_n while overlapping (paper's note)"),

      real("integrator", "dt", "0.05", 0, kInf, true, false, "sqrt(m/k_n)", "time step; at most 0.2 of the collision time"),
      real("integrator", "skin", "0.2", 0, 2, true, false, "sigma_0", "Verlet-list skin"),
      real("integrator", "relax_tolerance", "1e-6", 0, kInf, true, false, "k_n sigma_0",
           "max |F| at which the FIRE removal of initial overlaps stops"),
      integer("integrator", "relax_max_iterations", 20000, 0, 1e9, "", "cap on FIRE iterations for the initial overlaps"),

      text("protocol", "kind", "sllod", {"sllod", "quasistatic", "stress", "sweep"},
           "SL (constant rate), QS (quasi-static), SC (stress control), or the hysteresis sweep"),
      real("protocol", "shear_rate", "1e-4", 0, 1, false, false, "sqrt(k_n/m)", "shear rate of SL"),
      real("protocol", "strain", "1.0", 0, 1e7, false, false, "", "total strain to run (SL, QS, SC)"),
      integer("protocol", "steps", 0, 0, 9.2e18, "", "if > 0: run this many steps instead of `strain` (also for shear_rate = 0)"),
      text("protocol", "branch", "unknown", {"unknown", "solid", "liquid"},
           "SL, SC: the branch of this run's state when the user knows it (`granular fit`: solid or liquid collapse)"),
      real("protocol", "warmup_strain", "0.2", 0, 1e7, false, false, "", "strain at the start not used for averages"),
      integer("protocol", "warmup_steps", 0, 0, 9.2e18, "steps", "SC: steps at the start not used for averages (with warmup_strain when run by strain)"),
      real("protocol", "strain_step", "1e-6", 0, 1, true, false, "", "QS: affine strain per step"),
      real("protocol", "energy_threshold", "1e-7", 0, kInf, true, false, "k_n sigma_0^2", "QS: relax until kinetic energy per particle < this"),
      text("protocol", "qs_variant", "equilibrium", {"equilibrium", "paper"},
           "QS: \"equilibrium\": relax each step to force balance (and KE < E_th); \"paper\": the paper's KE test alone"),
      real("protocol", "force_tolerance", "1e-8", 0, kInf, true, false, "k_n sigma_0",
           "QS equilibrium: relaxed when every |F_i| and 2|tau_i|/sigma_i is below this"),
      text("protocol", "relax", "fire", {"damped", "fire"}, "QS: relaxation by the paper's damped dynamics or by FIRE"),
      integer("protocol", "relax_max_steps", 1000000, 1, 1e12, "", "QS: cap on relaxation steps per strain step"),
      real("protocol", "target_stress", "1e-7", 0, kInf, false, false, "k_n/sigma_0", "SC: target shear stress S0"),
      real("protocol", "Q", "1e4", 0, kInf, true, false, "k_n/sigma_0", "SC: relaxation constant of d(rate)/dt = (S0 - S)/Q"),
      real("protocol", "initial_shear_rate", "1e-5", 0, 1, false, false, "sqrt(k_n/m)", "SC: shear rate at the start"),
      real("protocol", "rate_max", "5e-4", 0, 1, true, false, "sqrt(k_n/m)", "sweep: largest shear rate (gamma_dot_0)"),
      real("protocol", "rate_min", "5e-6", 0, 1, true, false, "sqrt(k_n/m)", "sweep: smallest shear rate"),
      real("protocol", "step_factor", "1.2589254117941673", 1, 100, true, false, "", "sweep: ratio a between rates (10^0.1; 10^0.05 allowed)"),
      real("protocol", "wait_strain", "0.4", 0, 1e6, false, false, "", "sweep: strain waited at each rate (tau_w * rate)"),
      real("protocol", "measure_strain", "2.0", 0, 1e6, true, false, "", "sweep: strain measured at each rate (tau * rate)"),

      text("output", "file", "run.h5", {}, "output H5MD file (the -o option overrides it)"),
      integer("output", "series_interval", 100, 1, 1e12, "steps", "steps between rows of the observables series"),
      integer("output", "snapshot_interval", 0, 0, 1e12, "steps", "steps between snapshots (0: first and last frame only)"),
      integer("output", "checkpoint_interval", 200000, 1, 1e12, "steps", "steps between atomic commits of the file with a restart checkpoint"),
  };
}

std::string fmt_num(double v) {
  if (v >= 1e299) return "inf";
  if (v <= -1e299) return "-inf";
  return fmt::format("{:g}", v);
}

RunConfig from_table(const toml::table& t) {
  RunConfig c;
  auto r = [&](const char* s, const char* k) { return t[s][k].value<double>().value(); };
  auto i = [&](const char* s, const char* k) { return t[s][k].value<std::int64_t>().value(); };
  auto str = [&](const char* s, const char* k) { return t[s][k].value<std::string>().value(); };
  c.system.N = i("system", "N");
  c.system.phi = r("system", "phi");
  c.system.seed = i("system", "seed");
  c.system.initial = str("system", "initial");
  c.system.samples = i("system", "samples");
  c.system.sample = i("system", "sample");
  c.system.inertia_factor = r("system", "inertia_factor");
  c.contact.kn = r("contact", "kn");
  c.contact.kt = r("contact", "kt");
  c.contact.eta_n = r("contact", "eta_n");
  c.contact.eta_t = r("contact", "eta_t");
  c.contact.mu = r("contact", "mu");
  c.contact.normal_force = str("contact", "normal_force") == "clipped" ? NormalForce::clipped : NormalForce::unclipped;
  c.integrator.dt = r("integrator", "dt");
  c.integrator.skin = r("integrator", "skin");
  c.integrator.relax_tolerance = r("integrator", "relax_tolerance");
  c.integrator.relax_max_iterations = i("integrator", "relax_max_iterations");
  auto& p = c.protocol;
  p.kind = str("protocol", "kind");
  p.shear_rate = r("protocol", "shear_rate");
  p.strain = r("protocol", "strain");
  p.steps = i("protocol", "steps");
  p.warmup_strain = r("protocol", "warmup_strain");
  p.warmup_steps = i("protocol", "warmup_steps");
  p.strain_step = r("protocol", "strain_step");
  p.energy_threshold = r("protocol", "energy_threshold");
  p.qs_variant = str("protocol", "qs_variant");
  p.force_tolerance = r("protocol", "force_tolerance");
  p.relax = str("protocol", "relax");
  p.relax_max_steps = i("protocol", "relax_max_steps");
  p.target_stress = r("protocol", "target_stress");
  p.Q = r("protocol", "Q");
  p.initial_shear_rate = r("protocol", "initial_shear_rate");
  p.rate_max = r("protocol", "rate_max");
  p.rate_min = r("protocol", "rate_min");
  p.step_factor = r("protocol", "step_factor");
  p.wait_strain = r("protocol", "wait_strain");
  p.measure_strain = r("protocol", "measure_strain");
  c.output.file = str("output", "file");
  c.output.series_interval = i("output", "series_interval");
  c.output.snapshot_interval = i("output", "snapshot_interval");
  c.output.checkpoint_interval = i("output", "checkpoint_interval");
  return c;
}

[[noreturn]] void fail(const std::string& source, const std::string& msg) {
  throw ConfigError(source + ": " + msg);
}

// Validates one value against its spec and stores it (as the spec's type) in `out`.
void check_and_store(const KeySpec& spec, const toml::node& node, toml::table& out, const std::string& source) {
  const std::string key = spec.dotted();
  toml::table& sec = *out[spec.section].as_table();
  if (spec.type == KeyType::string) {
    auto v = node.value<std::string>();
    if (!node.is_string() || !v) fail(source, key + " must be a string");
    if (!spec.choices.empty() && std::find(spec.choices.begin(), spec.choices.end(), *v) == spec.choices.end())
      fail(source, fmt::format("{} = \"{}\" is not allowed (allowed: {})", key, *v, spec.range_text()));
    sec.insert_or_assign(spec.key, *v);
    return;
  }
  double x = 0;
  if (node.is_integer()) {
    x = double(*node.value<std::int64_t>());
  } else if (node.is_floating_point()) {
    x = *node.value<double>();
    if (spec.type == KeyType::integer) {
      if (x != std::floor(x)) fail(source, fmt::format("{} = {} must be an integer", key, x));
    }
  } else {
    fail(source, key + " must be a number");
  }
  if (!std::isfinite(x)) fail(source, key + " must be finite");
  const bool below = spec.min_open ? x <= spec.min : x < spec.min;
  const bool above = spec.max_open ? x >= spec.max : x > spec.max;
  if (below || above) fail(source, fmt::format("{} = {} is out of range (allowed: {}{})", key, fmt_num(x),
                                               spec.range_text(), spec.unit.empty() ? "" : " " + spec.unit));
  if (spec.type == KeyType::integer)
    sec.insert_or_assign(spec.key, node.is_integer() ? *node.value<std::int64_t>() : static_cast<std::int64_t>(x));
  else
    sec.insert_or_assign(spec.key, x);
}

// Valid UTF-8 (shortest forms, no surrogates, at most U+10FFFF) without control characters
// other than tab.
bool is_toml_text(const std::string& s) {
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      if ((c < 0x20 && c != '\t') || c == 0x7f) return false;
      ++i;
      continue;
    }
    const int n = c >= 0xf0 ? 3 : c >= 0xe0 ? 2 : c >= 0xc2 ? 1 : -1;
    if (n < 0 || c > 0xf4) return false;
    char32_t cp = c & (0x3f >> n);
    for (int k = 1; k <= n; ++k) {
      if (i + k >= s.size()) return false;
      const auto t = static_cast<unsigned char>(s[i + k]);
      if ((t & 0xc0) != 0x80) return false;
      cp = (cp << 6) | (t & 0x3f);
    }
    if ((n == 2 && cp < 0x800) || (n == 3 && (cp < 0x10000 || cp > 0x10ffff)) || (cp >= 0xd800 && cp <= 0xdfff))
      return false;
    i += std::size_t(n) + 1;
  }
  return true;
}

void apply_override(toml::table& doc, const std::string& assignment, const std::string& source) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos) fail(source, "--set needs section.key=value, got \"" + assignment + "\"");
  std::string key = assignment.substr(0, eq), value = assignment.substr(eq + 1);
  auto trim = [](std::string& s) {
    s.erase(0, s.find_first_not_of(" \t"));
    s.erase(s.find_last_not_of(" \t") + 1);
  };
  trim(key);
  trim(value);
  const KeySpec* spec = find_key(key);
  if (!spec) fail(source, "unknown key \"" + key + "\" in --set (see `granular config --defaults`)");
  // A bare word is taken as a string as it stands, so it must be what a TOML string can hold
  // (valid UTF-8, no control characters): otherwise the resolved config stored in the file
  // reads back as another string, and the run could never resume (found by fuzz_config).
  if (!is_toml_text(value)) fail(source, "--set " + key + ": the value is not UTF-8 text without control characters");
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    parsed = toml::table{};
    parsed.insert("v", value);  // a bare word: take it as a string
  }
  if (spec->type == KeyType::string && !parsed["v"].is_string()) {
    parsed = toml::table{};
    parsed.insert("v", value);
  }
  if (!doc.contains(spec->section)) doc.insert(spec->section, toml::table{});
  if (!doc[spec->section].is_table()) fail(source, "[" + spec->section + "] must be a table");
  doc[spec->section].as_table()->insert_or_assign(spec->key, *parsed["v"].node());
}

}  // namespace

std::string KeySpec::range_text() const {
  if (type == KeyType::string) {
    if (choices.empty()) return "any string";
    std::string s;
    for (const auto& c : choices) s += (s.empty() ? "" : ", ") + ("\"" + c + "\"");
    return s;
  }
  return fmt::format("{}{}, {}{}", min_open ? "(" : "[", fmt_num(min), fmt_num(max), max_open ? ")" : "]");
}

const std::vector<KeySpec>& config_keys() {
  static const std::vector<KeySpec> keys = make_keys();
  return keys;
}

const KeySpec* find_key(const std::string& dotted) {
  for (const auto& k : config_keys())
    if (k.dotted() == dotted) return &k;
  return nullptr;
}

double collision_time(const ContactParams& c, double mass) {
  const double w0sq = 2.0 * c.kn / mass;  // reduced mass m/2
  const double gamma = c.eta_n / mass;
  const double wsq = w0sq - gamma * gamma;
  const double w = wsq > 0.25 * w0sq ? std::sqrt(wsq) : std::sqrt(w0sq);
  return std::numbers::pi / w;
}

double max_time_step(const ContactParams& c, double mass, double inertia_factor) {
  // Explicit integration of a dashpot eta acting on an effective mass m_e is stable only for
  // dt < 2 m_e / eta. Normal: m_e = m/2. Tangential: the contact points also turn the disks,
  // 1/m_t = 2/m + 2 r^2/I = 2/m + 1/(2 f m) for I = f m sigma^2.
  const double m_normal = 0.5 * mass;
  const double m_tangential = 1.0 / (2.0 / mass + 1.0 / (2.0 * inertia_factor * mass));
  double t = collision_time(c, mass);
  if (c.kt > 0) t = std::min(t, std::numbers::pi * std::sqrt(m_tangential / c.kt));
  if (c.eta_n > 0) t = std::min(t, 2.0 * m_normal / c.eta_n);
  if (c.eta_t > 0) t = std::min(t, 2.0 * m_tangential / c.eta_t);
  return 0.2 * t;
}

RunConfig parse_config(const std::string& toml_text, const std::string& source,
                       const std::vector<std::string>& overrides) {
  toml::table doc;
  try {
    doc = toml::parse(toml_text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << e.description() << " (line " << e.source().begin.line << ", column " << e.source().begin.column << ")";
    fail(source, "invalid TOML: " + os.str());
  }
  for (const auto& o : overrides) apply_override(doc, o, source);

  std::set<std::string> sections;
  for (const auto& k : config_keys()) sections.insert(k.section);
  for (const auto& [name, node] : doc) {
    const std::string sec(name.str());
    if (!sections.count(sec)) fail(source, "unknown section [" + sec + "] (see `granular config --defaults`)");
    if (!node.is_table()) fail(source, "[" + sec + "] must be a table");
    for (const auto& [k, v] : *node.as_table()) {
      (void)v;
      if (!find_key(sec + "." + std::string(k.str())))
        fail(source, "unknown key \"" + sec + "." + std::string(k.str()) + "\" (see `granular config --defaults`)");
    }
  }
  toml::table resolved;
  for (const auto& s : sections) resolved.insert(s, toml::table{});
  for (const auto& spec : config_keys()) {
    const toml::node* node = doc[spec.section][spec.key].node();
    toml::table def;
    if (!node) {
      def = toml::parse("v = " + spec.default_toml);
      node = def["v"].node();
    }
    check_and_store(spec, *node, resolved, source);
  }
  RunConfig c = from_table(resolved);

  // Rules across keys.
  if (c.system.N % 4 != 0) fail(source, fmt::format("system.N = {} must be divisible by 4 (four species of N/4)", c.system.N));
  const double dt_max = max_time_step(c.contact, 1.0, c.system.inertia_factor);
  if (c.integrator.dt > dt_max)
    fail(source, fmt::format("integrator.dt = {} is too large for the contact stiffness and damping (allowed: (0, {:.4g}]: "
                             "0.2 of the shortest of the collision time {:.4g} and the dashpot times)",
                             c.integrator.dt, dt_max, collision_time(c.contact, 1.0)));
  if (c.system.initial != "random" && !std::filesystem::exists(c.system.initial))
    fail(source, "system.initial = \"" + c.system.initial + "\": file not found");
  if (c.protocol.rate_min > c.protocol.rate_max)
    fail(source, fmt::format("protocol.rate_min = {} must not exceed protocol.rate_max = {}", c.protocol.rate_min,
                             c.protocol.rate_max));
  if (c.protocol.kind == "sllod" && c.protocol.steps == 0 && c.protocol.shear_rate == 0.0)
    fail(source, "protocol.shear_rate = 0 needs protocol.steps > 0 (a strain is never reached)");
  std::ostringstream os;
  os << toml::toml_formatter(resolved, toml::toml_formatter::default_flags & ~toml::format_flags::indentation);
  c.resolved_toml = os.str();
  return c;
}

std::vector<std::string> config_differences(const std::string& resolved_a, const std::string& resolved_b) {
  // section.key -> printed value, for the two-level tables that parse_config resolves.
  auto flatten = [](const std::string& text) {
    std::map<std::string, std::string> out;
    const toml::table t = toml::parse(text);
    for (const auto& [section, node] : t) {
      if (const auto* tab = node.as_table()) {
        for (const auto& [key, value] : *tab) {
          std::ostringstream os;
          value.visit([&os](const auto& n) { os << n; });
          out[std::string(section.str()) + "." + std::string(key.str())] = os.str();
        }
      }
    }
    return out;
  };
  const auto a = flatten(resolved_a), b = flatten(resolved_b);
  std::set<std::string> keys;
  for (const auto& [k, v] : a) keys.insert(k);
  for (const auto& [k, v] : b) keys.insert(k);
  std::vector<std::string> diffs;
  for (const auto& k : keys) {
    const auto ia = a.find(k), ib = b.find(k);
    const std::string va = ia == a.end() ? "absent" : ia->second, vb = ib == b.end() ? "absent" : ib->second;
    if (va != vb) diffs.push_back(k + " = " + va + " vs " + vb);
  }
  return diffs;
}

RunConfig load_config(const std::string& path, const std::vector<std::string>& overrides) {
  if (path.empty()) return parse_config("", "defaults", overrides);
  if (!std::filesystem::exists(path)) throw ConfigError(path + ": config file not found");
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot read config file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_config(ss.str(), path, overrides);
}

std::string defaults_toml() {
  std::ostringstream os;
  os << "# granular run configuration: every key with its default, allowed range and unit.\n"
        "# Units: m = sigma_0 = k_n = 1 (Otsuki & Hayakawa, PRE 83, 051301 (2011)).\n";
  std::string section;
  for (const auto& k : config_keys()) {
    if (k.section != section) {
      section = k.section;
      os << "\n[" << section << "]\n";
    }
    os << "# " << k.doc << "\n#   allowed: " << k.range_text() << (k.unit.empty() ? "" : "; unit: " + k.unit) << "\n";
    os << k.key << " = " << k.default_toml << "\n";
  }
  return os.str();
}

}  // namespace granular
