// Vertex stage (GL 2.1 sections 2.11, 2.14 and 2.15): see vertex_stage.h for the contract.
#include <raster/vertex_stage.h>

#include <raster/cpu_dispatch.h>
#include <raster/raster_vertex.h>
#include <raster/triangle_setup.h>
#include <raster/tuning.h>
#include <raster/vertex_stage_simd.h>

#include <algorithm>
#include <cstddef>
#include <cstring>

namespace ffraster {

void VertexShader::positions(std::size_t first, std::size_t count, glm::vec4* clip) const {
  constexpr std::size_t kStep = 16;
  ShadedVertex shaded[kStep];
  for (std::size_t done = 0; done < count; done += kStep) {
    const std::size_t n = std::min(kStep, count - done);
    shade(first + done, n, shaded);
    for (std::size_t k = 0; k < n; ++k) clip[done + k] = shaded[k].clip;
  }
}

namespace {

void copy4(const glm::vec4& from, float* to) { std::memcpy(to, &from, sizeof from); }

// The colours toRasterVertices copies for the layout; color(face, secondary) gives one (face
// 0 front, 1 back), asked for only when the layout reads it.
template <class Color>
[[gnu::always_inline]] inline void setRasterColors(const InterpolationLayout& layout, const Color& color,
                                                   RasterVertex& r) {
  copy4(color(0, false), &r.varyings[varying::kFrontPrimary]);
  if (layout.separate_specular) copy4(color(0, true), &r.varyings[varying::kFrontSecondary]);
  if (layout.two_sided) {
    copy4(color(1, false), &r.varyings[varying::kBackPrimary]);
    copy4(color(1, true), &r.varyings[varying::kBackSecondary]);
  }
}

// toRasterVertices of shade(first, count) for shade(first, n, ShadedVertex*), through a
// stack buffer of 64.
template <class Shade>
void shadeThroughBuffer(std::size_t count, const Viewport& viewport, const InterpolationLayout& layout,
                        RasterVertex* out, const Shade& shade) {
  constexpr std::size_t kStep = 64;
  ShadedVertex shaded[kStep];
  for (std::size_t done = 0; done < count; done += kStep) {
    const std::size_t n = std::min(kStep, count - done);
    shade(done, n, shaded);
    toRasterVertices(shaded, n, viewport, layout, out + done);
  }
}

}  // namespace

void VertexShader::shadeRaster(std::size_t first, std::size_t count, const Viewport& viewport,
                               const InterpolationLayout& layout, RasterVertex* out) const {
  shadeThroughBuffer(count, viewport, layout, out,
                     [&](std::size_t done, std::size_t n, ShadedVertex* shaded) { shade(first + done, n, shaded); });
}

FFRASTER_FMA_CLONES
void toRasterVertices(const ShadedVertex* shaded, std::size_t count, const Viewport& viewport,
                      const InterpolationLayout& layout, RasterVertex* out) {
  for (std::size_t k = 0; k < count; ++k) {
    const ShadedVertex& v = shaded[k];
    RasterVertex& r = out[k];
    setRasterPosition(v.clip, viewport, r);
    setRasterColors(layout, [&](int face, bool secondary) {
      const FaceColors& colors = face == 0 ? v.front : v.back;
      return secondary ? colors.secondary : colors.primary;
    }, r);
    if (layout.aovs) setRasterVaryings(v, r);
    if (layout.textured) setRasterTexCoord(v.texcoord, r);
  }
}

FixedFunctionVertexProcessing::FixedFunctionVertexProcessing(const PipelineState& state)
    : transform_(state.transform),
      lighting_(state.lighting),
      lighting_enabled_(state.lighting.enabled),
      current_color_(state.current_color),
      texture_matrix_(state.texture.matrix),
      texture_matrix_identity_(state.texture.matrix == glm::mat4(1.0f)) {}

glm::vec4 FixedFunctionVertexProcessing::textureCoordinate(const glm::vec2& st) const {
  const glm::vec4 in(st, 0.0f, 1.0f);
  return texture_matrix_identity_ ? in : transformPoint(texture_matrix_, in);
}

namespace {
float clampUnit(float x) {
  if (!(x > 0.0f)) return 0.0f;  // also NaN
  return x < 1.0f ? x : 1.0f;
}
glm::vec4 clampUnit(const glm::vec4& c) { return {clampUnit(c.x), clampUnit(c.y), clampUnit(c.z), clampUnit(c.w)}; }
}  // namespace

ShadedVertex FixedFunctionVertexProcessing::process(const glm::vec3& object_position,
                                                    const glm::vec3& object_normal, const glm::vec2& uv,
                                                    const glm::vec4* color, const glm::vec2* texcoord) const {
  ShadedVertex out;
  out.texcoord = textureCoordinate(texcoord ? *texcoord : glm::vec2(0.0f));
  const glm::vec4 eye = transform_.eyePosition(object_position);
  out.clip = transform_.clipPosition(object_position);
  out.eye_position = glm::vec3(eye);
  out.eye_normal = transform_.eyeNormal(object_normal);
  out.uv = uv;
  const glm::vec4 vertex_color = color ? *color : current_color_;
  if (lighting_enabled_) {
    out.front = lighting_.front(out.eye_position, out.eye_normal, vertex_color);
    out.back = lighting_.twoSided() ? lighting_.back(out.eye_position, out.eye_normal, vertex_color) : out.front;
  } else {
    out.front.primary = clampUnit(vertex_color);
    out.back = out.front;
  }
  return out;
}

FixedFunctionVertexShader::FixedFunctionVertexShader(const PipelineState& state,
                                                     const VertexArrays& arrays)
    : processing_(state), arrays_(arrays) {}

namespace {

// The current colour in every lane, no secondary colour (lighting off).
void splatColor(const glm::vec4& color, FaceColorLanes& out) {
  const glm::vec4 clamped = clampUnit(color);
  for (int c = 0; c < 4; ++c) {
    std::fill_n(out.primary.c[c], kVertexLanes, clamped[c]);
    std::fill_n(out.secondary.c[c], kVertexLanes, 0.0f);
  }
}

// The vertex colours of a group (`real` of them, the rest padded with the run's first).
void loadColorLanes(const glm::vec4* colors, std::size_t first_of_group, std::size_t first_of_run, int real,
                    LaneBlock<4>& out) {
  for (int i = 0; i < kVertexLanes; ++i) {
    const glm::vec4& c = colors[i < real ? first_of_group + std::size_t(i) : first_of_run];
    for (int k = 0; k < 4; ++k) out.c[k][i] = c[k];
  }
}

// Unlit vertices with a colour array: their clamped colours, no secondary colour.
void unlitColorLanes(const LaneBlock<4>& colors, FaceColorLanes& out) {
  for (int k = 0; k < 4; ++k) {
    for (int i = 0; i < kVertexLanes; ++i) out.primary.c[k][i] = clampUnit(colors.c[k][i]);
    std::fill_n(out.secondary.c[k], kVertexLanes, 0.0f);
  }
}

}  // namespace

// Runs of up to 64 vertices as groups of eight, each stage over all groups of the run; a
// short last group is padded with copies of the run's first vertex, and only its real
// vertices are stored.
template <class Store>
void FixedFunctionVertexProcessing::processLanes(const glm::vec3* positions, const glm::vec3* normals,
                                                 const glm::vec4* colors, std::size_t count,
                                                 Store&& store) const {
  constexpr std::size_t kRun = kMaxLaneGroups * kVertexLanes;
  VertexLanes lanes[kMaxLaneGroups];
  FaceColorLanes front[kMaxLaneGroups], back[kMaxLaneGroups];
  // The vertex colour goes into the lanes where something reads it.
  const bool lit_reads_color = lighting_enabled_ && lighting_.readsVertexColor();
  const bool unlit_colors = !lighting_enabled_ && colors;
  if (!lighting_enabled_ && !colors) {
    for (FaceColorLanes& group : front) splatColor(current_color_, group);
  }
  if (lit_reads_color && !colors) {
    for (VertexLanes& group : lanes) {
      for (int k = 0; k < 4; ++k) std::fill_n(group.color.c[k], kVertexLanes, current_color_[k]);
    }
  }
  const bool two_sided = lighting_enabled_ && lighting_.twoSided();
  for (std::size_t first = 0; first < count; first += kRun) {
    const std::size_t n = std::min(kRun, count - first);
    const int groups = static_cast<int>((n + kVertexLanes - 1) / kVertexLanes);
    const std::size_t full = n / kVertexLanes;
    for (std::size_t g = 0; g < full; ++g) {
      const std::size_t k = first + g * kVertexLanes;
      transform_.transformLanes(positions + k, normals + k, lanes[g]);
    }
    const std::size_t tail = n - full * kVertexLanes;
    if (tail != 0) {
      const std::size_t k = first + full * kVertexLanes;
      glm::vec3 padded_p[kVertexLanes], padded_n[kVertexLanes];
      for (std::size_t i = 0; i < kVertexLanes; ++i) {
        const std::size_t from = i < tail ? k + i : first;
        padded_p[i] = positions[from];
        padded_n[i] = normals[from];
      }
      transform_.transformLanes(padded_p, padded_n, lanes[full]);
    }
    if (colors && (lit_reads_color || unlit_colors)) {
      for (int g = 0; g < groups; ++g) {
        const std::size_t k = first + std::size_t(g) * kVertexLanes;
        const int real = static_cast<int>(std::min<std::size_t>(kVertexLanes, n - std::size_t(g) * kVertexLanes));
        loadColorLanes(colors, k, first, real, lanes[g].color);
        if (unlit_colors) unlitColorLanes(lanes[g].color, front[g]);
      }
    }
    if (lighting_enabled_) {
      lighting_.lightLanes(false, lanes, groups, front);
      if (two_sided) lighting_.lightLanes(true, lanes, groups, back);
    }
    const FaceColorLanes* back_colors = two_sided ? back : front;
    for (int g = 0; g < groups; ++g) {
      const std::size_t k = first + std::size_t(g) * kVertexLanes;
      const int real = static_cast<int>(std::min<std::size_t>(kVertexLanes, n - std::size_t(g) * kVertexLanes));
      store(k, real, lanes[g], front[g], back_colors[g]);
    }
  }
}

void FixedFunctionVertexProcessing::processBatch(const glm::vec3* positions, const glm::vec3* normals,
                                                 const glm::vec2* uvs, std::size_t count, ShadedVertex* out,
                                                 const glm::vec4* colors, const glm::vec2* texcoords) const {
  if (count >= kShortestLaneRun && vertexLanesAvailable()) {
    processLanes(positions, normals, colors, count,
                 [&](std::size_t k, int real, const VertexLanes& lanes, const FaceColorLanes& front,
                     const FaceColorLanes& back) {
                   stage_detail::storeShadedLanes(lanes, front, back, uvs ? uvs + k : nullptr, real, out + k);
                   for (int i = 0; i < real; ++i) {
                     out[k + i].texcoord = textureCoordinate(texcoords ? texcoords[k + i] : glm::vec2(0.0f));
                   }
                 });
    return;
  }
  for (std::size_t k = 0; k < count; ++k) {
    out[k] = process(positions[k], normals[k], uvs ? uvs[k] : glm::vec2(0.0f), colors ? &colors[k] : nullptr,
                     texcoords ? &texcoords[k] : nullptr);
  }
}

// Every varying a layout reads is in the lanes (with AOVs, the eye values too, and uv from
// the arrays): the raster vertices are written from them.
void FixedFunctionVertexProcessing::processBatchRaster(const glm::vec3* positions, const glm::vec3* normals,
                                                       const glm::vec2* uvs, std::size_t count,
                                                       const Viewport& viewport, const InterpolationLayout& layout,
                                                       RasterVertex* out, const glm::vec4* colors,
                                                       const glm::vec2* texcoords) const {
  if (count >= kShortestLaneRun && vertexLanesAvailable()) {
    processLanes(positions, normals, colors, count,
                 [&](std::size_t k, int real, const VertexLanes& lanes, const FaceColorLanes& front,
                     const FaceColorLanes& back) {
                   stage_detail::storeRasterLanes(lanes, front, back, uvs ? uvs + k : nullptr, real, viewport, layout,
                                                  out + k);
                   if (!layout.textured) return;
                   for (int i = 0; i < real; ++i) {
                     setRasterTexCoord(textureCoordinate(texcoords ? texcoords[k + i] : glm::vec2(0.0f)), out[k + i]);
                   }
                 });
    return;
  }
  shadeThroughBuffer(count, viewport, layout, out, [&](std::size_t done, std::size_t n, ShadedVertex* shaded) {
    processBatch(positions + done, normals + done, uvs ? uvs + done : nullptr, n, shaded,
                 colors ? colors + done : nullptr, texcoords ? texcoords + done : nullptr);
  });
}

void FixedFunctionVertexShader::shade(std::size_t first, std::size_t count,
                                      ShadedVertex* out) const {
  processing_.processBatch(arrays_.positions + first, arrays_.normals + first,
                           arrays_.uvs ? arrays_.uvs + first : nullptr, count, out,
                           arrays_.colors ? arrays_.colors + first : nullptr,
                           arrays_.texcoords ? arrays_.texcoords + first : nullptr);
}

}  // namespace ffraster

namespace ffraster {

void FixedFunctionVertexShader::positions(std::size_t first, std::size_t count,
                                          glm::vec4* clip) const {
  processing_.clipPositions(&arrays_.positions[first], count, clip);
}

void FixedFunctionVertexShader::shadeRaster(std::size_t first, std::size_t count, const Viewport& viewport,
                                            const InterpolationLayout& layout, RasterVertex* out) const {
  processing_.processBatchRaster(arrays_.positions + first, arrays_.normals + first,
                                 arrays_.uvs ? arrays_.uvs + first : nullptr, count, viewport, layout, out,
                                 arrays_.colors ? arrays_.colors + first : nullptr,
                                 arrays_.texcoords ? arrays_.texcoords + first : nullptr);
}

}  // namespace ffraster
