#include "sim/protocol/sweep.hpp"

#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

namespace granular {
namespace {

const char* const kColumns[] = {"branch", "index", "shear_rate", "S", "S_err", "P", "P_err", "Z", "Z_err",
                                "T", "T_err", "strain_begin", "strain_end", "frame", "block_size"};

std::string row_key(std::size_t row, const char* column) { return fmt::format("sweep_row{:04d}_{}", row, column); }

// The table lives in the protocol state (so a resumed run has the finished rates exactly)
// and is copied into the file's `sweep` group at every end of a window.
h5md::Table table_from_state(const std::map<std::string, double>& st, std::size_t rows) {
  h5md::Table t;
  for (const char* c : kColumns) {
    auto& col = t.columns[c];
    for (std::size_t r = 0; r < rows; ++r) col.push_back(st.at(row_key(r, c)));
  }
  const char* stress = "k_n/sigma_0";
  t.units = {{"branch", "1"},         {"index", "1"},           {"shear_rate", "sqrt(k_n/m)"},
             {"S", stress},           {"S_err", stress},        {"P", stress},
             {"P_err", stress},       {"Z", "1"},               {"Z_err", "1"},
             {"T", "k_n sigma_0^2"},  {"T_err", "k_n sigma_0^2"}, {"strain_begin", "1"},
             {"strain_end", "1"},     {"frame", "1"},           {"block_size", "rows"}};
  return t;
}

std::int64_t steps_for(double strain, double rate, double dt) {
  return static_cast<std::int64_t>(std::llround(strain / (rate * dt)));
}

}  // namespace

std::vector<SweepPoint> sweep_points(double rate_max, double rate_min, double a) {
  const double ns_real = std::log(rate_max / rate_min) / std::log(a);
  const auto ns = static_cast<int>(std::llround(ns_real));
  if (std::fabs(ns_real - ns) > 1e-6)
    throw std::runtime_error(fmt::format("sweep: rate_max/rate_min = {:g} is not a whole power of step_factor = {:g} "
                                         "(N_s = {:.6g}); adjust rate_min", rate_max / rate_min, a, ns_real));
  std::vector<SweepPoint> pts;
  for (int k = 0; k <= ns; ++k) pts.push_back({0, k, rate_max * std::pow(a, -k)});
  for (int k = ns; k >= 0; --k) pts.push_back({1, k, rate_max * std::pow(a, -k)});
  return pts;
}

int run_sweep(RunDriver& d) {
  const auto& p = d.config().protocol;
  const double dt = d.config().integrator.dt;
  Simulation& sim = d.sim();
  const auto pts = sweep_points(p.rate_max, p.rate_min, p.step_factor);
  const std::size_t m = pts.size();
  auto& st = d.protocol_state;
  // Progress: the point being run, the step at which it began, the strain at the start of its
  // window, and the step at which the sweep began (for the progress fraction).
  if (!st.count("sweep_point")) {
    st["sweep_point"] = 0;
    st["sweep_point_begin_step"] = double(sim.step);
    st["sweep_begin_step"] = double(sim.step);
    st["sweep_window_strain_begin"] = sim.strain;
  }
  std::int64_t total_steps = 0;
  for (const auto& pt : pts) total_steps += steps_for(p.wait_strain + p.measure_strain, pt.shear_rate, dt);
  const auto sweep_begin = static_cast<std::int64_t>(st["sweep_begin_step"]);
  SummaryStats last{};
  for (auto pos = static_cast<std::size_t>(st["sweep_point"]); pos < m; pos = static_cast<std::size_t>(st["sweep_point"])) {
    const SweepPoint& pt = pts[pos];
    const auto begin = static_cast<std::int64_t>(st["sweep_point_begin_step"]);
    const std::int64_t window_begin = begin + steps_for(p.wait_strain, pt.shear_rate, dt);
    const std::int64_t window_end = window_begin + steps_for(p.measure_strain, pt.shear_rate, dt);
    if (sim.step == window_begin) st["sweep_window_strain_begin"] = sim.strain;
    const std::string label = fmt::format("sweep rate {} of {} ({}, rate {:.3g})", pos + 1, m,
                                          pt.branch == 0 ? "decreasing" : "increasing", pt.shear_rate);
    while (sim.step < window_end) {
      const std::int64_t run = d.steps_to_next_event(sim.step < window_begin ? window_begin : window_end);
      const bool observe = d.observe_due(sim.step + run);
      sim.sllod_steps(pt.shear_rate, run, observe);
      if (observe) {
        sim.check_stability();
        d.record(measure(sim));
      }
      if (sim.step == window_begin) st["sweep_window_strain_begin"] = sim.strain;
      d.set_progress(double(sim.step - sweep_begin) / double(total_steps), label);
      if (d.end_of_step()) return kExitInterrupted;
    }
    // The window's rows are those recorded after its first step.
    last = d.summarize(-1e300, window_begin + 1);
    // The snapshot closing the window: a new frame unless one was just taken at this step.
    const double frame = d.last_frame_step() == sim.step ? double(d.frame_count()) - 1 : double(d.frame_count());
    const double row[] = {double(pt.branch), double(pt.index), pt.shear_rate, last.S_mean, last.S_err,
                          last.P_mean, last.P_err, last.Z_mean, last.Z_err, last.T_mean, last.T_err,
                          st["sweep_window_strain_begin"], sim.strain, frame, double(last.block_size)};
    for (std::size_t c = 0; c < std::size(kColumns); ++c) st[row_key(pos, kColumns[c])] = row[c];
    st["sweep_point"] = double(pos + 1);
    st["sweep_last_window_begin_step"] = double(window_begin);
    st["sweep_point_begin_step"] = double(sim.step);
    st["sweep_window_strain_begin"] = sim.strain;
    d.writer().set_table("sweep", table_from_state(st, pos + 1));
    d.snapshot_now();
    if (!d.options().quiet)
      fmt::print(stderr, "\r{}: S = {:.4g} +- {:.2g}, P = {:.4g}, Z = {:.4g} over strain [{:.4g}, {:.4g}]\n", label,
                 last.S_mean, last.S_err, last.P_mean, last.Z_mean, row[11], row[12]);
  }
  // A run resumed after its last window: the summary is still that window's.
  if (last.rows == 0 && st.count("sweep_last_window_begin_step"))
    last = d.summarize(-1e300, static_cast<std::int64_t>(st["sweep_last_window_begin_step"]) + 1);
  // On a resumed, already finished sweep the table must still be in the file.
  d.writer().set_table("sweep", table_from_state(st, m));
  d.finish(last, {{"sweep_points", double(m)}, {"sweep_N_s", double(m / 2 - 1)}});
  d.print_summary(last);
  return 0;
}

}  // namespace granular
