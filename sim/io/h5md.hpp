// The H5MD 1.1 file layer shared by sim (writer), analysis and render (readers).
// It knows the file layout (docs/FORMAT.md) and plain data structs, nothing of the simulator.
#pragma once
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "h5.hpp"

namespace granular::h5md {

// Particle data that does not change during a run, in id order.
struct StaticParticles {
  std::vector<double> diameter;
  std::vector<double> mass;
  std::vector<std::int64_t> species;
  std::vector<std::int64_t> id;
  std::size_t size() const { return id.size(); }
};

// One snapshot of the particles, in id order (row k is particle id k).
struct Frame {
  std::int64_t step = 0;
  double time = 0;
  double strain = 0;
  double shear_rate = 0;
  double lees_edwards_offset = 0;       // Delta in [0, L): image above is shifted by +Delta in x
  std::vector<double> position;         // N x 2, wrapped into [0, L)
  std::vector<double> velocity;         // N x 2, lab frame (peculiar + shear_rate * y e_x)
  std::vector<double> angular_velocity; // N, counter-clockwise positive
  std::size_t size() const { return angular_velocity.size(); }
};

// The checkpoint formats this version reads (its `format` text): 2 is written; 1, read too, held
// summed displacements where 2 holds the positions at the last neighbour build.
inline constexpr const char* kCheckpointFormat = "granular-checkpoint-2";
inline constexpr const char* kCheckpointFormat1 = "granular-checkpoint-1";

// Everything needed to continue a run exactly; the simulator decides the names.
struct Checkpoint {
  std::map<std::string, std::vector<double>> real;
  std::map<std::string, std::vector<std::int64_t>> integer;
  std::map<std::string, double> scalar;
  std::map<std::string, std::string> text;
};

struct SeriesSpec {
  std::string name;
  std::string unit;
};

struct FileHeader {
  std::string config_toml;                       // the full resolved config
  std::map<std::string, std::string> provenance; // git commit, compiler, host, command line...
  std::map<std::string, double> run_numbers;     // parameters/run attributes: N, phi, mu, ...
  std::map<std::string, std::string> run_strings; // protocol, normal_force, ...
  double box_length = 0;
  StaticParticles particles;
  std::vector<SeriesSpec> series;                // observables written every series_interval
};

struct Series {
  std::vector<std::int64_t> step;
  std::vector<double> time;
  std::vector<double> value;
};

// A named table of columns (all the same length), e.g. the per-rate results of a sweep.
struct Table {
  std::map<std::string, std::vector<double>> columns;
  std::map<std::string, std::string> units;
};

// Appends to an H5MD file in commits that cost their own size (docs/FORMAT.md, "Commits").
// The file at PATH is never written in place: a spare copy PATH.tmp, one commit behind, gets
// the previous commit's and this commit's rows and frames appended in place, is flushed,
// read back and synced, and is then swapped with PATH in one atomic exchange (renameat2).
// A process killed at any moment leaves PATH as it was after its last commit; PATH.tmp is
// then stale and is removed on resume. Where the spare cannot be used (the file system has
// no exchange, a reader holds the spare open, a commit failed) the commit copies PATH whole.
// The spare of the file at `path` (PATH.tmp), and its removal: a stale spare left by a kill
// is dropped by whoever next opens or finds the file.
std::string spare_path(const std::string& path);
void remove_spare(const std::string& path);

class Writer {
 public:
  // Starts a new file; nothing exists at `path` until the first commit.
  Writer(std::string path, FileHeader header);
  // Continues an existing file (resume after a kill); its layout must match.
  explicit Writer(std::string path);
  // Removes the spare: only PATH is kept.
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  void add_series(std::int64_t step, double time, const std::vector<double>& values);
  void add_frame(const Frame& frame);
  void set_checkpoint(Checkpoint checkpoint);
  void set_table(const std::string& name, Table table);       // written as /<name>/<column>
  void set_attrs(const std::string& group, const std::map<std::string, double>& numbers,
                 const std::map<std::string, std::string>& strings = {});
  void commit();
  const std::string& path() const { return path_; }
  std::size_t series_count() const { return series_names_.size(); }
  // Commits that had to copy the whole file (the first after creation or resume, and any
  // where the spare could not be used): a measure of output cost that is not a timing.
  std::size_t full_copies() const { return full_copies_; }
  // Bytes of frames and series rows added since the last commit.
  std::size_t buffered_bytes() const { return buffered_bytes_; }

  // Test hook: called at each stage of a commit ("begin", "caught_up", "appended",
  // "synced", "exchanged", "done"), so a test can SIGKILL a child at a stage it chooses.
  static void (*commit_stage_hook)(const char* stage);

  // What one commit adds to the file.
  struct Batch {
    std::vector<std::int64_t> series_step;
    std::vector<double> series_time, series_values;
    std::vector<Frame> frames;
    std::optional<Checkpoint> checkpoint;
    std::map<std::string, Table> tables;
    std::map<std::string, std::pair<std::map<std::string, double>, std::map<std::string, std::string>>> attrs;
  };

 private:
  void create_layout(const h5::Location& root) const;
  void write_batch(const h5::Location& root, const Batch& b, bool with_checkpoint) const;
  h5::Location open_spare(const std::string& spare);
  std::string path_;
  std::optional<FileHeader> header_;  // set until the file is first created
  std::vector<std::string> series_names_;
  Batch pending_;   // added since the last commit
  Batch previous_;  // the last commit's: the spare lacks it
  bool spare_valid_ = false;  // PATH.tmp holds PATH's content less previous_
  std::size_t full_copies_ = 0;
  std::size_t buffered_bytes_ = 0;
};

// Reads and validates an H5MD file of this toolkit; errors name the file and dataset.
class Reader {
 public:
  explicit Reader(const std::string& path);
  const std::string& path() const { return path_; }
  double box_length() const { return box_length_; }
  std::size_t particle_count() const { return particles_.size(); }
  const StaticParticles& particles() const { return particles_; }
  std::size_t frame_count() const { return frame_count_; }
  // k < 0 counts from the end (-1 = last frame).
  Frame frame(long k) const;
  bool has_velocity() const;
  std::string config_toml() const;
  std::map<std::string, std::string> provenance() const;
  double run_number(const std::string& key) const;             // parameters/run@key
  std::optional<double> run_number_if(const std::string& key) const;
  std::string run_string(const std::string& key) const;
  std::vector<std::string> series_names() const;
  bool has_series(const std::string& name) const;
  Series series(const std::string& name) const;
  bool has_table(const std::string& name) const;
  Table table(const std::string& name) const;
  std::map<std::string, double> attrs(const std::string& group) const;
  std::map<std::string, std::string> string_attrs(const std::string& group) const;
  bool has_checkpoint() const;
  Checkpoint checkpoint() const;
  const h5::Location& root() const { return root_; }

 private:
  std::string path_;
  h5::Location root_;
  StaticParticles particles_;
  double box_length_ = 0;
  std::size_t frame_count_ = 0;
};

}  // namespace granular::h5md
