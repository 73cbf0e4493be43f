#include "farm/plan.hpp"

#include "sim/protocol/sweep.hpp"

#include <toml++/toml.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

namespace granular::farm {
namespace {

[[noreturn]] void fail(const std::string& source, const std::string& msg) { throw PlanError(source + ": " + msg); }

// Keys the farm sets itself: one file per run, one sample per run.
const std::set<std::string> kFarmKeys = {"system.samples", "system.sample", "output.file"};

// A TOML literal for one value of the plan (what `--set key=value` takes).
std::string literal(const toml::node& v, const std::string& where) {
  if (auto i = v.value_exact<std::int64_t>()) return std::to_string(*i);
  if (v.is_floating_point()) return fmt::format("{}", *v.value<double>());
  if (auto s = v.value_exact<std::string>()) {
    std::ostringstream os;
    os << toml::toml_formatter(toml::value<std::string>(*s));
    return os.str();
  }
  fail(where, "values must be numbers or strings");
}

// Rounds away the last-bit noise of start + i step (0.8 + 0.02 = 0.8200000000000001).
double tidy(double x) { return std::stod(fmt::format("{:.12g}", x)); }

std::vector<std::string> values_of(const std::string& key, const toml::node& node, const std::string& source) {
  const std::string where = fmt::format("{}: [grid] \"{}\"", source, key);
  const KeySpec* spec = find_key(key);
  std::vector<std::string> out;
  if (const toml::array* a = node.as_array()) {
    if (a->empty()) throw PlanError(where + " is an empty list: nothing to run");
    for (const auto& v : *a) out.push_back(literal(v, where));
    return out;
  }
  if (const toml::table* t = node.as_table()) {
    for (const auto& [k, v] : *t) {
      (void)v;
      const std::string ks(k.str());
      if (ks != "start" && ks != "stop" && ks != "step" && ks != "factor")
        throw PlanError(where + ": unknown range field \"" + ks + "\" (allowed: start, stop, step or factor)");
    }
    auto num = [&](const char* f) -> std::optional<double> {
      if (!(*t)[f]) return std::nullopt;
      auto x = (*t)[f].value<double>();
      if (!x) throw PlanError(where + ": range field " + f + " must be a number");
      return x;
    };
    const auto start = num("start"), stop = num("stop"), step = num("step"), factor = num("factor");
    if (!start || !stop || (!step == !factor))
      throw PlanError(where + ": a range needs start, stop and one of step or factor");
    return range_values(*start, *stop, step ? *step : *factor, bool(factor),
                        spec && spec->type == KeyType::integer, where);
  }
  return {literal(node, where)};  // a single value
}

// Flattens [grid] into dotted keys: "contact.mu" = [...] and contact.mu = [...] (a nested
// table in TOML) mean the same. A table with range fields is a value, not a section.
void flatten(const toml::table& t, const std::string& prefix, const std::string& source,
             std::vector<std::pair<std::string, const toml::node*>>& out) {
  for (const auto& [k, v] : t) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    const toml::table* sub = v.as_table();
    if (sub && !sub->contains("start") && !sub->contains("stop") && !find_key(key))
      flatten(*sub, key, source, out);
    else
      out.emplace_back(key, &v);
  }
}

void check_key(const std::string& key, const std::string& where) {
  if (!find_key(key)) throw PlanError(where + ": unknown key \"" + key + "\" (see `granular config --defaults`)");
  if (kFarmKeys.count(key))
    throw PlanError(where + ": \"" + key + "\" is set by the farm (samples = K at the top of the plan; "
                    "file names come from the parameters)");
}

// File-name text of a value: letters, digits and . + - only.
std::string name_text(std::string v) {
  if (v.size() >= 2 && v.front() == '"') v = v.substr(1, v.size() - 2);
  for (char& c : v)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '+' && c != '-') c = '_';
  return v;
}

