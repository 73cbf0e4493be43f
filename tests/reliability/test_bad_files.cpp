// Bad files (issue: reliability): truncated, corrupted and foreign files, H5MD files with
// missing datasets or wrong shapes, and files of another format version. The reader must
// either read them or throw h5::Error naming the file (and the damaged object); `granular run
// --set system.initial=BAD`, `granular fit BAD` and `granular render BAD` must end with a
// clear message naming the file, never with a crash.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <algorithm>
#include <cstdlib>
#include <functional>
#include <map>
#include <random>
#include <regex>

#include "bad_files.hpp"
#include "child_process.hpp"
#include "h5md.hpp"

using namespace granular;
using namespace granular::reliability;
namespace fs = std::filesystem;

namespace {

const char* kConfig = R"([system]
N = 32
phi = 0.8
seed = 4
[protocol]
kind = "sllod"
shear_rate = 1e-3
steps = 200
warmup_strain = 0.0
[output]
series_interval = 20
snapshot_interval = 100
checkpoint_interval = 100
)";

struct Outcome {
  bool ok = false;
  bool h5_error = false;
  std::string message, file, object;
};

// Everything a reader of our files can ask for.
Outcome read_everything(const std::string& path) {
  Outcome o;
  try {
    h5md::Reader r(path);
    (void)r.box_length();
    for (long k = 0; k < long(r.frame_count()); ++k) (void)r.frame(k);
    (void)r.config_toml();
    (void)r.provenance();
    (void)r.run_number_if("N");
    (void)r.run_string("protocol");
    for (const auto& name : r.series_names()) (void)r.series(name);
    if (r.has_table("sweep")) (void)r.table("sweep");
    (void)r.attrs("summary");
    (void)r.string_attrs("parameters/run");
    if (r.has_checkpoint()) (void)r.checkpoint();
    o.ok = true;
  } catch (const h5::Error& e) {
    o.h5_error = true;
    o.message = e.what();
    o.file = e.file();
    o.object = e.object();
  } catch (const std::exception& e) {
    o.message = std::string("not an h5::Error: ") + e.what();
  }
  return o;
}

// "/particles/all/position/value" -> "position/value": how messages name a dataset.
std::string short_name(const std::string& object) {
  std::string o = object.substr(0, object.find('@'));
  const auto last = o.rfind('/');
  if (last == std::string::npos || last == 0) return object;
  const auto before = o.rfind('/', last - 1);
  return o.substr(before == std::string::npos ? 0 : before + 1) + object.substr(object.find('@') == std::string::npos ? object.size() : object.find('@'));
}

bool names_object(const std::string& message, const std::string& object) {
  if (object.empty()) return true;
  const std::string attr_free = object.substr(0, object.find('@'));
  // The object itself, or the H5MD element (group) it belongs to.
  const std::string parent = attr_free.substr(0, attr_free.rfind('/'));
  return message.find(short_name(object)) != std::string::npos || message.find(attr_free) != std::string::npos ||
         (parent.size() > 1 && message.find(parent + ":") != std::string::npos) ||
         message.find("/observables@series_order") != std::string::npos;
}

class BadFiles : public ::testing::Test {
 protected:
  static inline fs::path dir;
  static inline std::string good, config;
  static inline std::vector<BadFile> bad;
  static void SetUpTestSuite() {
    // One directory per process: ctest -j runs each test of this suite as a process of its
    // own, and a shared directory was cleared by one while another read it (its tests then
    // reported "skipped", which ctest counts as passed).
    dir = fs::path(RELIABILITY_WORK_DIR) / ("bad_files_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir / "variants");
    config = (dir / "run.toml").string();
    std::ofstream(config) << kConfig;
    good = (dir / "good.h5").string();
    const ChildResult r = run_child({GRANULAR_EXE, "run", config, "-o", good, "--quiet"});
    ASSERT_EQ(r.status, 0) << r.describe();
    bad = make_bad_files(good, (dir / "variants").string(), 20261215);
  }
  // 650 variants of ~100 kB each: not left behind by every run (kept when a test failed).
  static void TearDownTestSuite() {
    if (!::testing::UnitTest::GetInstance()->Failed()) fs::remove_all(dir);
  }
};

}  // namespace

TEST_F(BadFiles, GoodFileReadsCompletely) {
  const Outcome o = read_everything(good);
  EXPECT_TRUE(o.ok) << o.message;
}

