// Texture object: one RGBA8 GL_TEXTURE_2D image and its mipmap chain.
//
// Contract: level 0 is given bottom row first (row 0 is t = 0), as glTexImage2D takes it,
// 4 bytes a texel (R, G, B, A). The chain is made by the scene format's rule, never read
// from anywhere else: level k + 1 is max(1, w / 2) x max(1, h / 2); each texel is the
// per-channel (a + b + c + d + 2) >> 2 of the 2 x 2 texels of level k it covers, or
// (a + b + 1) >> 1 of the 2 x 1 / 1 x 2 texels where a dimension is already 1; an odd
// last row or column of level k is left out. The chain ends at the 1 x 1 level. All levels
// live in one contiguous array, level after level, rows bottom first, so a sampler can
// address any texel as base + (level offset + y * width + x) * 4.
#ifndef FFRASTER_RASTER_TEXTURE_OBJECT_H
#define FFRASTER_RASTER_TEXTURE_OBJECT_H

#include <cstddef>
#include <cstdint>
#include <vector>

namespace ffraster {

struct TextureLevel {
  int width = 0;
  int height = 0;
  std::size_t first_texel = 0;  // index of texel (0, 0) in TextureObject::texels()
};

class TextureObject {
 public:
  // width, height >= 1; level0_rgba holds width * height * 4 bytes, bottom row first.
  // Throws std::invalid_argument for an empty size.
  TextureObject(int width, int height, const std::uint8_t* level0_rgba);

  int levelCount() const { return static_cast<int>(levels_.size()); }
  const TextureLevel& level(int index) const { return levels_[index]; }
  // All levels, RGBA8 packed, level after level.
  const std::vector<std::uint8_t>& texels() const { return texels_; }
  // The 4 bytes of texel (x, y) of a level (y = 0 is the bottom row).
  const std::uint8_t* texel(int level_index, int x, int y) const;

 private:
  std::vector<TextureLevel> levels_;
  std::vector<std::uint8_t> texels_;
};

// Number of mipmap levels of a width x height texture (1 for 1 x 1).
int mipmapLevelCount(int width, int height);
// Bytes a TextureObject of that size holds (every level), for the memory budget.
std::size_t textureBytesNeeded(int width, int height);

}  // namespace ffraster

#endif  // FFRASTER_RASTER_TEXTURE_OBJECT_H
