// Lighting: GL 2.1 per-vertex lighting (2.14.1) with colour clamping (2.14.6), evaluated
// in the operation order of the vertex program Mesa 22.3 builds for fixed function
// (src/mesa/main/ffvertex_prog.c, build_lighting / calculate_light_attenuation), as
// llvmpipe runs it: binary32, every operation rounded on its own (no FMA).
//
// Contract (see lighting.h): VertexLighting precomputes per draw what Mesa hands the
// program as state (prog_statevars.c), on the CPU in float:
//   * scene colour      = light-model ambient * material ambient + material emission,
//                         alpha = material diffuse alpha;
//   * light products    = light colour * material colour (ambient, diffuse, specular);
//   * directional light = its eye position normalised (Mesa's NORMALIZE_3FV: squared
//                         length summed x, y, z; scaled by 1.0f / sqrtf), and the infinite
//                         viewer half vector normalize(normalize(P) + (0,0,1)) likewise;
//   * spot direction    = normalised the same way; cos cutoff = float(cos(float(c*pi/180)))
//                         (Mesa: cosf of the cutoff in radians; here detCos in double).
// Per vertex and face, for each enabled light in index order (program arithmetic):
//   DP3(a,b) = fma(ax, bx, fma(ay, by, az*bz))   (NIR's scalar lowering of fdot3, last
//   channel first, fused as llvmpipe does on an FMA CPU); RSQ(x) = 1.0f / sqrt(|x|);
//   RCP(x) = 1.0f / x; MAD(a,b,c) = fma(a, b, c).
//   1. VP: directional -> the precomputed unit vector; positional -> VP = P - V,
//      r = RSQ(DP3(VP,VP)), VP = VP * r.
//   2. attenuation, present only for spotlights (cutoff != 180) and for positional lights
//      whose (k0,k1,k2) != (1,0,0):
//      spot = DP3(-VP, s); spot_att = (cos_cutoff < spot ? 1 : 0) * pow(|spot|, exponent);
//      distance: d = RCP(r); one = r * d (not exactly 1); q = DP3((k0,k1,k2),(one,d,d*d));
//      dist_att = RCP(q); att = dist_att * spot_att (or either alone).
//   3. H (only if some shininess in use is non-zero): local viewer ->
//      normalize(VP - normalize(V)); infinite viewer -> precomputed for directional
//      lights, normalize(VP + (0,0,1)) for positional ones (normalize = DP3, RSQ, MUL).
//   4. n_dot_l = DP3(N, VP), n_dot_h = DP3(N, H).
//   5. LIT: diffuse = max(n_dot_l, 0); specular = n_dot_l <= 0 ? 0
//      : pow(max(n_dot_h, 0), clamp(shininess, -128, 128)). With attenuation, both and
//      the ambient weight (1) are multiplied by att.
//      Mesa quirk kept on purpose: when every shininess in use is zero, Mesa fills all of
//      its "dots" register with n_dot_l, so an attenuated light's LIT uses n_dot_l as the
//      exponent: specular = n_dot_l^n_dot_l (not 1). Without attenuation it uses the
//      "degenerate LIT": specular = n_dot_l > 0 ? 1 : 0.
//   6. col0 = MAD(att, ambient, col0) with attenuation, else ambient + col0;
//      col0 = MAD(diffuse, diffuse_product, col0);
//      specular goes by MAD(specular, specular_product, .) into col1 with
//      GL_SEPARATE_SPECULAR_COLOR (col1 starts at 0), else into col0.
// Colour material (2.14.3), as Mesa's program reads it: a tracked material colour is the
// vertex colour; a light product of a tracked colour is formed per vertex (light colour *
// vertex colour, the same single rounding as the CPU's product); where the face's emission,
// ambient or diffuse is tracked, the scene colour is formed per vertex as
// MAD(light-model ambient, ambient, emission), alpha = the diffuse alpha.
// Then col0 and col1 are clamped to [0,1] (NaN -> 0) as llvmpipe's draw module clamps
// vertex colours. Back face: the same with the back material and -N (negating N negates
// both dot products exactly, which is what Mesa's back-face code does).
// GL_LIGHTING itself is not looked at here: the caller decides whether to light.
// Lanes (lighting_simd.cpp, Highway): the same operations per lane in the same order; the
// light loop and every per-draw choice are shared by the lanes, per-vertex choices (N.L > 0,
// N.H > 0, inside the cone, the clamps) are selects between the values the scalar branches
// produce, and pow is detPowfLanes, so every lane has the scalar bits.
#include <raster/lighting.h>

#include <raster/cpu_dispatch.h>

