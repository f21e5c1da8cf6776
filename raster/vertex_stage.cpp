// Vertex stage (GL 2.1 sections 2.11, 2.14 and 2.15): see vertex_stage.h for the contract.
#include <raster/vertex_stage.h>

#include <algorithm>
#include <cstddef>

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

FixedFunctionVertexProcessing::FixedFunctionVertexProcessing(const PipelineState& state)
    : transform_(state.transform),
      lighting_(state.lighting),
      lighting_enabled_(state.lighting.enabled),
      current_color_(state.current_color) {}

ShadedVertex FixedFunctionVertexProcessing::process(const glm::vec3& object_position,
                                                    const glm::vec3& object_normal,
                                                    const glm::vec2& uv) const {
  ShadedVertex out;
  const glm::vec4 eye = transform_.eyePosition(object_position);
  out.clip = transform_.clipPosition(object_position);
  out.eye_position = glm::vec3(eye);
  out.eye_normal = transform_.eyeNormal(object_normal);
  out.uv = uv;
  if (lighting_enabled_) {
    out.front = lighting_.front(out.eye_position, out.eye_normal);
    out.back = lighting_.twoSided() ? lighting_.back(out.eye_position, out.eye_normal) : out.front;
  } else {
    out.front.primary = current_color_;
    out.back = out.front;
  }
  return out;
}

FixedFunctionVertexShader::FixedFunctionVertexShader(const PipelineState& state,
                                                     const VertexArrays& arrays)
    : processing_(state), arrays_(arrays) {}

void FixedFunctionVertexProcessing::processBatch(const glm::vec3* positions, const glm::vec3* normals,
                                                 const glm::vec2* uvs, std::size_t count,
                                                 ShadedVertex* out) const {
#if FFRASTER_HAVE_AVX2_VERTEX
  // One or two vertices cost less one at a time than as a padded group of eight, whose
  // dependency chain then has nothing to overlap with.
  constexpr std::size_t kShortestLaneRun = 3;
  if (count >= kShortestLaneRun && vertexLanesAvailable()) {
    processLanes(positions, normals, uvs, count, out);
    return;
  }
#endif
  for (std::size_t k = 0; k < count; ++k) {
    out[k] = process(positions[k], normals[k], uvs ? uvs[k] : glm::vec2(0.0f));
  }
}

void FixedFunctionVertexShader::shade(std::size_t first, std::size_t count,
                                      ShadedVertex* out) const {
  processing_.processBatch(arrays_.positions + first, arrays_.normals + first,
                           arrays_.uvs ? arrays_.uvs + first : nullptr, count, out);
}

}  // namespace ffraster

namespace ffraster {

void FixedFunctionVertexShader::positions(std::size_t first, std::size_t count,
                                          glm::vec4* clip) const {
  processing_.clipPositions(&arrays_.positions[first], count, clip);
}

}  // namespace ffraster