TEST_F(BadFiles, ReaderRejectsOrReadsEveryVariantAndNamesFileAndObject) {
  std::map<std::string, std::pair<int, int>> tally;  // kind -> (rejected, read)
  std::vector<std::string> accepted;
  for (const auto& b : bad) {
    const Outcome o = read_everything(b.path);
    auto& t = tally[b.kind];
    (o.ok ? t.second : t.first)++;
    SCOPED_TRACE(b.kind + " " + b.path + " (" + b.object + ": " + b.detail + ")");
    if (o.ok) {
      // Damage to the whole file, impossible values and another format are never accepted.
      // Attributes the reader does not interpret (checkpoint scalars, parameters/run) are
      // the simulator's to check.
      EXPECT_TRUE(b.kind == "missing" || b.kind == "shape" || b.kind == "type" || b.kind == "corrupted" ||
                  b.kind == "attribute")
          << "read without complaint";
      accepted.push_back(b.kind + " " + b.object + " (" + b.detail + ")");
      continue;
    }
    EXPECT_TRUE(o.h5_error) << o.message;
    EXPECT_EQ(o.file, b.path) << o.message;
    EXPECT_NE(o.message.find(b.path), std::string::npos) << o.message;
    if (b.kind != "corrupted" && b.kind != "truncated") {
      EXPECT_TRUE(names_object(o.message, b.object)) << "the error must name " << b.object << ": " << o.message;
    }
  }
  std::size_t total = 0;
  for (const auto& [kind, t] : tally) {
    std::cout << kind << ": " << t.first << " rejected, " << t.second << " read\n";
    total += std::size_t(t.first + t.second);
  }
  std::cout << total << " bad files; read without complaint (damage outside what a reader uses):\n";
  for (const auto& a : accepted) std::cout << "  " << a << "\n";
}

// What a reader needs is never silently accepted damaged: frames, particles, series.
TEST_F(BadFiles, DamageToWhatIsReadIsAlwaysReported) {
  for (const auto& b : bad) {
    if (b.kind != "missing" && b.kind != "shape" && b.kind != "type") continue;
    const std::string& o = b.object;
    const bool used = o == "/particles/all/id" || o == "/particles/all/diameter" || o == "/particles/all/mass" ||
                      o == "/particles/all/box/edges" || o.find("/value") != std::string::npos ||
                      o.rfind("/particles/all/position/", 0) == 0 || o.rfind("/observables/", 0) == 0 ||
                      o == "/h5md" || o == "/particles" || o == "/particles/all";
    // direction and normal are constants of the Lees-Edwards module no reader returns.
    if (!used || o.find("/direction/") != std::string::npos || o.find("/normal/") != std::string::npos) continue;
    SCOPED_TRACE(b.kind + " " + b.object + " (" + b.detail + ")");
    EXPECT_FALSE(read_everything(b.path).ok) << "damage to data a reader returns must be reported";
  }
}

namespace {
struct Cli {
  ChildResult result;
  std::string log;
};
Cli run_cli(const std::vector<std::string>& argv, const fs::path& log) {
  ChildOptions o;
  o.log = log.string();
  fs::remove(log);
  Cli c;
  c.result = run_child(argv, o, std::chrono::seconds(60));
  c.log = read_text(o.log);
  return c;
}
// Whether --help lists the subcommand (a line starting with its name): only a check that a
// command built in is offered; a changed layout fails here instead of dropping the command.
bool help_lists(const std::string& name) {
  const Cli c = run_cli({GRANULAR_EXE, "--help"}, fs::path(RELIABILITY_WORK_DIR) / "help.log");
  return std::regex_search(c.log, std::regex("(^|\n)[ \t]+" + name + "[ \t]"));
}

#ifndef GRANULAR_CLI_HAS_FIT
#define GRANULAR_CLI_HAS_FIT 0
#endif
#ifndef GRANULAR_CLI_HAS_RENDER
#define GRANULAR_CLI_HAS_RENDER 0
#endif

// The variants given to each command: every foreign, version and value variant (few, and
// each a different failure), and a seeded sample of the large kinds (truncated, corrupted,
// missing, shape, type, attribute), since one command start costs a process and the reader
// test above already takes every variant. GRANULAR_BAD_FILES_CLI_ALL=1 gives all of them.
std::vector<BadFile> cli_sample(const std::vector<BadFile>& bad, std::size_t per_kind, std::uint64_t seed) {
  if (const char* all = std::getenv("GRANULAR_BAD_FILES_CLI_ALL"); all && std::string(all) == "1") return bad;
  std::map<std::string, std::vector<BadFile>> by_kind;
  for (const auto& b : bad) by_kind[b.kind].push_back(b);
  std::mt19937_64 rng(seed);
  std::vector<BadFile> sample;
  for (auto& [kind, list] : by_kind) {
    const bool every = kind == "foreign" || kind == "version" || kind == "value";
    if (!every && list.size() > per_kind) {
      std::shuffle(list.begin(), list.end(), rng);
      list.resize(per_kind);
    }
    sample.insert(sample.end(), list.begin(), list.end());
  }
  return sample;
}

}  // namespace

