// VertexLighting::lightLanes: lightFace (lighting.cpp) for groups of eight vertices,
// written once with Highway and chosen by CPU (raster/simd_kernels.h).
//
// Contract (lighting.h): every lane has the bits of front() / back(). Per lane the
// operations are lightFace's, in its order: DP3 as two MulAdd and a Mul (std::fma's single
// rounding, on targets whose MulAdd is fused), RSQ and RCP as an exact square root and
// division, the light loop and every per-draw choice shared by the lanes; the per-vertex
// choices (N.L > 0, N.H > 0, inside the cone, the clamps) are selects between the values
// the scalar branches produce, with the NaN behaviour of lightFace's comparisons (no Min
// or Max, whose NaN rules differ between targets); pow is detPowfLanes.
//
// Per light, the groups go through passes: the light vector and the dot products of
// every group, then the pows (detPowfLanes, itself in passes), then the weights and the
// colour sums; the groups' dependency chains are independent, so a pass over them keeps
// the CPU busy where one group after the other would wait on each chain. Values between
// passes live in lane blocks (a target's vector holds four or eight of a block's lanes).
#include <raster/lighting.h>

#include <raster/det_math_pow_tables.h>
#include <raster/simd_kernels.h>

#include <cmath>
#include <cstddef>

// What the kernel reads of VertexLighting's prepared state (a friend; defined once).
#ifndef FFRASTER_RASTER_LIGHTING_SIMD_ACCESS
#define FFRASTER_RASTER_LIGHTING_SIMD_ACCESS
namespace ffraster {
struct LightingLanesAccess {
  using PreparedLight = VertexLighting::PreparedLight;
  static const PreparedLight& light(const VertexLighting& l, int i) { return l.lights_[i]; }
  static int lightCount(const VertexLighting& l) { return l.light_count_; }
  static const glm::vec4& sceneColor(const VertexLighting& l, int face) { return l.scene_color_[face]; }
  static float shininess(const VertexLighting& l, int face) { return l.shininess_[face]; }
  static bool shininessIsZero(const VertexLighting& l) { return l.shininess_is_zero_; }
  static bool localViewer(const VertexLighting& l) { return l.local_viewer_; }
  static bool separateSpecular(const VertexLighting& l) { return l.separate_specular_; }
  static unsigned tracked(const VertexLighting& l, int face) { return l.tracked_[face]; }
  static const Material& material(const VertexLighting& l, int face) { return l.materials_[face]; }
  static const glm::vec3& modelAmbient(const VertexLighting& l) { return l.model_ambient_; }
};
}  // namespace ffraster
#endif

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "raster/lighting_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include <raster/det_math_pow_lanes.h>

