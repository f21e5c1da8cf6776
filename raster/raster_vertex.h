// Raster vertex: a shaded vertex after the viewport transform, as primitive assembly,
// clipping and triangle setup exchange it.
//
// Contract: `clip` is the clip-space position, `window` its window position (viewport.h:
// x right, y down, z in [0, 1], w = 1 / w_clip; set inside the frustum only), clipMask()
// the frustum planes the vertex is outside of (clipping.h), `varyings` the values
// interpolated across the triangle in the fixed layout below (colours of both faces, then
// the AOV values).
#ifndef FFRASTER_RASTER_RASTER_VERTEX_H
#define FFRASTER_RASTER_RASTER_VERTEX_H

#include <raster/vertex_stage.h>
#include <raster/viewport.h>

#include <glm/glm.hpp>

#include <cstdint>

namespace ffraster {

namespace varying {
inline constexpr int kFrontPrimary = 0;     // rgba
inline constexpr int kFrontSecondary = 4;   // rgba
inline constexpr int kBackPrimary = 8;      // rgba
inline constexpr int kBackSecondary = 12;   // rgba
inline constexpr int kEyeNormal = 16;       // xyz
inline constexpr int kEyePosition = 19;     // xyz
inline constexpr int kUv = 22;              // uv
inline constexpr int kTexCoord = 24;        // s, t, r, q (textured draws)
inline constexpr int kCount = 28;
}  // namespace varying

// 192 bytes on a 64-byte boundary: what set-up reads of the common layout (window
// position and front primary colour) and what clipping tests (clip) share one line.
struct alignas(64) RasterVertex {
  glm::vec4 clip{0.0f};
  glm::vec4 window{0.0f};
  float varyings[varying::kCount] = {};
};
static_assert(sizeof(RasterVertex) == 192, "three cache lines; the hot fields in the first");

namespace clip_plane {
inline constexpr std::uint32_t kRight = 1u << 0;   // x > w
inline constexpr std::uint32_t kLeft = 1u << 1;    // x < -w
inline constexpr std::uint32_t kTop = 1u << 2;     // y > w
inline constexpr std::uint32_t kBottom = 1u << 3;  // y < -w
inline constexpr std::uint32_t kNear = 1u << 4;    // z < -w
inline constexpr std::uint32_t kFar = 1u << 5;     // z > w
inline constexpr int kCount = 6;
}  // namespace clip_plane

// Which clip planes a clip position is outside of. NaN coordinates count as outside (the
// comparisons are written so NaN fails them). Inline: the position pass calls it per vertex.
inline std::uint32_t computeClipMask(const glm::vec4& c) {
  std::uint32_t mask = 0;
  if (!(c.x <= c.w)) mask |= clip_plane::kRight;
  if (!(c.x + c.w >= 0.0f)) mask |= clip_plane::kLeft;
  if (!(c.y <= c.w)) mask |= clip_plane::kTop;
  if (!(c.y + c.w >= 0.0f)) mask |= clip_plane::kBottom;
  if (!(c.z + c.w >= 0.0f)) mask |= clip_plane::kNear;
  if (!(c.z <= c.w)) mask |= clip_plane::kFar;
  return mask;
}

// The frustum planes a raster vertex is outside of (computed from clip: one compare
// each, cheaper than the bytes it would take to store).
inline std::uint32_t clipMask(const RasterVertex& v) { return computeClipMask(v.clip); }

// The position part of toRasterVertex: clip and (inside the frustum) window.
inline void setRasterPosition(const glm::vec4& clip, const Viewport& viewport, RasterVertex& r) {
  r.clip = clip;
  if (computeClipMask(clip) == 0) r.window = viewport.toWindow(clip);
}

// The texture coordinate varyings (textured layouts).
inline void setRasterTexCoord(const glm::vec4& texcoord, RasterVertex& r) {
  for (int k = 0; k < 4; ++k) r.varyings[varying::kTexCoord + k] = texcoord[k];
}

// The varyings part of toRasterVertex.
inline void setRasterVaryings(const ShadedVertex& v, RasterVertex& r) {
  const glm::vec4 colors[4] = {v.front.primary, v.front.secondary, v.back.primary, v.back.secondary};
  for (int c = 0; c < 4; ++c) {
    for (int k = 0; k < 4; ++k) r.varyings[c * 4 + k] = colors[c][k];
  }
  for (int k = 0; k < 3; ++k) r.varyings[varying::kEyeNormal + k] = v.eye_normal[k];
  for (int k = 0; k < 3; ++k) r.varyings[varying::kEyePosition + k] = v.eye_position[k];
  r.varyings[varying::kUv] = v.uv.x;
  r.varyings[varying::kUv + 1] = v.uv.y;
}

inline RasterVertex toRasterVertex(const ShadedVertex& v, const Viewport& viewport) {
  RasterVertex r;
  setRasterPosition(v.clip, viewport, r);
  setRasterVaryings(v, r);
  setRasterTexCoord(v.texcoord, r);
  return r;
}

}  // namespace ffraster

#endif  // FFRASTER_RASTER_RASTER_VERTEX_H