// The commands users give a file to. A bad file either works (damage the command does not
// touch), fails the way the good file fails, or fails with a message naming the file; never
// a signal.
TEST_F(BadFiles, CommandsGiveClearErrorsNeverCrash) {
  struct Command {
    std::string name;
    std::function<std::vector<std::string>(const std::string&)> argv;
    // Groups the command never reads: impossible values or another format version there
    // are not its to refuse. `fit` reads the run parameters, the summary, the series and
    // the sweep table, never the particle frames or the checkpoint; `render` one frame.
    std::vector<std::string> unread = {};
  };
  const fs::path out = dir / "cli";
  fs::create_directories(out);
  std::vector<Command> commands = {
      {"run --initial", [&](const std::string& f) {
         return std::vector<std::string>{GRANULAR_EXE, "run", config, "--set", "system.initial=" + f,
                                         "--set", "protocol.steps=20", "-o", (out / "run.h5").string(), "--overwrite", "--quiet"};
       }}};
  // The build says which commands the binary has (tests/reliability/CMakeLists.txt).
  if (GRANULAR_CLI_HAS_FIT) {
    EXPECT_TRUE(help_lists("fit")) << "granular is built with `fit` but --help does not offer it";
    commands.push_back({"fit", [&](const std::string& f) {
                          return std::vector<std::string>{GRANULAR_EXE, "fit", f, "-o", (out / "fit").string()};
                        }, {"/particles/", "/checkpoint"}});
  }
  if (GRANULAR_CLI_HAS_RENDER) {
    EXPECT_TRUE(help_lists("render")) << "granular is built with `render` but --help does not offer it";
    commands.push_back({"render", [&](const std::string& f) {
                          // The smallest picture that holds the box and its labels.
                          return std::vector<std::string>{GRANULAR_EXE, "render", f, "-o", (out / "frame.png").string(),
                                                          "--width", "128", "--height", "128"};
                        }, {"/checkpoint"}});
  }
  const std::vector<BadFile> sample = cli_sample(bad, 3, 20261216);
  std::cout << "commands tried:";
  for (const auto& c : commands) std::cout << " '" << c.name << "'";
  std::cout << " on " << sample.size() << " of the " << bad.size() << " bad files each\n";
  for (const auto& cmd : commands) {
    const Cli on_good = run_cli(cmd.argv(good), out / "good.log");
    ASSERT_TRUE(on_good.result.exited) << cmd.name << " on the good file: " << on_good.result.describe();
    auto good_reason = on_good.log;
    if (auto p = good_reason.find(good); p != std::string::npos) good_reason.erase(p, good.size());
    int worked = 0, refused = 0;
    for (const auto& b : sample) {
      SCOPED_TRACE(cmd.name + " " + b.kind + " " + b.path + " (" + b.object + ": " + b.detail + ")");
      const Cli c = run_cli(cmd.argv(b.path), out / "bad.log");
      ASSERT_TRUE(c.result.exited) << "crashed: " << c.result.describe() << "\n" << c.log;
      EXPECT_TRUE(c.result.status == 0 || c.result.status == 1) << c.result.describe() << "\n" << c.log;
      if (c.result.status == 0) {
        ++worked;
        const bool unread = std::any_of(cmd.unread.begin(), cmd.unread.end(),
                                        [&](const std::string& group) { return b.object.rfind(group, 0) == 0; });
        EXPECT_TRUE(b.kind == "missing" || b.kind == "shape" || b.kind == "type" || b.kind == "corrupted" ||
                    b.kind == "attribute" || unread)
            << "a broken file was used without complaint:\n" << c.log;
        continue;
      }
      ++refused;
      EXPECT_NE(c.log.find("error"), std::string::npos) << c.log;
      auto reason = c.log;
      if (auto p = reason.find(b.path); p != std::string::npos) reason.erase(p, b.path.size());
      const bool same_as_good = on_good.result.status != 0 && reason == good_reason;
      EXPECT_TRUE(same_as_good || c.log.find(b.path) != std::string::npos) << "the message must name the file:\n" << c.log;
    }
    std::cout << cmd.name << ": " << sample.size() << " bad files, " << refused << " refused with a message, " << worked
              << " used (damage it does not read)\n";
  }
}
