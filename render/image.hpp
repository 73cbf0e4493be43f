// An 8-bit RGBA image, top row first (the order of PNG files), and its PNG I/O (libpng).
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace granular::render {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4
  std::array<std::uint8_t, 4> at(int column, int row) const {
    const std::size_t k = 4 * (std::size_t(row) * std::size_t(width) + std::size_t(column));
    return {rgba[k], rgba[k + 1], rgba[k + 2], rgba[k + 3]};
  }
};

// Throws std::runtime_error naming the file on failure.
void write_png(const std::string& path, const Image& image);
Image read_png(const std::string& path);

}  // namespace granular::render
