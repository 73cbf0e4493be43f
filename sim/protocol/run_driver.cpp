#include "sim/protocol/run_driver.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fmt/format.h>
#include <stdexcept>

#include "sim/core/provenance.hpp"
#include "sim/observe/block_average.hpp"
#include "sim/output/state_io.hpp"

namespace granular {
namespace {
std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int) { g_stop.store(true); }
}  // namespace

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  // The flag is read between steps; a system call the signal lands in (the copy of a commit,
  // an fsync) is restarted rather than failing with EINTR, which would end the run in an error.
  sa.sa_flags = SA_RESTART;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  // A closed terminal or ssh session (SIGHUP) checkpoints too, unless nohup ignores it.
  struct sigaction hup {};
  sigaction(SIGHUP, nullptr, &hup);
  if (hup.sa_handler != SIG_IGN) sigaction(SIGHUP, &sa, nullptr);
  // A file-size limit (ulimit -f) must make writes fail with a message, not kill the run.
  signal(SIGXFSZ, SIG_IGN);
}

bool stop_requested() { return g_stop.load(); }

RunDriver::RunDriver(RunConfig config, RunOptions options)
    : config_(std::move(config)), options_(std::move(options)) {
  if (options_.output.empty()) options_.output = config_.output.file;
  tty_ = !options_.quiet && isatty(STDERR_FILENO);
}

std::size_t RunDriver::column(const std::string& name) const {
  const auto& specs = series_specs();
  for (std::size_t c = 0; c < specs.size(); ++c)
    if (specs[c].name == name) return c;
  throw std::logic_error("no series column " + name);
}

bool RunDriver::prepare() {
  namespace fs = std::filesystem;
  const std::string& out = options_.output;
  const fs::path parent = fs::path(out).parent_path();
  if (!parent.empty() && !fs::is_directory(parent))
    throw std::runtime_error(out + ": output directory " + parent.string() + " does not exist");
  if (fs::exists(out) && !options_.overwrite) {
    std::unique_ptr<h5md::Reader> r;
    try {
      r = std::make_unique<h5md::Reader>(out);
    } catch (const std::exception& e) {
      throw std::runtime_error(std::string(e.what()) + " (the output exists but is not a resumable run: "
                               "remove it or pass --overwrite)");
    }
    // A file is resumable only if it was written with the same config.
    RunConfig stored = parse_config(r->config_toml(), out + ":/parameters/config");
    if (stored.resolved_toml != config_.resolved_toml) {
      // Name what differs: a changed default of a newer granular reads the same as a user's edit.
      std::string what;
      for (const auto& d : config_differences(config_.resolved_toml, stored.resolved_toml))
        what += (what.empty() ? "" : "; ") + d;
      throw std::runtime_error(out + ": exists and was written with a different config (this run's vs the "
                               "file's: " + what + "; a file of an earlier granular whose defaults changed "
                               "differs too). Use another -o, or --overwrite to replace it; the file still "
                               "reads (fit, render, export)");
    }
    auto summary = r->attrs("summary");
    if (summary.count("completed") && summary.at("completed") == 1.0) {
      // A kill after the last commit leaves the spare beside the finished file (docs/FORMAT.md).
      h5md::remove_spare(out);
      return false;
    }
    if (!r->has_checkpoint()) throw std::runtime_error(out + ": /checkpoint missing, cannot resume (use --overwrite)");
    sim_ = std::make_unique<Simulation>(restore_checkpoint(r->checkpoint(), config_, r->box_length(), protocol_state));
    sim_->params().threads = options_.threads;
    // Rows already committed are part of the summary.
    std::vector<h5md::Series> cols;
    for (const auto& spec : series_specs()) cols.push_back(r->series(spec.name));
    const std::size_t nrows = cols.empty() ? 0 : cols[0].value.size();
    for (std::size_t k = 0; k < nrows; ++k) {
      Row row{cols[0].step[k], cols[0].time[k], {}};
      for (const auto& c : cols) row.values.push_back(c.value.at(k));
      rows_.push_back(std::move(row));
      // The energy balance is a function of the committed rows: evaluated row by row as the
      // uninterrupted run did (up to its warning), a resume with no row left to record (a
      // kill after the final checkpoint) reports the same residual.
      check_energy_balance();
    }
    last_frame_step_ = r->frame_count() ? r->frame(-1).step : -1;
    frame_count_ = r->frame_count();
    r.reset();
    writer_ = std::make_unique<h5md::Writer>(out);
    resumed_ = true;
    if (!options_.quiet)
      fmt::print(stderr, "granular: resuming {} from step {} (strain {:.4g})\n", out, sim_->step, sim_->strain);
  } else {
    if (config_.system.initial == "random") {
      std::int64_t iters = 0;
      sim_ = std::make_unique<Simulation>(simulation_from_seed(config_, &iters));
      if (!options_.quiet) fmt::print(stderr, "granular: random state relaxed in {} FIRE iterations\n", iters);
    } else {
      sim_ = std::make_unique<Simulation>(simulation_from_file(config_.system.initial, config_));
    }
    sim_->params().threads = options_.threads;
    sim_->refresh_forces(sim_->shear_rate, true);
    writer_ = std::make_unique<h5md::Writer>(out, make_header(config_, *sim_, provenance(options_.command_line, options_.threads)));
    record(measure(*sim_));
    commit_checkpoint(true);
  }
  start_step_ = sim_->step;
  start_time_ = last_progress_ = std::chrono::steady_clock::now();
  return true;
}

