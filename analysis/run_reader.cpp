#include "analysis/run_reader.hpp"

#include <cmath>
#include <stdexcept>
#include <fmt/format.h>
#include <toml++/toml.h>

#include "analysis/block_average.hpp"
#include "h5md.hpp"

namespace granular::analysis {

const char* name_of(Branch b) {
  switch (b) {
    case Branch::solid: return "solid";
    case Branch::liquid: return "liquid";
    case Branch::steady: return "steady";
  }
  return "?";
}

const char* name_of(Method m) {
  switch (m) {
    case Method::sllod: return "SL";
    case Method::quasistatic: return "QS";
    case Method::stress: return "SC";
    case Method::sweep: return "sweep";
  }
  return "?";
}

namespace {

std::runtime_error file_error(const std::string& path, const std::string& what) {
  return std::runtime_error(path + ": " + what);
}

std::optional<toml::table> config_of(const h5md::Reader& r) {
  try {
    return toml::parse(r.config_toml());
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

std::optional<double> warmup_strain(const h5md::Reader& r) {
  if (auto cfg = config_of(r))
    if (auto w = cfg->at_path("protocol.warmup_strain").value<double>()) return *w;
  return std::nullopt;
}

// Block average of observables/<name> over the measuring window (after the warm-up).
std::optional<BlockAverage> window_average(const h5md::Reader& r, const std::string& name,
                                           const ReadOptions& o) {
  if (!r.has_series(name)) return std::nullopt;
  auto s = r.series(name);
  std::size_t first = std::size_t(o.default_warmup_fraction * double(s.value.size()));
  auto w = warmup_strain(r);
  if (w && r.has_series("strain")) {
    auto strain = r.series("strain").value;
    first = 0;
    while (first < strain.size() && strain[first] < *w) ++first;
  }
  std::vector<double> window(s.value.begin() + long(std::min(first, s.value.size())), s.value.end());
  if (window.size() < 2) return std::nullopt;
  return block_average(window, o.min_blocks);
}

// Z is the coordination number of the network without rattlers (docs/MODEL.md 6): from the
// summary's Z_nonrattler_*, else the coordination_number_nonrattler series. A file with
// neither gets Z.error = 0, which the fits read as "no coordination number" (never the
// rattler-inclusive Z, which is not the isostatic count).
void fill_window(const h5md::Reader& r, const ReadOptions& o, Estimate& S, Estimate& P, Estimate& Z,
                 std::size_t& block_size) {
  auto sum = r.attrs("summary");
  if (sum.count("no_measuring_window") && sum["no_measuring_window"] != 0)
    throw file_error(r.path(), "no measuring window: the run is shorter than its warmup_strain");
  Z = {};
  if (!o.from_series && sum.count("S_mean") && sum.count("P_mean")) {
    S = {sum["S_mean"], sum.count("S_err") ? sum["S_err"] : 0.0};
    P = {sum["P_mean"], sum.count("P_err") ? sum["P_err"] : 0.0};
    if (sum.count("Z_nonrattler_mean")) Z = {sum["Z_nonrattler_mean"], sum.count("Z_nonrattler_err") ? sum["Z_nonrattler_err"] : 0.0};
    else if (auto z = window_average(r, "coordination_number_nonrattler", o)) Z = {z->mean, z->error};
    block_size = sum.count("block_size") ? std::size_t(sum["block_size"]) : 0;
    return;
  }
  auto s = window_average(r, "shear_stress", o);
  auto p = window_average(r, "pressure", o);
  if (!s || !p) throw file_error(r.path(), "no summary and no shear_stress/pressure series to average");
  S = {s->mean, s->error};
  P = {p->mean, p->error};
  block_size = s->block_size;
  if (auto z = window_average(r, "coordination_number_nonrattler", o)) Z = {z->mean, z->error};
}

std::optional<std::string> run_string_if(const h5md::Reader& r, const std::string& key) {
  auto strings = r.string_attrs("parameters/run");
  auto it = strings.find(key);
  if (it == strings.end()) return std::nullopt;
  return it->second;
}

// Block average of observables/<name> over the rows with strain in [begin, end].
std::optional<BlockAverage> strain_window_average(const h5md::Reader& r, const std::string& name,
                                                  const std::vector<double>& strain, double begin, double end,
                                                  const ReadOptions& o) {
  if (!r.has_series(name)) return std::nullopt;
  auto v = r.series(name).value;
  std::vector<double> window;
  for (std::size_t i = 0; i < v.size() && i < strain.size(); ++i)
    if (strain[i] >= begin && strain[i] <= end) window.push_back(v[i]);
  if (window.size() < 2) return std::nullopt;
  return block_average(window, o.min_blocks);
}

void read_sweep(const h5md::Reader& r, RunData& out, const ReadOptions& o) {
  if (!r.has_table("sweep")) throw file_error(r.path(), "protocol sweep but no /sweep table");
  auto t = r.table("sweep");
  for (const char* col : {"branch", "shear_rate", "S", "P"})
    if (!t.columns.count(col)) throw file_error(r.path(), std::string("sweep table lacks column ") + col);
  auto col = [&](const char* name, std::size_t i) {
    auto it = t.columns.find(name);
    return it == t.columns.end() ? 0.0 : it->second.at(i);
  };
  std::vector<double> strain;
  for (std::size_t i = 0; i < t.columns["branch"].size(); ++i) {
    StatePoint p;
    p.mu = out.mu, p.phi = out.phi, p.N = out.N;
    p.method = Method::sweep;
    p.branch = col("branch", i) == 0 ? Branch::solid : Branch::liquid;
    p.rate = col("shear_rate", i);
    p.S = {col("S", i), col("S_err", i)};
    p.P = {col("P", i), col("P_err", i)};
    // Z without rattlers (docs/MODEL.md 6): the table's Z counts rattlers, so a table column
    // Z_nonrattler or the row's window of the series; else no Z (error 0).
    if (t.columns.count("Z_nonrattler")) p.Z = {col("Z_nonrattler", i), col("Z_nonrattler_err", i)};
    else if (r.has_series("coordination_number_nonrattler") && r.has_series("strain") && t.columns.count("strain_begin") &&
             t.columns.count("strain_end")) {
      if (strain.empty()) strain = r.series("strain").value;
      if (auto z = strain_window_average(r, "coordination_number_nonrattler", strain, col("strain_begin", i), col("strain_end", i), o))
        p.Z = {z->mean, z->error};
    }
    p.block_size = std::size_t(col("block_size", i));
    if (o.from_series) {  // the row's own window, block-averaged here
      if (!r.has_series("strain") || !t.columns.count("strain_begin") || !t.columns.count("strain_end"))
        throw file_error(r.path(), "from-series needs observables/strain and sweep strain_begin/strain_end");
      if (strain.empty()) strain = r.series("strain").value;
      const double b = col("strain_begin", i), e = col("strain_end", i);
      auto s = strain_window_average(r, "shear_stress", strain, b, e, o);
      auto pr = strain_window_average(r, "pressure", strain, b, e, o);
      if (!s || !pr) throw file_error(r.path(), fmt::format("sweep row {}: fewer than 2 series rows in its window", i));
      p.S = {s->mean, s->error}, p.P = {pr->mean, pr->error}, p.block_size = s->block_size;
      if (auto z = strain_window_average(r, "coordination_number_nonrattler", strain, b, e, o)) p.Z = {z->mean, z->error};
    }
    p.file = out.path;
    out.points.push_back(p);
  }
}

}  // namespace

RunData read_run(const std::string& path, const ReadOptions& options) {
  h5md::Reader r(path);
  RunData out;
  out.path = path;
  for (const char* key : {"mu", "phi", "N"})
    if (!r.run_number_if(key)) throw file_error(path, std::string("parameters/run lacks ") + key);
  out.mu = r.run_number("mu");
  out.phi = r.run_number("phi");
  out.N = r.run_number("N");
  auto protocol = run_string_if(r, "protocol");
  if (!protocol) throw file_error(path, "parameters/run lacks protocol");
  out.protocol = *protocol;

  if (out.protocol == "sweep") {
    read_sweep(r, out, options);
    return out;
  }
  if (out.protocol == "quasistatic") {
    QsSample q;
    q.mu = out.mu, q.phi = out.phi, q.N = out.N;
    q.sample = r.run_number_if("sample").value_or(0);
    std::size_t bs = 0;
    fill_window(r, options, q.S, q.P, q.Z, bs);
    q.file = path;
    out.qs = q;
    return out;
  }
  if (out.protocol != "sllod" && out.protocol != "stress")
    throw file_error(path, "unknown protocol '" + out.protocol + "'");
  StatePoint p;
  p.mu = out.mu, p.phi = out.phi, p.N = out.N;
  p.method = out.protocol == "sllod" ? Method::sllod : Method::stress;
  p.rate = r.run_number_if("shear_rate").value_or(0);
  if (p.method == Method::stress) {  // the rate is an outcome under stress control
    if (auto g = window_average(r, "shear_rate", options)) p.rate = g->mean;
  }
  // The branch, when the user knows it: the config's protocol.branch (or parameters/run@branch).
  std::optional<std::string> branch = run_string_if(r, "branch");
  if (auto cfg = config_of(r))
    if (auto b = cfg->at_path("protocol.branch").value<std::string>()) branch = *b;
  if (branch) {
    if (*branch == "solid") p.branch = Branch::solid;
    else if (*branch == "liquid") p.branch = Branch::liquid;
  }
  fill_window(r, options, p.S, p.P, p.Z, p.block_size);
  p.file = path;
  out.points.push_back(p);
  return out;
}

}  // namespace granular::analysis
