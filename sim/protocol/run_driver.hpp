// What every protocol needs around its loop: the output file (created, or resumed from its
// checkpoint after a kill), the observables series, snapshots and atomic checkpoints at fixed
// step intervals, progress with an ETA, SIGINT/SIGTERM handling and the final summary.
#pragma once
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "h5md.hpp"
#include "sim/config/config.hpp"
#include "sim/core/simulation.hpp"
#include "sim/observe/observables.hpp"

namespace granular {

struct RunOptions {
  std::string output;        // path of the H5MD file
  int threads = 1;
  bool quiet = false;
  bool overwrite = false;    // start afresh even if a resumable file exists
  std::string command_line;
};

struct SummaryStats {
  double S_mean = 0, S_err = 0, P_mean = 0, P_err = 0, Z_mean = 0, Z_err = 0, T_mean = 0, T_err = 0;
  double Z_nonrattler_mean = 0, Z_nonrattler_err = 0;  // Z of the network without rattlers (docs/MODEL.md 6)
  double window_strain_begin = 0, window_strain_end = 0;
  std::size_t block_size = 0, rows = 0;  // rows == 0: no measuring window (run shorter than its warm-up)
  bool converged = false;                // the block average of S found its plateau
};

// Exit status of a run stopped by SIGINT/SIGTERM after writing its checkpoint.
constexpr int kExitInterrupted = 3;

class RunDriver {
 public:
  RunDriver(RunConfig config, RunOptions options);

  // Opens or creates the output. Returns false if the file already holds a completed run
  // with the same config (nothing to do).
  bool prepare();
  bool resumed() const { return resumed_; }

  Simulation& sim() { return *sim_; }
  const RunConfig& config() const { return config_; }
  h5md::Writer& writer() { return *writer_; }
  // The protocol's own progress, saved in every checkpoint and restored on resume.
  std::map<std::string, double> protocol_state;

  bool observe_due(std::int64_t step) const { return step % config_.output.series_interval == 0; }
  // Snapshots between commits are held in memory up to this many bytes (docs/FORMAT.md,
  // "Commits"): a commit's fsyncs are then paid per batch of frames, not per frame.
  static constexpr std::size_t kCommitBytes = std::size_t(16) << 20;
  // Steps between two progress lines and signal checks of end_of_step.
  static constexpr std::int64_t kProgressEvery = 64;
  // How many steps from the current one to the next at which the driver has something to do
  // (observe, snapshot, checkpoint, progress and signal check), at most up to
  // step `until`: a stretch that Simulation::sllod_steps may run at once, with end_of_step
  // after it.
  std::int64_t steps_to_next_event(std::int64_t until) const;
  // Appends one row of the observables series (measured at the current step).
  void record(const Observables& o);
  // Snapshot and checkpoint when due, progress; returns true if the run must stop now
  // (signal received: the checkpoint has been written).
  bool end_of_step();
  // Commits a snapshot plus checkpoint now (e.g. at the end of each sweep rate).
  void snapshot_now();
  // Frames in the file so far (committed or buffered) and the step of the last one: the
  // sweep records which frame closes each rate's window.
  std::size_t frame_count() const { return frame_count_; }
  std::int64_t last_frame_step() const { return last_frame_step_; }
  const RunOptions& options() const { return options_; }
  void set_progress(double done_fraction, const std::string& label);

  // Mean and block-averaged errors of S, P, Z, T over rows with strain >= from_strain
  // (and step >= from_step).
  SummaryStats summarize(double from_strain, std::int64_t from_step = 0) const;
  // Writes the final frame, the summary and completed = 1.
  void finish(const SummaryStats& s, const std::map<std::string, double>& extra = {});
  void print_summary(const SummaryStats& s) const;
  double particle_steps_per_second() const;

  struct Row {
    std::int64_t step;
    double time;
    std::vector<double> values;
  };
  const std::vector<Row>& rows() const { return rows_; }
  std::size_t column(const std::string& name) const;

 private:
  void commit_checkpoint(bool with_frame);
  void add_snapshot();
  RunConfig config_;
  RunOptions options_;
  std::unique_ptr<Simulation> sim_;
  std::unique_ptr<h5md::Writer> writer_;
  std::vector<Row> rows_;
  bool resumed_ = false;
  std::int64_t last_frame_step_ = -1;
  std::size_t frame_count_ = 0;
  std::int64_t start_step_ = 0;
  std::chrono::steady_clock::time_point start_time_, last_progress_;
  double progress_fraction_ = 0;
  std::string progress_label_;
  bool tty_ = false;
  void check_energy_balance();
  bool energy_warned_ = false;
  double energy_imbalance_ = 0;  // relative residual of the energy balance since the first row
  double final_speed_ = 0;       // particle-steps per second of the run, fixed by finish()

 public:
  double energy_imbalance() const { return energy_imbalance_; }
};

// Installs SIGINT/SIGTERM handlers that ask running protocols to stop at the next step.
void install_stop_handlers();
bool stop_requested();

}  // namespace granular