void RunDriver::record(const Observables& o) {
  Row row{sim_->step, sim_->time, series_row(o, *sim_)};
  writer_->add_series(row.step, row.time, row.values);
  rows_.push_back(std::move(row));
  check_energy_balance();
}

// Energy balance of the sheared run since its first row: the shear work must equal the
// dissipation plus the change of stored energy. With the first-order dashpot integration the
// residual is 0.5-3% at the default dt and grows with dt; above 10% (after the start-up
// transient of the first 50 rows) the time step is too large.
void RunDriver::check_energy_balance() {
  if (energy_warned_ || rows_.size() < 50 || !sim_->track_energy) return;
  const std::size_t w = column("shear_work"), d = column("dissipated_energy"), k = column("kinetic_energy"),
                    r = column("rotational_energy"), e = column("elastic_energy");
  const auto& a = rows_.front().values;
  const auto& b = rows_.back().values;
  const double work = b[w] - a[w], diss = b[d] - a[d];
  const double stored = (b[k] + b[r] + b[e]) - (a[k] + a[r] + a[e]);
  const double scale = std::max(std::fabs(work), std::fabs(diss));
  if (scale <= 0) return;
  energy_imbalance_ = (work - diss - stored) / scale;
  if (std::fabs(energy_imbalance_) > 0.10) {
    energy_warned_ = true;
    fmt::print(stderr, "\ngranular: warning: energy balance broken at step {}: shear work {:.4g}, dissipated {:.4g}, "
               "stored change {:.4g} (residual {:.1f}%); reduce integrator.dt\n",
               sim_->step, work, diss, stored, 100.0 * energy_imbalance_);
  }
}

void RunDriver::add_snapshot() {
  if (last_frame_step_ == sim_->step) return;
  writer_->add_frame(make_frame(*sim_));
  last_frame_step_ = sim_->step;
  ++frame_count_;
}

void RunDriver::commit_checkpoint(bool with_frame) {
  if (with_frame) add_snapshot();
  writer_->set_checkpoint(make_checkpoint(*sim_, protocol_state));
  writer_->commit();
}

void RunDriver::snapshot_now() { commit_checkpoint(true); }

std::int64_t RunDriver::steps_to_next_event(std::int64_t until) const {
  const std::int64_t step = sim_->step;
  const auto& o = config_.output;
  auto next_multiple = [step](std::int64_t interval) { return (step / interval + 1) * interval; };
  std::int64_t next = std::min(until, next_multiple(kProgressEvery));
  next = std::min(next, next_multiple(o.series_interval));
  next = std::min(next, next_multiple(o.checkpoint_interval));
  if (o.snapshot_interval > 0) next = std::min(next, next_multiple(o.snapshot_interval));
  return std::max<std::int64_t>(1, next - step);
}

bool RunDriver::end_of_step() {
  const std::int64_t step = sim_->step;
  const auto& o = config_.output;
  // A snapshot waits in memory for the next commit: every checkpoint_interval steps, or
  // when the frames held reach kCommitBytes (docs/FORMAT.md, "Commits").
  if (o.snapshot_interval > 0 && step % o.snapshot_interval == 0) add_snapshot();
  if (step % o.checkpoint_interval == 0 || writer_->buffered_bytes() >= kCommitBytes) commit_checkpoint(false);
  if (stop_requested()) {
    commit_checkpoint(false);
    if (!options_.quiet)
      fmt::print(stderr, "\ngranular: stopped by signal at step {}; checkpoint written to {} (run again to resume)\n",
                 step, options_.output);
    return true;
  }
  if (tty_ && step % kProgressEvery == 0) {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_progress_ > std::chrono::milliseconds(500)) {
      last_progress_ = now;
      const double elapsed = std::chrono::duration<double>(now - start_time_).count();
      const double f = progress_fraction_;
      const double eta = f > 1e-9 ? elapsed * (1.0 - f) / f : 0.0;
      fmt::print(stderr, "\r{} {:5.1f}%  step {}  strain {:.4g}  {:.3g} particle-steps/s  ETA {:.0f} s   ",
                 progress_label_, 100.0 * f, step, sim_->strain, particle_steps_per_second(), eta);
    }
  }
  return false;
}

