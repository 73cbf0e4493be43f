// A damaged file can claim any extent or element size; the readers must refuse a claim the file
// cannot hold with an h5::Error naming the file, not try to allocate it (fuzz_h5md found a
// series whose extent asked for more than std::vector can hold, which ended the program).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "h5.hpp"
#include "h5md.hpp"

using namespace granular;

namespace {
std::string fresh(const std::string& name) {
  const std::string path = ::testing::TempDir() + "/h5_claims_" + name + ".h5";
  std::filesystem::remove(path);
  return path;
}

// Sets a chunked dataset's extent without writing: only the header changes, as a flipped byte
// in a damaged file would.
void set_extent(const h5::Location& loc, const std::string& name, std::vector<hsize_t> extent) {
  h5::Handle d(H5Dopen2(loc.id(), name.c_str(), H5P_DEFAULT), H5Dclose);
  ASSERT_TRUE(d);
  ASSERT_GE(H5Dset_extent(d.get(), extent.data()), 0);
}

template <class F>
std::string refusal(F&& read, const std::string& path) {
  try {
    read();
  } catch (const h5::Error& e) {
    EXPECT_EQ(e.file(), path);
    return e.what();
  }
  ADD_FAILURE() << "no h5::Error";
  return "";
}
}  // namespace

TEST(H5Claims, ExtentLargerThanTheFileIsRefusedBeforeAllocating) {
  const std::string path = fresh("extent");
  {
    h5::Location root = h5::open_file(path, h5::Mode::create);
    root.create_extendable("big", H5T_NATIVE_DOUBLE, {}, 1);
    root.create_extendable("wide", H5T_NATIVE_INT64, {1u << 20}, 1);
    root.create_extendable("small", H5T_NATIVE_DOUBLE, {}, 1);
    const double v[3] = {1, 2, 3};
    root.append("small", v, 3, 1);
    set_extent(root, "big", {hsize_t{1} << 40});  // 8 TiB of doubles
    set_extent(root, "wide", {hsize_t{1} << 50, 1u << 20});  // 2^70 elements: the byte count overflows
  }
  h5::Location root = h5::open_file(path, h5::Mode::read);
  EXPECT_EQ(root.shape("big"), std::vector<hsize_t>{hsize_t{1} << 40});
  std::string what = refusal([&] { root.read_double("big"); }, path);
  EXPECT_NE(what.find("claims 8796093022208 bytes"), std::string::npos) << what;
  what = refusal([&] { root.read_int("wide"); }, path);
  EXPECT_NE(what.find("more than 2^64"), std::string::npos) << what;
  what = refusal([&] { root.read_rows_double("big", 0, hsize_t{1} << 39); }, path);
  EXPECT_NE(what.find("claims"), std::string::npos) << what;
  // A dataset the file does hold still reads, and so do rows of the big one that fit.
  EXPECT_EQ(root.read_double("small"), (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(root.read_rows_double("big", 5, 2).size(), 2u);
}

namespace {
// A scalar dataset of one fixed-length string of `size` bytes, never written. The file keeps a
// string's size in 32 bits: 2^32 is stored as 0, the size a damaged type can also show.
void write_unwritten_string(const std::string& path, hsize_t size) {
  h5::Location root = h5::open_file(path, h5::Mode::create);
  h5::Handle t(H5Tcopy(H5T_C_S1), H5Tclose);
  ASSERT_GE(H5Tset_size(t.get(), size), 0);
  h5::Handle sp(H5Screate(H5S_SCALAR), H5Sclose);
  h5::Handle d(H5Dcreate2(root.id(), "text", t.get(), sp.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
               H5Dclose);
  ASSERT_TRUE(d);
}
}  // namespace

TEST(H5Claims, FixedStringLongerThanTheFileIsRefused) {
  const std::string path = fresh("string");
  write_unwritten_string(path, (hsize_t{1} << 32) - 1);
  h5::Location root = h5::open_file(path, h5::Mode::read);
  const std::string what = refusal([&] { root.read_string("text"); }, path);
  EXPECT_NE(what.find("claims 4294967295 bytes"), std::string::npos) << what;
}

TEST(H5Claims, StringOfSizeZeroIsRefused) {
  // libhdf5 divides by the size when it reads one (SIGFPE): the reader must not call it.
  const std::string path = fresh("string0");
  write_unwritten_string(path, hsize_t{1} << 32);
  h5::Location root = h5::open_file(path, h5::Mode::read);
  const std::string what = refusal([&] { root.read_string("text"); }, path);
  EXPECT_NE(what.find("size 0"), std::string::npos) << what;
}

TEST(H5Claims, DamagedSeriesLengthIsAnErrorOfTheReader) {
  // 2^61 rows: more than a std::vector can hold (std::length_error, the fuzz finding); 2^40:
  // 8 TiB (std::bad_alloc, or an out-of-memory under a sanitizer's allocation limit).
  for (int log2_rows : {61, 40}) {
    const std::string path = fresh("series" + std::to_string(log2_rows));
    {
      h5md::FileHeader h;
      h.config_toml = "[system]\nN = 2\n";
      h.box_length = 2.0;
      for (int i = 0; i < 2; ++i) {
        h.particles.diameter.push_back(1.0);
        h.particles.mass.push_back(1.0);
        h.particles.species.push_back(0);
        h.particles.id.push_back(i);
      }
      h.series = {{"pressure", "k_n/sigma_0"}};
      h5md::Writer w(path, h);
      w.add_series(0, 0.0, {0.5});
      w.commit();
    }
    {
      h5::Location root = h5::open_file(path, h5::Mode::read_write);
      set_extent(root.group("observables").group("pressure"), "value", {hsize_t{1} << log2_rows});
    }
    h5md::Reader r(path);
    const std::string what = refusal([&] { r.series("pressure"); }, path);
    EXPECT_NE(what.find("pressure/value"), std::string::npos) << what;
  }
}
