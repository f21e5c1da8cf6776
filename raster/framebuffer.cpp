// Framebuffer: see framebuffer.h for the contract.
#include <raster/framebuffer.h>

#include <raster/fragment_output.h>

#include <algorithm>
#include <stdexcept>

namespace ffraster {

Framebuffer::Framebuffer(int width, int height) : width_(width), height_(height) {
  if (width < 1 || height < 1) throw std::invalid_argument("framebuffer size must be positive");
  const std::size_t pixels = std::size_t(width) * std::size_t(height);
  color_.assign(pixels * 4, 0);
  depth_.assign(pixels, kDepthMax);
}

void Framebuffer::clear(const glm::vec4& clear_color) {
  const std::uint8_t rgba[4] = {colorToUnorm8(clear_color.r), colorToUnorm8(clear_color.g),
                                colorToUnorm8(clear_color.b), colorToUnorm8(clear_color.a)};
  for (std::size_t i = 0; i < color_.size(); i += 4) std::copy(rgba, rgba + 4, &color_[i]);
  std::fill(depth_.begin(), depth_.end(), kDepthMax);
  if (has_aovs_) {
    std::fill(aovs_.eye_normal.begin(), aovs_.eye_normal.end(), glm::vec3(0.0f));
    std::fill(aovs_.eye_position.begin(), aovs_.eye_position.end(), glm::vec3(0.0f));
    std::fill(aovs_.uv.begin(), aovs_.uv.end(), glm::vec2(0.0f));
  }
}

void Framebuffer::enableAovs() {
  if (has_aovs_) return;
  const std::size_t pixels = std::size_t(width_) * std::size_t(height_);
  aovs_.eye_normal.assign(pixels, glm::vec3(0.0f));
  aovs_.eye_position.assign(pixels, glm::vec3(0.0f));
  aovs_.uv.assign(pixels, glm::vec2(0.0f));
  has_aovs_ = true;
}

std::uint64_t Framebuffer::bytesNeeded(int width, int height, bool with_aovs) {
  const std::uint64_t pixels = std::uint64_t(width) * std::uint64_t(height);
  const std::uint64_t per_pixel = 4 + 4 + (with_aovs ? sizeof(glm::vec3) * 2 + sizeof(glm::vec2) : 0);
  return pixels * per_pixel;
}

}  // namespace ffraster
