// Viewport transform: GL 2.1 section 2.11.1, clip -> normalised device -> window coords.
//
// Contract: window x grows to the right and window y grows DOWN (row 0 is the top row),
// the frame llvmpipe rasterizes a window-system buffer in; z maps [-1, 1] to [0, 1].
// w of the result holds 1 / w_clip for perspective-correct interpolation. The operation
// order is the draw module's: ndc = clip * (1 / w), then ndc * scale + translate, which
// llvmpipe's JIT fuses into one FMA for vertices from the vertex stage (toWindow) and its
// C clipper computes as a multiply and an add for vertices it creates (toWindowUnfused).
// std::fma is correctly rounded everywhere, so both are deterministic.
#ifndef FFRASTER_RASTER_VIEWPORT_H
#define FFRASTER_RASTER_VIEWPORT_H

#include <glm/glm.hpp>

#include <cmath>

namespace ffraster {

struct Viewport {
  int width = 1;
  int height = 1;

  glm::vec4 toWindow(const glm::vec4& clip) const {
    const float one_over_w = 1.0f / clip.w;
    const float x = clip.x * one_over_w, y = clip.y * one_over_w, z = clip.z * one_over_w;
    return {std::fma(x, scaleX(), translateX()), std::fma(y, scaleY(), translateY()),
            std::fma(z, 0.5f, 0.5f), one_over_w};
  }

  glm::vec4 toWindowUnfused(const glm::vec4& clip) const {
    const float one_over_w = 1.0f / clip.w;
    const float x = clip.x * one_over_w, y = clip.y * one_over_w, z = clip.z * one_over_w;
    return {x * scaleX() + translateX(), y * scaleY() + translateY(), z * 0.5f + 0.5f, one_over_w};
  }

  // The scale and translation toWindow applies to x and y (for vectorised copies of it).
  struct Transform {
    float scale_x, scale_y, translate_x, translate_y;
  };
  Transform transform() const { return {scaleX(), scaleY(), translateX(), translateY()}; }

 private:
  float scaleX() const { return 0.5f * float(width); }
  float scaleY() const { return -0.5f * float(height); }  // y down: row 0 on top
  float translateX() const { return 0.5f * float(width); }
  float translateY() const { return 0.5f * float(height); }
};

}  // namespace ffraster

#endif  // FFRASTER_RASTER_VIEWPORT_H
