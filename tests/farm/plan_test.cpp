// Plan expansion and validation: the product of the grid, samples as seed + k, ranges, and
// the rejection of malformed plans before anything runs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <set>

#include "farm/plan.hpp"

using namespace granular::farm;

namespace {
// A directory per test: ctest runs the tests of this file as parallel processes, and one
// that rewrote a shared base.toml while another read it made the reader see defaults.
std::string base_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string(info->test_suite_name()) + "." + info->name();
  for (char& c : name)
    if (c == '/') c = '_';
  const auto d = std::filesystem::path(FARM_TEST_DIR) / "plan_test" / name;
  std::filesystem::create_directories(d);
  std::ofstream(d / "base.toml") << "[system]\nN = 64\nphi = 0.82\nseed = 11\n[protocol]\nkind = \"sllod\"\n"
                                    "shear_rate = 1e-3\nsteps = 300\n";
  return d.string();
}
Plan parse(const std::string& text) { return parse_plan(text, "test.toml", base_dir()); }
std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const PlanError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Plan, ExpandsTheProductWithSamplesAsSeedOffsets) {
  const Plan p = parse("base = \"base.toml\"\nsamples = 2\n[grid]\n\"contact.mu\" = [0.0, 2.0]\n"
                       "\"system.phi\" = {start = 0.80, stop = 0.84, step = 0.02}\n");
  ASSERT_EQ(p.runs.size(), 2u * 3u * 2u);
  std::set<std::string> names;
  for (std::size_t i = 0; i < p.runs.size(); ++i) {
    const auto& r = p.runs[i];
    // First grid key slowest, samples fastest.
    const double mu = i / 6 == 0 ? 0.0 : 2.0;
    const double phi = 0.80 + 0.02 * double((i / 2) % 3);
    EXPECT_EQ(r.config.contact.mu, mu) << r.name;
    EXPECT_NEAR(r.config.system.phi, phi, 1e-15) << r.name;
    EXPECT_EQ(r.sample, std::int64_t(i % 2));
    EXPECT_EQ(r.config.system.sample, r.sample);
    EXPECT_EQ(r.config.system.seed, 11 + r.sample);
    EXPECT_EQ(r.config.system.samples, 1);
    EXPECT_EQ(r.config.system.N, 64);
    names.insert(r.file());
  }
  EXPECT_EQ(names.size(), p.runs.size());
  EXPECT_EQ(p.runs[0].name, "mu-0_phi-0.8_s0");
  EXPECT_EQ(p.runs[11].name, "mu-2_phi-0.84_s1");
}

TEST(Plan, NestedGridTablesAndSharedOverrides) {
  const Plan p = parse("base = \"base.toml\"\n[grid.contact]\nmu = [0.5]\n[grid.system]\nN = [16, 32]\n"
                       "[set]\n\"output.series_interval\" = 10\n");
  ASSERT_EQ(p.runs.size(), 2u);
  EXPECT_EQ(p.runs[1].config.system.N, 32);
  EXPECT_EQ(p.runs[1].config.contact.mu, 0.5);
  EXPECT_EQ(p.runs[0].config.output.series_interval, 10);
}

TEST(Plan, NoGridIsOneRunPerSample) {
  const Plan p = parse("base = \"base.toml\"\nsamples = 3\n");
  ASSERT_EQ(p.runs.size(), 3u);
  EXPECT_EQ(p.runs[2].name, "run_s2");
  EXPECT_EQ(p.runs[2].config.system.seed, 13);
}

TEST(Plan, SeedInTheGridIsTheBaseOfTheSamples) {
  const Plan p = parse("base = \"base.toml\"\nsamples = 2\n[grid]\n\"system.seed\" = [100, 200]\n");
  ASSERT_EQ(p.runs.size(), 4u);
  EXPECT_EQ(p.runs[3].config.system.seed, 201);
}

TEST(Range, ArithmeticIncludesStopAndIsTidy) {
  const auto v = range_values(0.80, 0.84, 0.02, false, false, "x");
  EXPECT_EQ(v, (std::vector<std::string>{"0.8", "0.82", "0.84"}));
  EXPECT_EQ(range_values(0.84, 0.80, -0.02, false, false, "x").size(), 3u);
  EXPECT_EQ(range_values(1, 1, 1, false, true, "x"), (std::vector<std::string>{"1"}));
}

TEST(Range, GeometricAndInteger) {
  const auto v = range_values(1e-3, 1e-5, 0.1, true, false, "x");
  EXPECT_EQ(v, (std::vector<std::string>{"0.001", "0.0001", "1e-05"}));
  EXPECT_EQ(range_values(64, 256, 2, true, true, "x"), (std::vector<std::string>{"64", "128", "256"}));
  EXPECT_THROW(range_values(1, 2, 0.5, false, true, "x"), PlanError);  // 1.5 is no integer
}

TEST(Range, EmptyOrEndlessRangesAreRejected) {
  EXPECT_THROW(range_values(0.84, 0.80, 0.02, false, false, "x"), PlanError);
  EXPECT_THROW(range_values(0.80, 0.84, 0.0, false, false, "x"), PlanError);
  EXPECT_THROW(range_values(1e-3, 1e-5, 10, true, false, "x"), PlanError);
  EXPECT_THROW(range_values(1e-3, 1e-5, 1, true, false, "x"), PlanError);
}

TEST(PlanErrors, MalformedPlansAreRejectedNamingTheCause) {
  const std::string b = "base = \"base.toml\"\n";
  EXPECT_NE(error_of(b + "[grid]\n\"contact.muu\" = [1.0]\n").find("unknown key \"contact.muu\""), std::string::npos);
  EXPECT_NE(error_of(b + "samplez = 2\n").find("unknown plan key \"samplez\""), std::string::npos);
  EXPECT_NE(error_of(b + "[grid]\n\"system.phi\" = {start = 0.84, stop = 0.80, step = 0.02}\n").find("empty range"),
            std::string::npos);
  EXPECT_NE(error_of(b + "[grid]\n\"system.phi\" = []\n").find("empty list"), std::string::npos);
  // phi beyond close packing: caught by the config validation of that run.
  const std::string phi = error_of(b + "[grid]\n\"system.phi\" = [0.82, 0.95]\n");
  EXPECT_NE(phi.find("system.phi = 0.95 is out of range"), std::string::npos) << phi;
  EXPECT_NE(error_of(b + "[grid]\n\"system.samples\" = [2]\n").find("set by the farm"), std::string::npos);
  EXPECT_NE(error_of(b + "[grid]\n\"contact.mu\" = [1.0, 1.0]\n").find("share the file"), std::string::npos);
  EXPECT_NE(error_of("samples = 2\n").find("base"), std::string::npos);
  EXPECT_NE(error_of("base = \"missing.toml\"\n").find("not found"), std::string::npos);
  EXPECT_NE(error_of(b + "[grid]\n\"system.N\" = [64, 66]\n").find("divisible by 4"), std::string::npos);
  EXPECT_NE(error_of(b + "[set]\n\"protocol.kind\" = \"sweep\"\n\"protocol.rate_min\" = 3e-6\n").find("whole power"),
            std::string::npos);
  EXPECT_NE(error_of(b + "[grid]\n\"system.phi\" = {start = 0.8, stop = 0.82}\n").find("step or factor"),
            std::string::npos);
}