#include <raster/det_math.h>

#include <cmath>

namespace ffraster {
namespace {

constexpr float kSpotCutoffNone = 180.0f;
constexpr float kMaxLitExponent = 128.0f;
const glm::vec3 kEyeZ{0.0f, 0.0f, 1.0f};

// --- The vertex program's arithmetic, one rounding per operation. ---

// llvmpipe fuses the chain into FMAs on a CPU that has them (measured against the
// oracle: conformance scenes with lighting agree on more pixels); std::fma is correctly
// rounded everywhere, so this stays deterministic.
[[gnu::always_inline]] inline float dp3(const glm::vec3& a, const glm::vec3& b) {
  return std::fma(a.x, b.x, std::fma(a.y, b.y, a.z * b.z));
}

[[gnu::always_inline]] inline float rsq(float x) { return 1.0f / std::sqrt(std::fabs(x)); }

[[gnu::always_inline]] inline float rcp(float x) { return 1.0f / x; }

[[gnu::always_inline]] inline glm::vec3 mad(float a, const glm::vec3& b, const glm::vec3& c) {
  return {std::fma(a, b.x, c.x), std::fma(a, b.y, c.y), std::fma(a, b.z, c.z)};
}

[[gnu::always_inline]] inline glm::vec3 normalizeInProgram(const glm::vec3& v) { return v * rsq(dp3(v, v)); }

// --- Mesa's CPU-side state preparation (C float code). ---

// NORMALIZE_3FV: squared length summed left to right; a zero vector stays zero.
glm::vec3 normalizeOnCpu(const glm::vec3& v) {
  const float length_squared = v.x * v.x + v.y * v.y + v.z * v.z;
  if (length_squared == 0.0f) return v;
  const float inverse_length = 1.0f / std::sqrt(length_squared);
  return v * inverse_length;
}

// Mesa: _CosCutoff = cosf(SpotCutoff * M_PI / 180.0), the radians rounded to float.
float cosineOfCutoff(float cutoff_degrees) {
  const float radians = static_cast<float>(static_cast<double>(cutoff_degrees) * kPi / 180.0);
  const float cosine = static_cast<float>(detCos(static_cast<double>(radians)));
  return cosine < 0.0f ? 0.0f : cosine;
}

glm::vec3 rgb(const glm::vec4& colour) { return glm::vec3(colour); }

glm::vec3 lightModelSceneColour(const Material& material, const LightModel& model) {
  const glm::vec3 ambient = rgb(model.ambient) * rgb(material.ambient);
  return ambient + rgb(material.emission);
}

// The TrackedColour bits (lighting.h) glColorMaterial's mode gives a face it applies to.
unsigned trackedBits(ColorMaterialMode mode) {
  using L = VertexLighting;
  switch (mode) {
    case ColorMaterialMode::kEmission: return L::kTracksEmission;
    case ColorMaterialMode::kAmbient: return L::kTracksAmbient;
    case ColorMaterialMode::kDiffuse: return L::kTracksDiffuse;
    case ColorMaterialMode::kSpecular: return L::kTracksSpecular;
    case ColorMaterialMode::kAmbientAndDiffuse: return L::kTracksAmbient | L::kTracksDiffuse;
  }
  return 0;
}

bool hasDistanceAttenuation(const Light& light) {
  return light.constant_attenuation != 1.0f || light.linear_attenuation != 0.0f ||
         light.quadratic_attenuation != 0.0f;
}

[[gnu::always_inline]] inline float clampUnit(float x) {
  if (!(x > 0.0f)) return 0.0f;  // also NaN
  return x < 1.0f ? x : 1.0f;
}

[[gnu::always_inline]] inline glm::vec4 clampUnit(const glm::vec4& colour) {
  return {clampUnit(colour.x), clampUnit(colour.y), clampUnit(colour.z), clampUnit(colour.w)};
}

// The LIT instruction's y (diffuse) and z (specular) results.
struct LitWeights {
  float ambient = 1.0f;
  float diffuse = 0.0f;
  float specular = 0.0f;
};

[[gnu::always_inline]] inline LitWeights lit(float n_dot_l, float n_dot_h, float exponent) {
  LitWeights weights;
  weights.diffuse = n_dot_l > 0.0f ? n_dot_l : 0.0f;
  if (n_dot_l > 0.0f) {
    const float base = n_dot_h > 0.0f ? n_dot_h : 0.0f;
    const float clamped_exponent =
        std::fmax(std::fmin(exponent, kMaxLitExponent), -kMaxLitExponent);
    weights.specular = detPowf(base, clamped_exponent);
  }
  return weights;
}

// Mesa's emit_degenerate_lit, used when no shininess is in use and nothing attenuates.
[[gnu::always_inline]] inline LitWeights degenerateLit(float n_dot_l) {
  LitWeights weights;
  weights.diffuse = n_dot_l > 0.0f ? n_dot_l : 0.0f;
  weights.specular = n_dot_l > 0.0f ? 1.0f : 0.0f;
  return weights;
}

[[gnu::always_inline]] inline LitWeights attenuate(const LitWeights& weights, float attenuation) {
  return {weights.ambient * attenuation, weights.diffuse * attenuation,
          weights.specular * attenuation};
}

}  // namespace

VertexLighting::VertexLighting(const LightingState& state)
    : local_viewer_(state.model.local_viewer),
      two_sided_(state.model.two_side),
      separate_specular_(state.model.color_control == ColorControl::kSeparateSpecularColor) {
  const std::array<const Material*, 2> materials{&state.front_material, &state.back_material};
  materials_ = {state.front_material, state.back_material};
  model_ambient_ = rgb(state.model.ambient);
  const ColorMaterial& tracking = state.color_material;
  if (tracking.enabled) {
    const unsigned bits = trackedBits(tracking.mode);
    if (tracking.face != MaterialFace::kBack) tracked_[0] = bits;
    if (tracking.face != MaterialFace::kFront) tracked_[1] = bits;
  }
  for (int face = 0; face < 2; ++face) {
    const Material& material = *materials[face];
    scene_color_[face] =
        glm::vec4(lightModelSceneColour(material, state.model), material.diffuse.w);
    shininess_[face] = material.shininess;
  }
  // Mesa's material_shininess_is_zero: the back shininess counts only when two-sided.
  shininess_is_zero_ = state.front_material.shininess == 0.0f &&
                       (!two_sided_ || state.back_material.shininess == 0.0f);

  for (const Light& light : state.lights) {
    if (!light.enabled) continue;
    PreparedLight& prepared = lights_[light_count_++];
    prepared.positional = light.eye_position.w != 0.0f;
    prepared.position = glm::vec3(light.eye_position);
    if (!prepared.positional) {
      prepared.direction = normalizeOnCpu(prepared.position);
      prepared.half_infinite = normalizeOnCpu(prepared.direction + kEyeZ);
    }
    prepared.distance_attenuated = prepared.positional && hasDistanceAttenuation(light);
    prepared.attenuation = {light.constant_attenuation, light.linear_attenuation,
                            light.quadratic_attenuation};
    prepared.spot = light.spot_cutoff != kSpotCutoffNone;
    if (prepared.spot) {
      prepared.spot_direction = normalizeOnCpu(light.eye_spot_direction);
      prepared.cos_cutoff = cosineOfCutoff(light.spot_cutoff);
      prepared.spot_exponent = light.spot_exponent;
    }
    for (int face = 0; face < 2; ++face) {
      const Material& material = *materials[face];
      prepared.ambient_product[face] = rgb(light.ambient) * rgb(material.ambient);
      prepared.diffuse_product[face] = rgb(light.diffuse) * rgb(material.diffuse);
      prepared.specular_product[face] = rgb(light.specular) * rgb(material.specular);
    }
    prepared.colour = {rgb(light.ambient), rgb(light.diffuse), rgb(light.specular)};
  }
}

[[gnu::always_inline]] inline VertexLighting::LightVector VertexLighting::lightVector(const PreparedLight& light,
                                                        const glm::vec3& eye_position) {
  LightVector result;
  if (!light.positional) {
    result.unit = light.direction;
    return result;
  }
  const glm::vec3 to_light = light.position - eye_position;
  result.inverse_distance = rsq(dp3(to_light, to_light));
  result.unit = to_light * result.inverse_distance;
  return result;
}

[[gnu::always_inline]] inline bool VertexLighting::attenuation(const PreparedLight& light, const LightVector& vp,
                                 float* factor) {
  if (!light.spot && !light.distance_attenuated) return false;
  float spot_factor = 1.0f;
  if (light.spot) {
    const float spot = dp3(-vp.unit, light.spot_direction);
    const float inside = light.cos_cutoff < spot ? 1.0f : 0.0f;
    spot_factor = inside * detPowf(std::fabs(spot), light.spot_exponent);
  }
  if (!light.distance_attenuated) {
    *factor = spot_factor;
    return true;
  }
  const float distance = rcp(vp.inverse_distance);
  const glm::vec3 powers{vp.inverse_distance * distance, distance, distance * distance};
  const float distance_factor = rcp(dp3(light.attenuation, powers));
  *factor = light.spot ? distance_factor * spot_factor : distance_factor;
  return true;
}

[[gnu::always_inline]] inline glm::vec3 VertexLighting::halfVector(const PreparedLight& light, const LightVector& vp,
                                     const glm::vec3& eye_direction) const {
  if (local_viewer_) return normalizeInProgram(vp.unit - eye_direction);
  if (!light.positional) return light.half_infinite;
  return normalizeInProgram(vp.unit + kEyeZ);
}

// The std::fma calls above are inlined here; the "fma" clone turns them into FMA
// instructions, the default clone calls libm's correctly rounded fmaf: same bits, and
// the dispatch is by CPU at load time (as in rasterizer.cpp).
FFRASTER_FMA_CLONES
glm::vec4 VertexLighting::trackedSceneColour(int face, const glm::vec4& vertex_color) const {
  const unsigned tracked = tracked_[face];
  const Material& material = materials_[face];
  const glm::vec3 ambient = tracked & kTracksAmbient ? rgb(vertex_color) : rgb(material.ambient);
  const glm::vec3 emission = tracked & kTracksEmission ? rgb(vertex_color) : rgb(material.emission);
  const float alpha = tracked & kTracksDiffuse ? vertex_color.w : material.diffuse.w;
  return {std::fma(model_ambient_.x, ambient.x, emission.x), std::fma(model_ambient_.y, ambient.y, emission.y),
          std::fma(model_ambient_.z, ambient.z, emission.z), alpha};
}

FFRASTER_FMA_CLONES
FaceColors VertexLighting::lightFace(int face, const glm::vec3& eye_position, const glm::vec3& normal,
                                     const glm::vec4& vertex_color) const {
  const unsigned tracked = tracked_[face];
  const glm::vec4 scene =
      tracked & kSceneColourBits ? trackedSceneColour(face, vertex_color) : scene_color_[face];
  glm::vec3 col0 = rgb(scene);
  glm::vec3 col1{0.0f};
  const bool needs_half = !shininess_is_zero_;
  const glm::vec3 eye_direction =
      needs_half && local_viewer_ ? normalizeInProgram(eye_position) : glm::vec3(0.0f);

  for (int i = 0; i < light_count_; ++i) {
    const PreparedLight& light = lights_[i];
    const glm::vec3 ambient_product =
        tracked & kTracksAmbient ? light.colour[0] * rgb(vertex_color) : light.ambient_product[face];
    const glm::vec3 diffuse_product =
        tracked & kTracksDiffuse ? light.colour[1] * rgb(vertex_color) : light.diffuse_product[face];
    const glm::vec3 specular_product =
        tracked & kTracksSpecular ? light.colour[2] * rgb(vertex_color) : light.specular_product[face];
    const LightVector vp = lightVector(light, eye_position);
    float att = 1.0f;
    const bool attenuated = attenuation(light, vp, &att);
    const float n_dot_l = dp3(normal, vp.unit);
    const float n_dot_h = needs_half ? dp3(normal, halfVector(light, vp, eye_direction)) : n_dot_l;

    LitWeights weights;
    if (attenuated) {
      // With no shininess in use Mesa's dots register holds n_dot_l in every channel.
      const float exponent = shininess_is_zero_ ? n_dot_l : shininess_[face];
      weights = attenuate(lit(n_dot_l, n_dot_h, exponent), att);
      col0 = mad(weights.ambient, ambient_product, col0);
    } else {
      weights = shininess_is_zero_ ? degenerateLit(n_dot_l)
                                   : lit(n_dot_l, n_dot_h, shininess_[face]);
      col0 = ambient_product + col0;
    }
    col0 = mad(weights.diffuse, diffuse_product, col0);
    if (separate_specular_) {
      col1 = mad(weights.specular, specular_product, col1);
    } else {
      col0 = mad(weights.specular, specular_product, col0);
    }
  }

  FaceColors colors;
  colors.primary = clampUnit(glm::vec4(col0, scene.w));
  if (separate_specular_) colors.secondary = clampUnit(glm::vec4(col1, 0.0f));
  return colors;
}

// Defined after lightFace: a multiversioned function must be declared so before its first use.
FaceColors VertexLighting::front(const glm::vec3& eye_position, const glm::vec3& eye_normal,
                                 const glm::vec4& vertex_color) const {
  return lightFace(0, eye_position, eye_normal, vertex_color);
}

FaceColors VertexLighting::back(const glm::vec3& eye_position, const glm::vec3& eye_normal,
                                const glm::vec4& vertex_color) const {
  return lightFace(1, eye_position, -eye_normal, vertex_color);
}

}  // namespace ffraster
