// Framebuffer: the colour, depth and AOV buffers a draw writes (GL 2.1 chapter 4).
//
// Contract: colour is RGBA with 8 bits a channel; depth holds 24-bit unsigned normalised
// values in uint32 (cleared to 0xFFFFFF, i.e. 1.0). Row 0 is the TOP row of the image, as
// in a window-system buffer, so pixel (x, y) lives at index y * width + x. The optional
// AOV planes (enabled with enableAovs) receive, per covered pixel, the interpolated
// eye-space normal (renormalised), eye-space position and surface parameters (u, v).
#ifndef FFRASTER_RASTER_FRAMEBUFFER_H
#define FFRASTER_RASTER_FRAMEBUFFER_H

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace ffraster {

inline constexpr std::uint32_t kDepthMax = 0xFFFFFFu;  // 2^24 - 1, a 24-bit depth buffer

struct AovBuffers {
  std::vector<glm::vec3> eye_normal;
  std::vector<glm::vec3> eye_position;
  std::vector<glm::vec2> uv;
};

class Framebuffer {
 public:
  Framebuffer(int width, int height);
  int width() const { return width_; }
  int height() const { return height_; }

  // glClear of the colour (converted to 8 bits like a fragment) and depth (to 1.0).
  void clear(const glm::vec4& clear_color);
  void enableAovs();
  bool hasAovs() const { return has_aovs_; }

  std::uint8_t* colorRow(int y) { return color_.data() + std::size_t(y) * width_ * 4; }
  std::uint32_t* depthRow(int y) { return depth_.data() + std::size_t(y) * width_; }
  const std::vector<std::uint8_t>& color() const { return color_; }
  const std::vector<std::uint32_t>& depth() const { return depth_; }
  AovBuffers& aovs() { return aovs_; }
  const AovBuffers& aovs() const { return aovs_; }

  // Bytes the buffers of a width x height framebuffer take, with or without AOVs.
  static std::uint64_t bytesNeeded(int width, int height, bool with_aovs);

 private:
  int width_;
  int height_;
  std::vector<std::uint8_t> color_;
  std::vector<std::uint32_t> depth_;
  bool has_aovs_ = false;
  AovBuffers aovs_;
};

}  // namespace ffraster

#endif  // FFRASTER_RASTER_FRAMEBUFFER_H