#if FFRASTER_HAVE_AVX2_VERTEX
namespace ffraster {
namespace {

// The output below writes ShadedVertex as 28 consecutive floats.
constexpr int kShadedFloats = 28;
static_assert(sizeof(ShadedVertex) == kShadedFloats * sizeof(float), "ShadedVertex is packed floats");
static_assert(offsetof(ShadedVertex, front) == 4 * sizeof(float), "layout");
static_assert(offsetof(ShadedVertex, back) == 12 * sizeof(float), "layout");
static_assert(offsetof(ShadedVertex, eye_position) == 20 * sizeof(float), "layout");
static_assert(offsetof(ShadedVertex, eye_normal) == 23 * sizeof(float), "layout");
static_assert(offsetof(ShadedVertex, uv) == 26 * sizeof(float), "layout");

// Rows r[c] = component c of lanes 0..7 become r[k] = components 0..7 of lane k.
FFRASTER_LANES_TARGET inline void transpose8(__m256 r[8]) {
  __m256 t[8], s[8];
  for (int i = 0; i < 8; i += 2) {
    t[i] = _mm256_unpacklo_ps(r[i], r[i + 1]);
    t[i + 1] = _mm256_unpackhi_ps(r[i], r[i + 1]);
  }
  for (int i = 0; i < 8; i += 4) {
    s[i] = _mm256_shuffle_ps(t[i], t[i + 2], _MM_SHUFFLE(1, 0, 1, 0));
    s[i + 1] = _mm256_shuffle_ps(t[i], t[i + 2], _MM_SHUFFLE(3, 2, 3, 2));
    s[i + 2] = _mm256_shuffle_ps(t[i + 1], t[i + 3], _MM_SHUFFLE(1, 0, 1, 0));
    s[i + 3] = _mm256_shuffle_ps(t[i + 1], t[i + 3], _MM_SHUFFLE(3, 2, 3, 2));
  }
  for (int i = 0; i < 4; ++i) {
    r[i] = _mm256_permute2f128_ps(s[i], s[i + 4], 0x20);
    r[i + 4] = _mm256_permute2f128_ps(s[i], s[i + 4], 0x31);
  }
}

// Eight components of eight lanes to floats [first, first + 8) of the first `count` vertices.
FFRASTER_LANES_TARGET inline void storeColumns(const float* const components[8], float* out, int first, int count) {
  __m256 r[8];
  for (int c = 0; c < 8; ++c) r[c] = _mm256_load_ps(components[c]);
  transpose8(r);
  for (int k = 0; k < count; ++k) _mm256_storeu_ps(out + k * kShadedFloats + first, r[k]);
}

// The first `count` (at most eight) ShadedVertex records of the lanes; uv (count values)
// may be null, then (0, 0).
FFRASTER_LANES_TARGET void storeShadedLanes(const VertexLanes& v, const FaceColorLanes& front,
                                            const FaceColorLanes& back, const glm::vec2* uv,
                                            int count, ShadedVertex* vertices) {
  float* out = reinterpret_cast<float*>(vertices);
  const float* group0[8] = {v.clip.c[0], v.clip.c[1], v.clip.c[2], v.clip.c[3],
                            front.primary.c[0], front.primary.c[1], front.primary.c[2], front.primary.c[3]};
  const float* group1[8] = {front.secondary.c[0], front.secondary.c[1], front.secondary.c[2], front.secondary.c[3],
                            back.primary.c[0], back.primary.c[1], back.primary.c[2], back.primary.c[3]};
  const float* group2[8] = {back.secondary.c[0], back.secondary.c[1], back.secondary.c[2], back.secondary.c[3],
                            v.eye_position.c[0], v.eye_position.c[1], v.eye_position.c[2], v.eye_normal.c[0]};
  storeColumns(group0, out, 0, count);
  storeColumns(group1, out, 8, count);
  storeColumns(group2, out, 16, count);
  // Floats 24..27: eye_normal.y, eye_normal.z, uv.
  const __m256 ny = _mm256_load_ps(v.eye_normal.c[1]);
  const __m256 nz = _mm256_load_ps(v.eye_normal.c[2]);
  alignas(32) glm::vec2 padded_uv[kVertexLanes] = {};
  if (uv && count < kVertexLanes) {
    std::copy_n(uv, count, padded_uv);
    uv = padded_uv;  // lanes past count are not stored
  }
  const __m256 uv0123 = uv ? _mm256_loadu_ps(&uv[0].x) : _mm256_setzero_ps();
  const __m256 uv4567 = uv ? _mm256_loadu_ps(&uv[4].x) : _mm256_setzero_ps();
  const __m256 uv0145 = _mm256_permute2f128_ps(uv0123, uv4567, 0x20);
  const __m256 uv2367 = _mm256_permute2f128_ps(uv0123, uv4567, 0x31);
  const __m256 n0145 = _mm256_unpacklo_ps(ny, nz);  // y0 z0 y1 z1 | y4 z4 y5 z5
  const __m256 n2367 = _mm256_unpackhi_ps(ny, nz);
  const __m256 v04 = _mm256_shuffle_ps(n0145, uv0145, _MM_SHUFFLE(1, 0, 1, 0));
  const __m256 v15 = _mm256_shuffle_ps(n0145, uv0145, _MM_SHUFFLE(3, 2, 3, 2));
  const __m256 v26 = _mm256_shuffle_ps(n2367, uv2367, _MM_SHUFFLE(1, 0, 1, 0));
  const __m256 v37 = _mm256_shuffle_ps(n2367, uv2367, _MM_SHUFFLE(3, 2, 3, 2));
  const __m256 quads[4] = {v04, v15, v26, v37};
  for (int k = 0; k < 4 && k < count; ++k) _mm_storeu_ps(out + k * kShadedFloats + 24, _mm256_castps256_ps128(quads[k]));
  for (int k = 4; k < count; ++k) _mm_storeu_ps(out + k * kShadedFloats + 24, _mm256_extractf128_ps(quads[k - 4], 1));
}

FFRASTER_LANES_TARGET void splatColor(const glm::vec4& color, FaceColorLanes& out) {
  for (int c = 0; c < 4; ++c) {
    _mm256_store_ps(out.primary.c[c], _mm256_set1_ps(color[c]));
    _mm256_store_ps(out.secondary.c[c], _mm256_setzero_ps());
  }
}

}  // namespace

bool vertexLanesAvailable() {
  return cpuHasAvx2Fma();
}

// Runs of up to 64 vertices as groups of eight, each stage over all groups of the run; a
// short last group is padded with copies of the run's first vertex, and only its real
// vertices are stored.
void FixedFunctionVertexProcessing::processLanes(const glm::vec3* positions, const glm::vec3* normals,
                                                 const glm::vec2* uvs, std::size_t count,
                                                 ShadedVertex* out) const {
  constexpr std::size_t kRun = kMaxLaneGroups * kVertexLanes;
  VertexLanes lanes[kMaxLaneGroups];
  FaceColorLanes front[kMaxLaneGroups], back[kMaxLaneGroups];
  if (!lighting_enabled_) {
    for (FaceColorLanes& colors : front) splatColor(current_color_, colors);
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
    if (lighting_enabled_) {
      lighting_.lightLanes(false, lanes, groups, front);
      if (two_sided) lighting_.lightLanes(true, lanes, groups, back);
    }
    const FaceColorLanes* back_colors = two_sided ? back : front;
    for (int g = 0; g < groups; ++g) {
      const std::size_t k = first + std::size_t(g) * kVertexLanes;
      const int real = static_cast<int>(std::min<std::size_t>(kVertexLanes, n - std::size_t(g) * kVertexLanes));
      storeShadedLanes(lanes[g], front[g], back_colors[g], uvs ? uvs + k : nullptr, real, out + k);
    }
  }
}

}  // namespace ffraster
#else
namespace ffraster {
bool vertexLanesAvailable() { return false; }
}  // namespace ffraster
#endif
