// Texture object and its mipmap chain (see texture_object.h for the rule).
#include <raster/texture_object.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace ffraster {

namespace {

std::vector<TextureLevel> levelLayout(int width, int height) {
  std::vector<TextureLevel> levels;
  std::size_t first = 0;
  for (int w = width, h = height;; w = std::max(1, w / 2), h = std::max(1, h / 2)) {
    levels.push_back({w, h, first});
    first += std::size_t(w) * std::size_t(h);
    if (w == 1 && h == 1) break;
  }
  return levels;
}

// One texel of the next level from the texels of `from` it covers.
void averageTexel(const std::uint8_t* from, int from_width, int from_height, int x, int y,
                  std::uint8_t* out) {
  const bool pair_x = from_width > 1;
  const bool pair_y = from_height > 1;
  const int x0 = pair_x ? 2 * x : x;
  const int y0 = pair_y ? 2 * y : y;
  const std::uint8_t* a = from + (std::size_t(y0) * from_width + x0) * 4;
  const std::uint8_t* b = pair_x ? a + 4 : a + std::size_t(from_width) * 4;
  for (int c = 0; c < 4; ++c) {
    if (pair_x && pair_y) {
      const std::uint8_t* row1 = a + std::size_t(from_width) * 4;
      out[c] = std::uint8_t((a[c] + a[c + 4] + row1[c] + row1[c + 4] + 2) >> 2);
    } else {
      out[c] = std::uint8_t((a[c] + b[c] + 1) >> 1);
    }
  }
}

}  // namespace

int mipmapLevelCount(int width, int height) {
  return static_cast<int>(levelLayout(width, height).size());
}

std::size_t textureBytesNeeded(int width, int height) {
  const std::vector<TextureLevel> levels = levelLayout(width, height);
  const TextureLevel& last = levels.back();
  return (last.first_texel + std::size_t(last.width) * last.height) * 4;
}

TextureObject::TextureObject(int width, int height, const std::uint8_t* level0_rgba) {
  if (width < 1 || height < 1) throw std::invalid_argument("texture size must be at least 1 x 1");
  levels_ = levelLayout(width, height);
  texels_.resize(textureBytesNeeded(width, height));
  std::memcpy(texels_.data(), level0_rgba, std::size_t(width) * height * 4);
  for (std::size_t k = 1; k < levels_.size(); ++k) {
    const TextureLevel& from = levels_[k - 1];
    const TextureLevel& to = levels_[k];
    const std::uint8_t* src = texels_.data() + from.first_texel * 4;
    std::uint8_t* dst = texels_.data() + to.first_texel * 4;
    for (int y = 0; y < to.height; ++y)
      for (int x = 0; x < to.width; ++x)
        averageTexel(src, from.width, from.height, x, y, dst + (std::size_t(y) * to.width + x) * 4);
  }
}

const std::uint8_t* TextureObject::texel(int level_index, int x, int y) const {
  const TextureLevel& l = levels_[level_index];
  return texels_.data() + (l.first_texel + std::size_t(y) * l.width + x) * 4;
}

}  // namespace ffraster