HWY_BEFORE_NAMESPACE();
namespace ffraster {
namespace HWY_NAMESPACE {

#if FFRASTER_SIMD_KERNEL_TARGET
namespace lighting_lanes {
namespace hn = hwy::HWY_NAMESPACE;
using DF = hn::CappedTag<float, kVertexLanes>;
using VF = hn::Vec<DF>;
using Access = LightingLanesAccess;
using PreparedLight = Access::PreparedLight;

constexpr float kMaxLitExponent = 128.0f;

HWY_INLINE VF splat(float v) { return hn::Set(DF(), v); }
HWY_INLINE VF load(const float* p) { return hn::Load(DF(), p); }
HWY_INLINE void store(VF v, float* p) { hn::Store(v, DF(), p); }

// lighting.cpp's program arithmetic on lanes.
HWY_INLINE VF dp3(VF ax, VF ay, VF az, VF bx, VF by, VF bz) {
  return hn::MulAdd(ax, bx, hn::MulAdd(ay, by, hn::Mul(az, bz)));
}
HWY_INLINE VF rsq(VF x) { return hn::Div(splat(1.0f), hn::Sqrt(hn::Abs(x))); }
HWY_INLINE VF rcp(VF x) { return hn::Div(splat(1.0f), x); }
// v * rsq(dp3(v, v)), in place.
HWY_INLINE void normalizeInProgram(VF& x, VF& y, VF& z) {
  const VF r = rsq(dp3(x, y, z, x, y, z));
  x = hn::Mul(x, r);
  y = hn::Mul(y, r);
  z = hn::Mul(z, r);
}
// x > 0 ? x : 0 (NaN -> 0).
HWY_INLINE VF positivePart(VF x) { return hn::IfThenElseZero(hn::Gt(x, hn::Zero(DF())), x); }
// clampUnit: !(x > 0) -> 0, else x < 1 ? x : 1.
HWY_INLINE VF clampUnit(VF x) {
  const VF p = positivePart(x);
  return hn::IfThenElse(hn::Lt(p, splat(1.0f)), p, splat(1.0f));
}
// std::fmax(std::fmin(e, 128), -128): NaN -> 128 as fmin gives.
HWY_INLINE VF clampExponent(VF e) {
  const VF low = hn::IfThenElse(hn::Lt(e, splat(kMaxLitExponent)), e, splat(kMaxLitExponent));
  return hn::IfThenElse(hn::Gt(low, splat(-kMaxLitExponent)), low, splat(-kMaxLitExponent));
}
// An rgb value per lane is three vectors (SVE vectors cannot be members of a struct).
// c = a * b + c per component (lighting.cpp's mad).
HWY_INLINE void mad(VF a, VF br, VF bg, VF bb, VF& c0, VF& c1, VF& c2) {
  c0 = hn::MulAdd(a, br, c0);
  c1 = hn::MulAdd(a, bg, c1);
  c2 = hn::MulAdd(a, bb, c2);
}
// A light product (which: 0 ambient, 1 diffuse, 2 specular) into r, g, b: the per-draw one,
// or with colour material the light's colour times the vertex colour.
HWY_INLINE void lightProduct(const PreparedLight& light, int which, const glm::vec3& per_draw, bool tracked,
                             const VertexLanes& in, std::size_t o, VF& r, VF& g, VF& b) {
  if (!tracked) {
    r = splat(per_draw.x), g = splat(per_draw.y), b = splat(per_draw.z);
    return;
  }
  const glm::vec3& c = light.colour[which];
  r = hn::Mul(splat(c.x), load(in.color.c[0] + o));
  g = hn::Mul(splat(c.y), load(in.color.c[1] + o));
  b = hn::Mul(splat(c.z), load(in.color.c[2] + o));
}
// trackedSceneColour's rgb: MAD(light-model ambient, ambient, emission) per lane.
HWY_INLINE void trackedSceneColour(const VertexLighting& lighting, int face, const VertexLanes& in, std::size_t o,
                                   VF& r, VF& g, VF& b) {
  const unsigned tracked = Access::tracked(lighting, face);
  const Material& material = Access::material(lighting, face);
  const glm::vec3& model = Access::modelAmbient(lighting);
  const bool ambient = tracked & VertexLighting::kTracksAmbient, emission = tracked & VertexLighting::kTracksEmission;
  const auto channel = [&](int c) {
    const VF colour = load(in.color.c[c] + o);
    return hn::MulAdd(splat(model[c]), ambient ? colour : splat(material.ambient[c]),
                      emission ? colour : splat(material.emission[c]));
  };
  r = channel(0);
  g = channel(1);
  b = channel(2);
}

// Per-group values one light's passes hand to each other.
struct Scratch {
  LaneBlock<3> col0[kMaxLaneGroups], col1[kMaxLaneGroups], eye_direction[kMaxLaneGroups];
  LaneBlock<1> n_dot_l[kMaxLaneGroups];
  LaneBlock<1> base[kMaxLaneGroups], exponent[kMaxLaneGroups], lit[kMaxLaneGroups], power[kMaxLaneGroups];
  LaneBlock<1> spot[kMaxLaneGroups], inside[kMaxLaneGroups], spot_exponent[kMaxLaneGroups];
  LaneBlock<1> spot_power[kMaxLaneGroups], all[kMaxLaneGroups], distance_factor[kMaxLaneGroups];
};

// Pass 1 for the lanes at offset o of group g: lightVector, attenuation's dot and distance
// part, halfVector, the dots, and LIT's base and lit lanes.
HWY_INLINE void geometryLanes(const VertexLighting& lighting, const PreparedLight& light, int face,
                              const VertexLanes& in, int g, std::size_t o, Scratch& s) {
  const bool zero_shininess = Access::shininessIsZero(lighting);
  const VF ex = load(in.eye_position.c[0] + o), ey = load(in.eye_position.c[1] + o),
           ez = load(in.eye_position.c[2] + o);
  VF nx = load(in.eye_normal.c[0] + o), ny = load(in.eye_normal.c[1] + o), nz = load(in.eye_normal.c[2] + o);
  if (face == 1) {
    nx = hn::Neg(nx);
    ny = hn::Neg(ny);
    nz = hn::Neg(nz);
  }
  // lightVector: the unit vector to the light and, positional, the reciprocal distance.
  VF ux = splat(light.direction.x), uy = splat(light.direction.y), uz = splat(light.direction.z);
  VF inverse_distance = hn::Zero(DF());
  if (light.positional) {
    const VF tx = hn::Sub(splat(light.position.x), ex), ty = hn::Sub(splat(light.position.y), ey),
             tz = hn::Sub(splat(light.position.z), ez);
    inverse_distance = rsq(dp3(tx, ty, tz, tx, ty, tz));
    ux = hn::Mul(tx, inverse_distance);
    uy = hn::Mul(ty, inverse_distance);
    uz = hn::Mul(tz, inverse_distance);
  }
  if (light.spot) {
    const VF spot = dp3(hn::Neg(ux), hn::Neg(uy), hn::Neg(uz), splat(light.spot_direction.x),
                        splat(light.spot_direction.y), splat(light.spot_direction.z));
    store(hn::IfThenElseZero(hn::Lt(splat(light.cos_cutoff), spot), splat(1.0f)), s.inside[g].c[0] + o);
    store(hn::Abs(spot), s.spot[g].c[0] + o);
  }
  if (light.distance_attenuated) {
    const VF distance = rcp(inverse_distance);
    const VF factor = rcp(dp3(splat(light.attenuation.x), splat(light.attenuation.y), splat(light.attenuation.z),
                              hn::Mul(inverse_distance, distance), distance, hn::Mul(distance, distance)));
    store(factor, s.distance_factor[g].c[0] + o);
  }
  const VF n_dot_l = dp3(nx, ny, nz, ux, uy, uz);
  VF n_dot_h = n_dot_l;
  if (!zero_shininess) {
    // halfVector: local viewer, precomputed (directional), or normalize(VP + (0,0,1)).
    VF hx, hy, hz;
    if (Access::localViewer(lighting)) {
      hx = hn::Sub(ux, load(s.eye_direction[g].c[0] + o));
      hy = hn::Sub(uy, load(s.eye_direction[g].c[1] + o));
      hz = hn::Sub(uz, load(s.eye_direction[g].c[2] + o));
      normalizeInProgram(hx, hy, hz);
    } else if (!light.positional) {
      hx = splat(light.half_infinite.x), hy = splat(light.half_infinite.y), hz = splat(light.half_infinite.z);
    } else {
      hx = hn::Add(ux, splat(0.0f)), hy = hn::Add(uy, splat(0.0f)), hz = hn::Add(uz, splat(1.0f));
      normalizeInProgram(hx, hy, hz);
    }
    n_dot_h = dp3(nx, ny, nz, hx, hy, hz);
  }
  store(n_dot_l, s.n_dot_l[g].c[0] + o);
  store(hn::VecFromMask(DF(), hn::Gt(n_dot_l, hn::Zero(DF()))), s.lit[g].c[0] + o);
  store(positivePart(n_dot_h), s.base[g].c[0] + o);
  // With no shininess in use Mesa's dots register holds N.L in every channel.
  if (zero_shininess) store(clampExponent(n_dot_l), s.exponent[g].c[0] + o);
}

// Pass 3 for the lanes at offset o of group g: the attenuation factor, LIT's weights and
// the colour sums (lightFace's loop body).
HWY_INLINE void accumulateLanes(const VertexLighting& lighting, const PreparedLight& light, int face,
                                const VertexLanes& in, int g, std::size_t o, Scratch& s) {
  const unsigned tracked = Access::tracked(lighting, face);
  const bool attenuated = light.spot || light.distance_attenuated;
  const bool degenerate = Access::shininessIsZero(lighting) && !attenuated;
  const VF n_dot_l = load(s.n_dot_l[g].c[0] + o);
  const auto lit = hn::Gt(n_dot_l, hn::Zero(DF()));
  VF ambient = splat(1.0f);
  VF diffuse = hn::IfThenElseZero(lit, n_dot_l);
  VF specular = hn::IfThenElseZero(lit, degenerate ? splat(1.0f) : load(s.power[g].c[0] + o));
  // The colour sums in registers for this light's terms.
  LaneBlock<3>& sum0 = s.col0[g];
  VF r0 = load(sum0.c[0] + o), g0 = load(sum0.c[1] + o), b0 = load(sum0.c[2] + o);
  if (attenuated) {
    VF att = light.spot ? hn::Mul(load(s.inside[g].c[0] + o), load(s.spot_power[g].c[0] + o)) : splat(1.0f);
    if (light.distance_attenuated) {
      const VF distance_factor = load(s.distance_factor[g].c[0] + o);
      att = light.spot ? hn::Mul(distance_factor, att) : distance_factor;
    }
    ambient = hn::Mul(ambient, att);
    diffuse = hn::Mul(diffuse, att);
    specular = hn::Mul(specular, att);
  }
  VF pr, pg, pb;  // each product in turn
  lightProduct(light, 0, light.ambient_product[face], tracked & VertexLighting::kTracksAmbient, in, o, pr, pg, pb);
  if (attenuated) {
    mad(ambient, pr, pg, pb, r0, g0, b0);
  } else {
    r0 = hn::Add(pr, r0);
    g0 = hn::Add(pg, g0);
    b0 = hn::Add(pb, b0);
  }
  lightProduct(light, 1, light.diffuse_product[face], tracked & VertexLighting::kTracksDiffuse, in, o, pr, pg, pb);
  mad(diffuse, pr, pg, pb, r0, g0, b0);
  lightProduct(light, 2, light.specular_product[face], tracked & VertexLighting::kTracksSpecular, in, o, pr, pg, pb);
  if (Access::separateSpecular(lighting)) {
    LaneBlock<3>& sum1 = s.col1[g];
    VF r1 = load(sum1.c[0] + o), g1 = load(sum1.c[1] + o), b1 = load(sum1.c[2] + o);
    mad(specular, pr, pg, pb, r1, g1, b1);
    store(r1, sum1.c[0] + o);
    store(g1, sum1.c[1] + o);
    store(b1, sum1.c[2] + o);
  } else {
    mad(specular, pr, pg, pb, r0, g0, b0);
  }
  store(r0, sum0.c[0] + o);
  store(g0, sum0.c[1] + o);
  store(b0, sum0.c[2] + o);
}

// clampUnit of rgb and alpha into one rgba block.
HWY_INLINE void storeColour(const LaneBlock<3>& rgb, VF alpha, std::size_t o, LaneBlock<4>& out) {
  for (int c = 0; c < 3; ++c) store(clampUnit(load(rgb.c[c] + o)), out.c[c] + o);
  store(clampUnit(alpha), out.c[3] + o);
}

}  // namespace lighting_lanes
#endif  // FFRASTER_SIMD_KERNEL_TARGET

void LightLanesSimd(const VertexLighting& lighting, int face, const VertexLanes* in, int groups, FaceColorLanes* out) {
#if FFRASTER_VERTEX_LANES_VIA_AVX2
  N_AVX2::LightLanesSimd(lighting, face, in, groups, out);
#elif FFRASTER_SIMD_KERNEL_TARGET
  using namespace lighting_lanes;
  const DetPowTables& tables = detPowTables();
  const std::size_t lanes = hn::Lanes(DF());
  Scratch s;
  const bool zero_shininess = Access::shininessIsZero(lighting);
  const glm::vec4& scene = Access::sceneColor(lighting, face);
  const float shininess =
      std::fmax(std::fmin(Access::shininess(lighting, face), kMaxLitExponent), -kMaxLitExponent);
  const unsigned tracked = Access::tracked(lighting, face);
  for (int g = 0; g < groups; ++g) {
    for (std::size_t o = 0; o < kVertexLanes; o += lanes) {
      VF r = splat(scene.x), gr = splat(scene.y), b = splat(scene.z);
      if (tracked & VertexLighting::kSceneColourBits) trackedSceneColour(lighting, face, in[g], o, r, gr, b);
      store(r, s.col0[g].c[0] + o);
      store(gr, s.col0[g].c[1] + o);
      store(b, s.col0[g].c[2] + o);
      for (int c = 0; c < 3; ++c) store(hn::Zero(DF()), s.col1[g].c[c] + o);
      VF dx = hn::Zero(DF()), dy = dx, dz = dx;
      if (!zero_shininess && Access::localViewer(lighting)) {
        dx = load(in[g].eye_position.c[0] + o), dy = load(in[g].eye_position.c[1] + o);
        dz = load(in[g].eye_position.c[2] + o);
        normalizeInProgram(dx, dy, dz);
      }
      store(dx, s.eye_direction[g].c[0] + o);
      store(dy, s.eye_direction[g].c[1] + o);
      store(dz, s.eye_direction[g].c[2] + o);
      store(splat(-0.0f), s.all[g].c[0] + o);  // sign bit set: every lane
      if (!zero_shininess) store(splat(shininess), s.exponent[g].c[0] + o);
    }
  }
  for (int i = 0; i < Access::lightCount(lighting); ++i) {
    const PreparedLight& light = Access::light(lighting, i);
    const bool attenuated = light.spot || light.distance_attenuated;
    for (int g = 0; g < groups; ++g) {
      for (std::size_t o = 0; o < kVertexLanes; o += lanes) geometryLanes(lighting, light, face, in[g], g, o, s);
    }
    // Pass 2: the pows of the spot cone and of LIT's specular (only lit lanes count).
    if (light.spot) {
      for (int g = 0; g < groups; ++g) {
        for (std::size_t o = 0; o < kVertexLanes; o += lanes) store(splat(light.spot_exponent), s.spot_exponent[g].c[0] + o);
      }
      detPowfLanes(s.spot, s.spot_exponent, s.all, groups, s.spot_power, tables);
    }
    if (!zero_shininess || attenuated) detPowfLanes(s.base, s.exponent, s.lit, groups, s.power, tables);
    for (int g = 0; g < groups; ++g) {
      for (std::size_t o = 0; o < kVertexLanes; o += lanes) accumulateLanes(lighting, light, face, in[g], g, o, s);
    }
  }
  for (int g = 0; g < groups; ++g) {
    for (std::size_t o = 0; o < kVertexLanes; o += lanes) {
      // The diffuse alpha: the vertex colour's where colour material tracks the diffuse.
      const VF alpha = tracked & VertexLighting::kTracksDiffuse ? load(in[g].color.c[3] + o) : splat(scene.w);
      storeColour(s.col0[g], alpha, o, out[g].primary);
      storeColour(s.col1[g], hn::Zero(DF()), o, out[g].secondary);  // all zero without separate specular
    }
  }
#else
  (void)lighting, (void)face, (void)in, (void)groups, (void)out;
#endif
}

}  // namespace HWY_NAMESPACE
}  // namespace ffraster
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace ffraster {
HWY_EXPORT(LightLanesSimd);

void VertexLighting::lightLanes(bool back_face, const VertexLanes* groups, int group_count,
                                FaceColorLanes* out) const {
  HWY_DYNAMIC_DISPATCH(LightLanesSimd)(*this, back_face ? 1 : 0, groups, group_count, out);
}
}  // namespace ffraster
#endif  // HWY_ONCE
