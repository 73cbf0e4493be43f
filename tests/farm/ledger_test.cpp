// The coordinator's ledger: runs handed out longest first, one sweep per directory at a time.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "farm/ledger.hpp"

using namespace granular::farm;

namespace {
Plan plan_in(const std::string& name) {
  const auto d = std::filesystem::path(FARM_TEST_DIR) / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  std::ofstream(d / "base.toml") << "[system]\nN = 64\n[protocol]\nsteps = 100\n";
  return parse_plan("base = \"base.toml\"\n[grid]\n\"protocol.steps\" = [100, 300, 200]\n\"system.N\" = [64, 128]\n",
                    "p.toml", d.string());
}
}  // namespace

TEST(Ledger, HandsOutLongestFirst) {
  const Plan p = plan_in("ledger_order");
  const auto dir = (std::filesystem::path(FARM_TEST_DIR) / "ledger_order" / "out").string();
  Ledger l(p, dir, "local", 1, 1, "test");
  // Plan order (steps, N): 0 (100, 64), 1 (100, 128), 2 (300, 64), 3 (300, 128), 4 (200, 64),
  // 5 (200, 128); particle-steps 6400, 12800, 19200, 38400, 12800, 25600 (ties keep plan order).
  EXPECT_EQ(l.todo(), (std::vector<std::size_t>{3, 5, 2, 1, 4, 0}));
  EXPECT_EQ(l.done_count(), 0u);
  EXPECT_TRUE(std::filesystem::exists(manifest_path(dir)));
}

TEST(Ledger, OneSweepPerDirectoryAtATime) {
  const Plan p = plan_in("ledger_lock");
  const auto dir = (std::filesystem::path(FARM_TEST_DIR) / "ledger_lock" / "out").string();
  {
    Ledger first(p, dir, "local", 1, 1, "test");
    EXPECT_THROW(Ledger(p, dir, "local", 1, 1, "test"), std::runtime_error);
  }
  EXPECT_NO_THROW(Ledger(p, dir, "local", 1, 1, "test"));  // released with the first
}
