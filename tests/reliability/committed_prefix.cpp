#include "committed_prefix.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "h5md.hpp"

namespace granular::reliability {

Committed expect_committed_prefix(const std::string& partial, const std::string& reference) {
  Committed c;
  if (!std::filesystem::exists(partial)) return c;
  std::unique_ptr<h5md::Reader> rp;
  try {
    rp = std::make_unique<h5md::Reader>(partial);
  } catch (const std::exception& e) {
    ADD_FAILURE() << "a killed run left a file that does not open: " << e.what();
    return c;
  }
  h5md::Reader rr(reference);
  EXPECT_TRUE(rp->has_checkpoint()) << partial << ": every commit carries a checkpoint";
  if (!rp->has_checkpoint()) return c;
  const auto ck = rp->checkpoint();
  c.step = static_cast<std::int64_t>(ck.scalar.at("step"));
  c.completed = rp->attrs("summary").count("completed") > 0;

  // Frames: all reference frames up to the checkpoint step, identical, none later.
  std::size_t want_frames = 0;
  for (long k = 0; k < long(rr.frame_count()); ++k)
    if (rr.frame(k).step <= c.step) ++want_frames;
  c.frames = rp->frame_count();
  EXPECT_EQ(c.frames, want_frames) << partial << ": frames committed up to step " << c.step;
  for (long k = 0; k < long(std::min(c.frames, want_frames)); ++k) {
    const auto a = rp->frame(k), b = rr.frame(k);
    EXPECT_EQ(a.step, b.step) << "frame " << k;
    EXPECT_EQ(a.position, b.position) << "frame " << k;
    EXPECT_EQ(a.velocity, b.velocity) << "frame " << k;
    EXPECT_EQ(a.angular_velocity, b.angular_velocity) << "frame " << k;
    EXPECT_EQ(a.lees_edwards_offset, b.lees_edwards_offset) << "frame " << k;
    EXPECT_EQ(a.strain, b.strain) << "frame " << k;
  }

  // Series: the reference rows up to the checkpoint step.
  EXPECT_EQ(rp->series_names(), rr.series_names());
  for (const auto& name : rr.series_names()) {
    const auto a = rp->series(name), b = rr.series(name);
    std::size_t want = 0;
    while (want < b.step.size() && b.step[want] <= c.step) ++want;
    EXPECT_EQ(a.value.size(), want) << partial << ": /observables/" << name << " rows up to step " << c.step;
    const std::size_t m = std::min(a.value.size(), want);
    EXPECT_TRUE(std::equal(a.step.begin(), a.step.begin() + long(m), b.step.begin())) << name;
    EXPECT_TRUE(std::equal(a.value.begin(), a.value.begin() + long(m), b.value.begin())) << name;
    c.rows = a.value.size();
  }

  // Per-rate results of a sweep: every rate whose closing snapshot is committed.
  if (rr.has_table("sweep")) {
    const auto b = rr.table("sweep");
    const auto& frame_col = b.columns.at("frame");
    std::size_t want = 0;
    while (want < frame_col.size() && frame_col[want] < double(c.frames)) ++want;
    if (want > 0) {
      EXPECT_TRUE(rp->has_table("sweep")) << partial << ": /sweep missing";
    }
    if (rp->has_table("sweep")) {
      const auto a = rp->table("sweep");
      for (const auto& [col, vb] : b.columns) {
        EXPECT_TRUE(a.columns.count(col)) << partial << ": /sweep/" << col << " missing";
        if (!a.columns.count(col)) continue;
        const auto& va = a.columns.at(col);
        EXPECT_EQ(va.size(), want) << partial << ": /sweep/" << col << " rows";
        const std::size_t m = std::min(va.size(), want);
        EXPECT_TRUE(std::equal(va.begin(), va.begin() + long(m), vb.begin())) << "/sweep/" << col;
        c.rates = va.size();
      }
    }
  }
  return c;
}

}  // namespace granular::reliability
