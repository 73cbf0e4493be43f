// The manifest: attempts survive a new invocation only for the same run (same overrides),
// times are UTC, and the sweep directory reader returns the runs with their parameters.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "farm/manifest.hpp"

using namespace granular::farm;

namespace {
std::string dir(const std::string& name) {
  const auto d = std::filesystem::path(FARM_TEST_DIR) / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  std::ofstream(d / "base.toml") << "[system]\nN = 64\n[protocol]\nsteps = 100\n";
  return d.string();
}
}  // namespace

TEST(Manifest, UtcText) {
  EXPECT_EQ(utc_text(0.0), "1970-01-01T00:00:00.000Z");
  EXPECT_EQ(utc_text(86400.0 * 365 + 3661.25), "1971-01-01T01:01:01.250Z");
}

TEST(Manifest, AttemptRoundTrip) {
  Attempt a{"node7", 3, 4242, 1000.5, 1012.0, 137, 9, true};
  const Attempt b = attempt_from(to_json(a));
  EXPECT_EQ(b.host, "node7");
  EXPECT_EQ(b.rank, 3);
  EXPECT_EQ(b.pid, 4242);
  EXPECT_DOUBLE_EQ(b.start, 1000.5);
  EXPECT_DOUBLE_EQ(b.end, 1012.0);
  EXPECT_EQ(b.exit_status, 137);
  EXPECT_EQ(b.signal, 9);
  EXPECT_TRUE(b.resumed);
  EXPECT_DOUBLE_EQ(to_json(a)["wall_seconds"].get<double>(), 11.5);
}

TEST(Manifest, CarriesAttemptsOfTheSameRunOnly) {
  const std::string d = dir("manifest_carry");
  const Plan p1 = parse_plan("base = \"base.toml\"\n[grid]\n\"contact.mu\" = [0.0, 1.0]\n", "p.toml", d);
  std::vector<RunCost> costs(p1.runs.size());
  nlohmann::json m = make_manifest(p1, costs, nullptr);
  ASSERT_EQ(m["runs"].size(), 2u);
  m["runs"][0]["state"] = "done";
  m["runs"][0]["attempts"].push_back(to_json(Attempt{"h", 1, 2, 3, 4, 0, 0, false}));
  m["runs"][1]["state"] = "failed";
  write_manifest(d, m);
  // Same grid but another shared override: run names stay, the runs differ.
  const Plan p2 = parse_plan("base = \"base.toml\"\n[grid]\n\"contact.mu\" = [0.0, 1.0]\n", "p.toml", d);
  const nlohmann::json again = make_manifest(p2, costs, read_manifest(d));
  EXPECT_EQ(again["runs"][0]["state"], "done");
  EXPECT_EQ(again["runs"][0]["attempts"].size(), 1u);
  const Plan p3 = parse_plan("base = \"base.toml\"\n[set]\n\"protocol.steps\" = 200\n[grid]\n\"contact.mu\" = [0.0, 1.0]\n",
                             "p.toml", d);
  const nlohmann::json other = make_manifest(p3, costs, read_manifest(d));
  EXPECT_EQ(other["runs"][0]["state"], "pending");
  EXPECT_TRUE(other["runs"][0]["attempts"].empty());

  const auto runs = sweep_runs(d);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].state, RunState::done);
  EXPECT_EQ(runs[1].state, RunState::failed);
  EXPECT_EQ(runs[1].params.at(0), (std::pair<std::string, std::string>{"contact.mu", "1"}));
  EXPECT_EQ(runs[1].file, (std::filesystem::path(d) / "mu-1_s0.h5").string());
}