std::string read_file(const std::string& path, const char* what) {
  std::ifstream in(path);
  if (!in) throw PlanError(path + ": cannot read " + what);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

std::vector<std::string> range_values(double start, double stop, double step, bool geometric, bool integer,
                                      const std::string& where) {
  double count_real = 0;
  if (geometric) {
    if (!(start > 0 && stop > 0)) throw PlanError(where + ": a geometric range needs start > 0 and stop > 0");
    if (!(step > 0) || step == 1.0) throw PlanError(where + ": factor must be > 0 and not 1");
    count_real = std::log(stop / start) / std::log(step);
  } else {
    if (step == 0.0) throw PlanError(where + ": step = 0 never reaches stop");
    count_real = (stop - start) / step;
  }
  if (!std::isfinite(count_real) || count_real < -1e-9)
    throw PlanError(fmt::format("{}: empty range (start = {}, stop = {}, {} = {} moves away from stop)", where,
                                start, stop, geometric ? "factor" : "step", step));
  const auto n = static_cast<std::int64_t>(std::floor(count_real + 1e-9)) + 1;
  if (n > 100000) throw PlanError(fmt::format("{}: range has {} values (more than 100000)", where, n));
  std::vector<std::string> out;
  for (std::int64_t i = 0; i < n; ++i) {
    const double x = tidy(geometric ? start * std::pow(step, double(i)) : start + double(i) * step);
    if (integer) {
      if (x != std::floor(x)) throw PlanError(fmt::format("{}: value {} of an integer key is not an integer", where, x));
      out.push_back(std::to_string(static_cast<std::int64_t>(x)));
    } else {
      out.push_back(fmt::format("{}", x));
    }
  }
  return out;
}

Plan parse_plan(const std::string& text, const std::string& source, const std::string& base_dir) {
  namespace fs = std::filesystem;
  toml::table doc;
  try {
    doc = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << e.description() << " (line " << e.source().begin.line << ")";
    fail(source, "invalid TOML: " + os.str());
  }
  for (const auto& [k, v] : doc) {
    (void)v;
    const std::string ks(k.str());
    if (ks != "base" && ks != "samples" && ks != "grid" && ks != "set" && ks != "cost")
      fail(source, "unknown plan key \"" + ks + "\" (allowed: base, samples, [grid], [set], [cost])");
  }
  Plan plan;
  auto base = doc["base"].value<std::string>();
  if (!base) fail(source, "base = \"CONFIG.toml\" is required (the config every run starts from)");
  fs::path bp(*base);
  if (bp.is_relative() && !base_dir.empty()) bp = fs::path(base_dir) / bp;
  if (!fs::exists(bp)) fail(source, "base config " + bp.string() + " not found");
  plan.base = fs::absolute(bp).lexically_normal().string();

  if (doc.contains("samples")) {
    auto s = doc["samples"].value_exact<std::int64_t>();
    if (!s || *s < 1 || *s > 1000000) fail(source, "samples must be an integer in [1, 1000000]");
    plan.samples = *s;
  }
  if (doc.contains("grid")) {
    const toml::table* g = doc["grid"].as_table();
    if (!g) fail(source, "grid must be a table of \"section.key\" = [values]");
    std::vector<std::pair<std::string, const toml::node*>> keys;
    flatten(*g, "", source, keys);
    for (const auto& [key, node] : keys) {
      check_key(key, source + ": [grid]");
      plan.grid.emplace_back(key, values_of(key, *node, source));
    }
  }
  if (doc.contains("set")) {
    const toml::table* s = doc["set"].as_table();
    if (!s) fail(source, "set must be a table of \"section.key\" = value");
    std::vector<std::pair<std::string, const toml::node*>> keys;
    flatten(*s, "", source, keys);
    for (const auto& [key, node] : keys) {
      check_key(key, source + ": [set]");
      for (const auto& [gk, gv] : plan.grid) {
        (void)gv;
        if (gk == key) fail(source, "\"" + key + "\" is both in [grid] and in [set]");
      }
      plan.set.push_back(key + "=" + literal(*node, source + ": [set] \"" + key + "\""));
    }
  }
  if (doc.contains("cost")) {
    const toml::table* c = doc["cost"].as_table();
    if (!c) fail(source, "cost must be a table");
    for (const auto& [k, v] : *c) {
      const std::string ks(k.str());
      auto x = v.value<double>();
      if (!x || !(*x > 0)) fail(source, "[cost] " + ks + " must be a positive number");
      if (ks == "particle_steps_per_second") plan.cost.particle_steps_per_second = *x;
      else if (ks == "quasistatic_relax_steps") plan.cost.quasistatic_relax_steps = *x;
      else fail(source, "unknown key [cost] " + ks + " (allowed: particle_steps_per_second, quasistatic_relax_steps)");
    }
  }

  // Short names (the part after the dot) unless two grid keys share one.
  std::map<std::string, int> uses;
  for (const auto& [key, v] : plan.grid) ++uses[key.substr(key.find('.') + 1)];
  auto short_name = [&](const std::string& key) {
    const std::string s = key.substr(key.find('.') + 1);
    return uses[s] > 1 ? name_text(key) : s;
  };

  // The product, first key slowest; then the samples of each point.
  const std::string base_text = read_file(plan.base, "base config");
  std::size_t points = 1;
  for (const auto& [k, v] : plan.grid) points *= v.size();
  if (points * std::size_t(plan.samples) > 1000000) fail(source, "plan expands to more than 10^6 runs");
  std::set<std::string> names;
  for (std::size_t p = 0; p < points; ++p) {
    std::vector<std::pair<std::string, std::string>> params;
    std::size_t rest = p;
    for (std::size_t g = plan.grid.size(); g-- > 0;) {
      const auto& vals = plan.grid[g].second;
      params.emplace(params.begin(), plan.grid[g].first, vals[rest % vals.size()]);
      rest /= vals.size();
    }
    std::vector<std::string> point = plan.set;
    std::string stem;
    for (const auto& [k, v] : params) {
      point.push_back(k + "=" + v);
      stem += (stem.empty() ? "" : "_") + short_name(k) + "-" + name_text(v);
    }
    if (stem.empty()) stem = "run";
    RunConfig at_point;
    try {
      at_point = parse_config(base_text, plan.base, point);
    } catch (const ConfigError& e) {
      fail(source, fmt::format("grid point {} ({}): {}", p, stem, e.what()));
    }
    for (std::int64_t k = 0; k < plan.samples; ++k) {
      PlanRun run;
      run.index = plan.runs.size();
      run.params = params;
      run.sample = k;
      run.name = fmt::format("{}_s{}", stem, k);
      run.overrides = point;
      run.overrides.push_back("system.samples=1");
      run.overrides.push_back(fmt::format("system.sample={}", k));
      run.overrides.push_back(fmt::format("system.seed={}", at_point.system.seed + k));
      try {
        run.config = parse_config(base_text, plan.base, run.overrides);
      } catch (const ConfigError& e) {
        fail(source, fmt::format("run {}: {}", run.name, e.what()));
      }
      // What `granular run` refuses before writing a file, refused here before any run.
      if (run.config.protocol.kind == "sweep") try {
          const auto& q = run.config.protocol;
          (void)sweep_points(q.rate_max, q.rate_min, q.step_factor);
        } catch (const std::exception& e) {
          fail(source, fmt::format("run {}: {}", run.name, e.what()));
        }
      if (!names.insert(run.name).second)
        fail(source, "two runs would share the file " + run.file() + " (a value listed twice?)");
      plan.runs.push_back(std::move(run));
    }
  }
  return plan;
}

Plan load_plan(const std::string& path) {
  namespace fs = std::filesystem;
  if (!fs::exists(path)) throw PlanError(path + ": plan file not found");
  Plan plan = parse_plan(read_file(path, "plan"), path, fs::absolute(path).parent_path().string());
  plan.path = fs::absolute(path).lexically_normal().string();
  return plan;
}

}  // namespace granular::farm