void RunDriver::set_progress(double done_fraction, const std::string& label) {
  progress_fraction_ = done_fraction;
  progress_label_ = label;
}

double RunDriver::particle_steps_per_second() const {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time_).count();
  return elapsed > 0 ? double(sim_->step - start_step_) * double(sim_->particles().size()) / elapsed : 0.0;
}

SummaryStats RunDriver::summarize(double from_strain, std::int64_t from_step) const {
  SummaryStats s;
  const std::size_t cs = column("shear_stress"), cp = column("pressure"), cz = column("coordination_number"),
                    cr = column("coordination_number_nonrattler"), ct = column("temperature"), cg = column("strain");
  std::vector<double> S, P, Z, Zr, T;
  bool first = true;
  for (const auto& r : rows_) {
    if (r.values[cg] < from_strain || r.step < from_step) continue;
    if (first) s.window_strain_begin = r.values[cg];
    first = false;
    s.window_strain_end = r.values[cg];
    S.push_back(r.values[cs]);
    P.push_back(r.values[cp]);
    Z.push_back(r.values[cz]);
    Zr.push_back(r.values[cr]);
    T.push_back(r.values[ct]);
  }
  // One block-average rule for the summary and `granular fit` (stats/block_average.hpp).
  auto bs = block_average(S), bp = block_average(P), bz = block_average(Z), br = block_average(Zr),
       bt = block_average(T);
  s.S_mean = bs.mean, s.S_err = bs.stderr_;
  s.P_mean = bp.mean, s.P_err = bp.stderr_;
  s.Z_mean = bz.mean, s.Z_err = bz.stderr_;
  s.Z_nonrattler_mean = br.mean, s.Z_nonrattler_err = br.stderr_;
  s.T_mean = bt.mean, s.T_err = bt.stderr_;
  s.block_size = bs.block_size;
  s.converged = bs.converged;
  s.rows = S.size();
  return s;
}

void RunDriver::finish(const SummaryStats& s, const std::map<std::string, double>& extra) {
  final_speed_ = particle_steps_per_second();  // the steps' own speed: before the last checkpoint's write
  std::map<std::string, double> a = {{"rows", double(s.rows)},
                                     {"steps", double(sim_->step)},
                                     {"particle_steps_per_second", final_speed_},
                                     {"energy_balance_residual", energy_imbalance_},
                                     {"completed", 1.0}};
  if (s.rows == 0) {
    // Shorter than its warm-up: no window to average, so no means at all (not S = 0 +- 0).
    a["no_measuring_window"] = 1.0;
  } else {
    a.insert({{"S_mean", s.S_mean},
              {"S_err", s.S_err},
              {"P_mean", s.P_mean},
              {"P_err", s.P_err},
              {"Z_mean", s.Z_mean},
              {"Z_err", s.Z_err},
              {"Z_nonrattler_mean", s.Z_nonrattler_mean},
              {"Z_nonrattler_err", s.Z_nonrattler_err},
              {"T_mean", s.T_mean},
              {"T_err", s.T_err},
              {"window_strain_begin", s.window_strain_begin},
              {"window_strain_end", s.window_strain_end},
              {"block_size", double(s.block_size)},
              {"block_average_converged", s.converged ? 1.0 : 0.0}});
  }
  for (const auto& [k, v] : extra) a[k] = v;
  writer_->set_attrs("summary", a);
  commit_checkpoint(true);
  if (tty_) fmt::print(stderr, "\n");
}

void RunDriver::print_summary(const SummaryStats& s) const {
  fmt::print("granular: {} done: N = {}, phi = {}, mu = {}, steps = {}\n", options_.output,
             config_.system.N, config_.system.phi, config_.contact.mu, sim_->step);
  if (s.rows == 0) {
    fmt::print("  no measuring window: the run ended before its warm-up (warmup_strain) was over; "
               "no S, P, Z, T are reported\n");
  } else {
    fmt::print("  window strain [{:.4g}, {:.4g}], {} rows, block size {}{}\n", s.window_strain_begin,
               s.window_strain_end, s.rows, s.block_size, s.converged ? "" : " (no plateau: error may be low)");
    fmt::print("  S = {:.6g} +- {:.2g}\n  P = {:.6g} +- {:.2g}\n  Z = {:.6g} +- {:.2g} (without rattlers {:.6g} +- {:.2g})\n"
               "  T = {:.6g} +- {:.2g}\n",
               s.S_mean, s.S_err, s.P_mean, s.P_err, s.Z_mean, s.Z_err, s.Z_nonrattler_mean, s.Z_nonrattler_err,
               s.T_mean, s.T_err);
  }
  fmt::print("  speed: {:.4g} particle-steps/s\n", final_speed_ > 0 ? final_speed_ : particle_steps_per_second());
}

}  // namespace granular
