// Run files written exactly as the simulator writes them (h5md::Writer, docs/FORMAT.md), for
// the reader and `granular fit` tests.
#pragma once
#include <unistd.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "h5md.hpp"

namespace granular::analysis::synth {

inline h5md::FileHeader run_header(double mu, double phi, const std::string& protocol, double rate, double sample = 0,
                                   std::vector<h5md::SeriesSpec> series = {}, std::string config = "") {
  h5md::FileHeader h;
  h.config_toml = config.empty() ? "[protocol]\nwarmup_strain = 1.0\n" : config;
  h.provenance = {{"version", "test"}};
  h.run_numbers = {{"N", 1000}, {"phi", phi}, {"mu", mu}, {"seed", 1}, {"sample", sample}, {"shear_rate", rate}};
  h.run_strings = {{"protocol", protocol}, {"normal_force", "linear"}};
  h.box_length = 10;
  h.particles = {{1.0, 1.4}, {1.0, 1.0}, {0, 1}, {0, 1}};
  h.series = std::move(series);
  return h;
}

// A file with only a `summary` (SL, SC, QS runs).
inline void write_summary_run(const std::string& path, const h5md::FileHeader& h, const std::map<std::string, double>& summary) {
  h5md::Writer w(path, h);
  w.set_attrs("summary", summary);
  w.commit();
}

inline std::map<std::string, double> summary(double S, double S_err, double P, double P_err, double Z = 0, double Z_err = 0) {
  // Z planted as the coordination number without rattlers (what the fits read, docs/MODEL.md 6);
  // Z_mean, which counts rattlers, gets a different value that no fit may use.
  return {{"S_mean", S}, {"S_err", S_err}, {"P_mean", P}, {"P_err", P_err}, {"Z_mean", Z + 0.7}, {"Z_err", Z_err},
          {"Z_nonrattler_mean", Z}, {"Z_nonrattler_err", Z_err},
          {"T_mean", 0}, {"T_err", 0}, {"block_size", 16}, {"completed", 1}};
}

struct SweepRow {
  int branch;  // 0 decreasing (solid), 1 increasing (liquid)
  double rate, S, S_err, P, P_err, Z, Z_err;
};

inline void write_sweep_run(const std::string& path, const h5md::FileHeader& h, const std::vector<SweepRow>& rows) {
  h5md::Table t;
  auto& c = t.columns;
  int k = 0;
  for (const auto& r : rows) {
    c["branch"].push_back(r.branch), c["index"].push_back(k++), c["shear_rate"].push_back(r.rate);
    c["S"].push_back(r.S), c["S_err"].push_back(r.S_err), c["P"].push_back(r.P), c["P_err"].push_back(r.P_err);
    c["Z"].push_back(r.Z + 0.7), c["Z_err"].push_back(r.Z_err), c["T"].push_back(0), c["T_err"].push_back(0);  // with rattlers
    c["Z_nonrattler"].push_back(r.Z), c["Z_nonrattler_err"].push_back(r.Z_err);
    c["strain_begin"].push_back(0), c["strain_end"].push_back(1), c["frame"].push_back(0), c["block_size"].push_back(8);
  }
  h5md::Writer w(path, h);
  w.set_table("sweep", t);
  w.commit();
}

// A new empty directory, private to this process (ctest runs tests in parallel processes).
inline std::string fresh_dir(const std::string& name) {
  auto d = std::filesystem::path(::testing::TempDir()) / (name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d.string();
}

}  // namespace granular::analysis::synth
