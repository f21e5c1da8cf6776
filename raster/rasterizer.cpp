// Rasterizer (GL 2.1 sections 3.5, 3.9, 4.1.6): see rasterizer.h for the contract.
#include <raster/rasterizer.h>

#include <raster/fragment_output.h>
#include <raster/texture_environment.h>
#include <raster/texture_sampling.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <cstdlib>

#include <raster/cpu_dispatch.h>
#include <raster/rasterizer_simd.h>

namespace ffraster {

namespace {

// The perspective-correct colour of one fragment, colour sum included, in 8 bits.
// The per-fragment helpers are always inlined so the FMA clone of rasterizeTriangle
// evaluates their planes with FMA instructions instead of calls to libm's fmaf (same bits).
[[gnu::always_inline]] inline void shadeColor(const TriangleSetup& setup,
                                              const InterpolationLayout& layout, float px,
                                              float py, float w, std::uint8_t* rgba) {
  for (int k = 0; k < 4; ++k) {
    float c = layout.flat ? setup.color[k].a0 : setup.color[k].at(px, py) * w;
    if (layout.separate_specular) {
      const AttributePlane& secondary = setup.extras->secondary[k];
      const float s = layout.flat ? secondary.a0 : secondary.at(px, py) * w;
      c = c + s;
    }
    rgba[k] = colorToUnorm8(c);
  }
}

[[gnu::always_inline]] inline void writeAovs(const TriangleSetup& setup, float px, float py,
                                             float w, std::size_t index, std::uint32_t object_id,
                                             AovBuffers& aovs) {
  float values[kAovPlanes];
  for (int k = 0; k < kAovPlanes; ++k) values[k] = setup.extras->aov[k].at(px, py) * w;
  glm::vec3 normal(values[0], values[1], values[2]);
  const float length_squared = (normal.x * normal.x + normal.y * normal.y) + normal.z * normal.z;
  if (length_squared > 0.0f) normal = normal * (1.0f / std::sqrt(length_squared));
  aovs.eye_normal[index] = normal;
  aovs.eye_position[index] = glm::vec3(values[3], values[4], values[5]);
  aovs.uv[index] = glm::vec2(values[6], values[7]);
  aovs.object_id[index] = object_id;
  aovs.primitive_id[index] = setup.primitive;
}

// The textured colour of one fragment: the texture environment of the primary colour and
// the texel, then the colour sum with the secondary colour (3.9), in 8 bits.
[[gnu::always_inline]] inline void shadeTexturedColor(const TriangleSetup& setup, const InterpolationLayout& layout,
                                                      TextureEnvMode env_mode, const float texel[4], float px,
                                                      float py, float w, std::uint8_t* rgba) {
  float fragment[4], textured[4];
  for (int k = 0; k < 4; ++k) fragment[k] = layout.flat ? setup.color[k].a0 : setup.color[k].at(px, py) * w;
  applyTextureEnvironment(env_mode, fragment, texel, textured);
  for (int k = 0; k < 4; ++k) {
    float c = textured[k];
    if (layout.separate_specular) {
      const AttributePlane& secondary = setup.extras->secondary[k];
      c = c + (layout.flat ? secondary.a0 : secondary.at(px, py) * w);
    }
    rgba[k] = colorToUnorm8(c);
  }
}

// The sampler's (s, t) of the four fragments of the quad at (qx, qy), covered or not: the
// interpolated s, t and q (planes over w), then s * (1 / q), t * (1 / q) as llvmpipe's
// projective texture instruction computes them. w[i] receives fragment i's w.
[[gnu::always_inline]] inline void quadTexCoords(const TriangleSetup& setup, int qx, int qy, QuadTexCoords& coords,
                                                 float (&w)[4]) {
  const AttributePlane* planes = setup.extras->texcoord;
  for (int i = 0; i < 4; ++i) {
    const float fx = float(qx + (i & 1)), fy = float(qy + (i >> 1));
    w[i] = 1.0f / setup.one_over_w.at(fx, fy);
    const float s = planes[0].at(fx, fy) * w[i];
    const float t = planes[1].at(fx, fy) * w[i];
    const float q = planes[3].at(fx, fy) * w[i];
    const float one_over_q = 1.0f / q;
    coords.s[i] = s * one_over_q;
    coords.t[i] = t * one_over_q;
  }
}

// The portable loop of a textured layout: aligned 2 x 2 quads (even x and y: rows paired
// from the top), each sampled once for its covered fragments.
FFRASTER_FMA_CLONES
void rasterizeRectTextured(const TriangleSetup& setup, const FragmentState& state, int x_begin, int x_end,
                           int y_begin, int y_end, const RasterTarget& target) {
  const TextureState& texture = *state.texture;
  auto inside = [&](int px, int py) {
    if (px < x_begin || px >= x_end || py < y_begin || py >= y_end) return false;
    for (const EdgeFunction& e : setup.edges) {
      if (!(e.c + e.step_x * px + e.step_y * py > 0)) return false;
    }
    return true;
  };
  for (int qy = y_begin & ~1; qy < y_end; qy += 2) {
    for (int qx = x_begin & ~1; qx < x_end; qx += 2) {
      bool covered[4];
      bool any = false;
      for (int i = 0; i < 4; ++i) any |= covered[i] = inside(qx + (i & 1), qy + (i >> 1));
      if (!any) continue;
      QuadTexCoords coords;
      float w[4];
      quadTexCoords(setup, qx, qy, coords, w);
      QuadTexels texels;
      sampleQuad(*texture.object, texture.sampler, coords, texels);
      for (int i = 0; i < 4; ++i) {
        if (!covered[i]) continue;
        const int px = qx + (i & 1), py = qy + (i >> 1);
        const float fx = float(px), fy = float(py);
        const std::size_t at = std::size_t(px - target.x_origin);
        if (state.depth_test) {
          const std::uint32_t depth = depthToUnorm24(setup.z.at(fx, fy));
          const std::uint32_t stored = target.tile_buffer ? tileDepthFromUnorm24(depth) : depth;
          std::uint32_t& depth_at = target.depthRow(py)[at];
          if (!(stored < depth_at)) continue;
          depth_at = stored;
        }
        shadeTexturedColor(setup, state.layout, texture.env_mode, texels.rgba[i], fx, fy, w[i],
                           target.colorRow(py) + at * 4);
        if (state.layout.aovs) {
          assert(target.x_origin == 0 && target.y_origin == 0);  // AOVs: the framebuffer's own planes
          writeAovs(setup, fx, fy, w[i], std::size_t(py) * target.stride + px, state.object_id, *target.aovs);
        }
      }
    }
  }
}

// The portable loop: one pixel at a time, 64-bit edge values. The plane evaluations are
// std::fma calls; the "fma" clone inlines them as FMA instructions, the default clone
// calls libm's correctly rounded fmaf: same bits, and the dispatch is by CPU at load time.
FFRASTER_FMA_CLONES
void rasterizeRectScalar(const TriangleSetup& setup, const FragmentState& state, int x_begin,
                         int x_end, int y_begin, int y_end, const RasterTarget& target) {
  if (state.layout.textured) {
    rasterizeRectTextured(setup, state, x_begin, x_end, y_begin, y_end, target);
    return;
  }
  for (int py = y_begin; py < y_end; ++py) {
    std::int64_t e[3];
    for (int i = 0; i < 3; ++i) {
      e[i] = setup.edges[i].c + setup.edges[i].step_x * x_begin + setup.edges[i].step_y * py;
    }
    std::uint32_t* depth_row = target.depthRow(py);
    std::uint8_t* color_row = target.colorRow(py);
    for (int px = x_begin; px < x_end; ++px) {
      const bool covered = e[0] > 0 && e[1] > 0 && e[2] > 0;
      for (int i = 0; i < 3; ++i) e[i] += setup.edges[i].step_x;
      if (!covered) continue;
      const float fx = float(px), fy = float(py);
      const std::uint32_t depth = depthToUnorm24(setup.z.at(fx, fy));
      const std::size_t at = std::size_t(px - target.x_origin);
      if (state.depth_test) {
        // A tile buffer's encoding keeps the order: the test compares what is stored.
        const std::uint32_t stored = target.tile_buffer ? tileDepthFromUnorm24(depth) : depth;
        if (!(stored < depth_row[at])) continue;
        depth_row[at] = stored;
      }
      const float w = 1.0f / setup.one_over_w.at(fx, fy);
      shadeColor(setup, state.layout, fx, fy, w, color_row + at * 4);
      if (state.layout.aovs) {
        assert(target.x_origin == 0 && target.y_origin == 0);  // AOVs: the framebuffer's own planes
        writeAovs(setup, fx, fy, w, std::size_t(py) * target.stride + px, state.object_id, *target.aovs);
      }
    }
  }
}

}  // namespace

namespace raster_detail {

void rasterizeRectPortable(const TriangleSetup& setup, const FragmentState& state, const PixelRect& r,
                           const RasterTarget& target) {
  rasterizeRectScalar(setup, state, r.x0, r.x1, r.y0, r.y1, target);
}

void rasterizeTrianglePortable(const TriangleSetup& setup, const FragmentState& state, const PixelRect& tile,
                               Framebuffer& framebuffer) {
  PixelRect r;
  if (boundsInTile(setup, tile, r)) {
    rasterizeRectScalar(setup, state, r.x0, r.x1, r.y0, r.y1, framebuffer.prepareRect(r));
  }
}

}  // namespace raster_detail

namespace {

// The triangle's samples in the non-empty rectangle r, whose pending clears are done: the
// SIMD kernel where it applies, else the portable loop.
void rasterizeRect(const TriangleSetup& setup, const FragmentState& state, const PixelRect& r,
                   const RasterTarget& target) {
  if (!raster_detail::rasterizeRectSimd(setup, state, r, target)) {
    rasterizeRectScalar(setup, state, r.x0, r.x1, r.y0, r.y1, target);
  }
}

}  // namespace

void rasterizeTriangle(const TriangleSetup& setup, const FragmentState& state,
                       const PixelRect& tile, Framebuffer& framebuffer) {
  PixelRect r;
  if (raster_detail::boundsInTile(setup, tile, r)) rasterizeRect(setup, state, r, framebuffer.prepareRect(r));
}

PreparedTile prepareTile(const PixelRect& tile, Framebuffer& framebuffer) {
  return {tile, framebuffer.prepareRect(tile)};
}

void rasterizeTriangle(const TriangleSetup& setup, const FragmentState& state, const PreparedTile& tile) {
  PixelRect r;
  if (raster_detail::boundsInTile(setup, tile.rect, r)) rasterizeRect(setup, state, r, tile.target);
}

void rasterizeTriangleLists(const TriangleList* lists, std::size_t list_count, const FragmentState& state,
                            const PreparedTile& tile) {
  if (raster_detail::rasterizeTriangleListsSimd(lists, list_count, state, tile)) return;
  // The kernel declined the lists (AOVs, or no SIMD target): it would decline each of their
  // rectangles too, so they go straight to the portable loop, without a dispatch apiece.
  raster_detail::forEachTriangle(lists, list_count, [&](const TriangleSetup& setup) {
    PixelRect r;
    if (raster_detail::boundsInTile(setup, tile.rect, r)) rasterizeRectScalar(setup, state, r.x0, r.x1, r.y0, r.y1, tile.target);
  });
}

}  // namespace ffraster
