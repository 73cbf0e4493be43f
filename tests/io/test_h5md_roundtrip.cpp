#include <gtest/gtest.h>

#include <filesystem>

#include "h5md.hpp"

using namespace granular;

namespace {
h5md::FileHeader small_header(std::size_t n) {
  h5md::FileHeader h;
  h.config_toml = "[system]\nN = 4\n";
  h.provenance = {{"version", "test"}, {"git_commit", "abc"}};
  h.run_numbers = {{"N", double(n)}, {"phi", 0.8}, {"mu", 1.0}};
  h.run_strings = {{"protocol", "sllod"}};
  h.box_length = 3.0;
  for (std::size_t i = 0; i < n; ++i) {
    h.particles.diameter.push_back(0.7 + 0.1 * double(i % 4));
    h.particles.mass.push_back(1.0);
    h.particles.species.push_back(std::int64_t(i % 4));
    h.particles.id.push_back(std::int64_t(i));
  }
  h.series = {{"shear_stress", "k_n/sigma_0"}, {"pressure", "k_n/sigma_0"}};
  return h;
}

h5md::Frame frame_at(std::int64_t step, std::size_t n) {
  h5md::Frame f;
  f.step = step;
  f.time = 0.05 * double(step);
  f.strain = 1e-4 * double(step);
  f.shear_rate = 1e-4;
  f.lees_edwards_offset = 0.1 * double(step);
  for (std::size_t i = 0; i < n; ++i) {
    f.position.insert(f.position.end(), {double(i) * 0.5 + double(step), 1.0 + double(i)});
    f.velocity.insert(f.velocity.end(), {1e-3 * double(i), -2e-3});
    f.angular_velocity.push_back(1e-2 * double(i));
  }
  return f;
}
}  // namespace

TEST(H5md, RoundTripFramesSeriesCheckpoint) {
  const std::string path = ::testing::TempDir() + "/roundtrip.h5";
  std::filesystem::remove(path);
  {
    h5md::Writer w(path, small_header(4));
    w.add_series(0, 0.0, {1.0, 2.0});
    w.add_frame(frame_at(0, 4));
    w.commit();
    EXPECT_TRUE(std::filesystem::exists(path));
    EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  }
  {
    h5md::Writer w(path);  // reopen and append
    w.add_series(10, 0.5, {3.0, 4.0});
    w.add_frame(frame_at(10, 4));
    h5md::Checkpoint c;
    c.real["x"] = {1.5, 2.5};
    c.integer["pairs"] = {0, 1, 2};
    c.scalar["strain"] = 0.25;
    c.text["protocol"] = "sllod";
    w.set_checkpoint(c);
    w.commit();
  }
  h5md::Reader r(path);
  EXPECT_EQ(r.particle_count(), 4u);
  EXPECT_EQ(r.frame_count(), 2u);
  EXPECT_DOUBLE_EQ(r.box_length(), 3.0);
  auto f = r.frame(-1);
  auto ref = frame_at(10, 4);
  EXPECT_EQ(f.step, 10);
  EXPECT_EQ(f.position, ref.position);
  EXPECT_EQ(f.velocity, ref.velocity);
  EXPECT_EQ(f.angular_velocity, ref.angular_velocity);
  EXPECT_DOUBLE_EQ(f.lees_edwards_offset, ref.lees_edwards_offset);
  auto s = r.series("pressure");
  ASSERT_EQ(s.value.size(), 2u);
  EXPECT_DOUBLE_EQ(s.value[1], 4.0);
  EXPECT_EQ(s.step[1], 10);
  EXPECT_DOUBLE_EQ(r.run_number("phi"), 0.8);
  EXPECT_EQ(r.run_string("protocol"), "sllod");
  EXPECT_EQ(r.config_toml(), "[system]\nN = 4\n");
  auto c = r.checkpoint();
  EXPECT_EQ(c.real.at("x"), (std::vector<double>{1.5, 2.5}));
  EXPECT_EQ(c.integer.at("pairs"), (std::vector<std::int64_t>{0, 1, 2}));
  EXPECT_DOUBLE_EQ(c.scalar.at("strain"), 0.25);
  EXPECT_EQ(c.text.at("protocol"), "sllod");
}

TEST(H5md, ErrorsNameFileAndDataset) {
  const std::string path = ::testing::TempDir() + "/not_h5.h5";
  { FILE* f = std::fopen(path.c_str(), "w"); std::fputs("hello", f); std::fclose(f); }
  try {
    h5md::Reader r(path);
    FAIL() << "expected an error";
  } catch (const h5::Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("not an HDF5 file"), std::string::npos);
  }
  const std::string good = ::testing::TempDir() + "/frames.h5";
  std::filesystem::remove(good);
  h5md::Writer w(good, small_header(4));
  w.add_frame(frame_at(0, 4));
  w.commit();
  h5md::Reader r(good);
  try {
    r.frame(5);
    FAIL() << "expected an error";
  } catch (const h5::Error& e) {
    EXPECT_NE(std::string(e.what()).find("out of range"), std::string::npos);
  }
}
