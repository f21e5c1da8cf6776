// Lighting: the fixed-function lighting equation of GL 2.1 section 2.14.1, with colour
// clamping (2.14.6), evaluated per vertex in eye coordinates.
//
// Contract: VertexLighting is built once per draw from LightingState; it precomputes the
// per-draw constants (light products, the scene colour, normalised directions) the way
// Mesa's fixed-function vertex program builder (ffvertex_prog.c) receives them as state.
// front()/back() take the eye-space vertex position and the eye-space normal as lighting
// uses it (already normalised or rescaled if requested) and return the clamped colours of
// that face. back() lights with the back material and the negated normal (two-sided).
// With GL_SINGLE_COLOR the specular term is in `primary` and `secondary` is (0,0,0,0);
// with GL_SEPARATE_SPECULAR_COLOR it is in `secondary` (alpha 0 there).
// With GL_COLOR_MATERIAL the vertex colour passed in stands for the material colours the
// state names (2.14.3), per face; otherwise it is not read.
// lightLanes is front()/back() for groups of eight vertices (vertex_lanes.h: a Highway
// kernel, lighting_simd.cpp, on CPUs whose target has one), with front()'s / back()'s bits
// in every lane.
#ifndef FFRASTER_RASTER_LIGHTING_H
#define FFRASTER_RASTER_LIGHTING_H

#include <raster/pipeline_state.h>
#include <raster/vertex_lanes.h>

#include <glm/glm.hpp>

#include <array>

namespace ffraster {

struct FaceColors {
  glm::vec4 primary{0.0f};
  glm::vec4 secondary{0.0f};
};

class VertexLighting {
 public:
  explicit VertexLighting(const LightingState& state);
  FaceColors front(const glm::vec3& eye_position, const glm::vec3& eye_normal,
                   const glm::vec4& vertex_color = glm::vec4(1.0f)) const;
  FaceColors back(const glm::vec3& eye_position, const glm::vec3& eye_normal,
                  const glm::vec4& vertex_color = glm::vec4(1.0f)) const;
  bool twoSided() const { return two_sided_; }
  // True when colour material makes some face's lighting read the vertex colour.
  bool readsVertexColor() const { return (tracked_[0] | tracked_[1]) != 0; }
  // Which material colours of a face the vertex colour stands for (a bit each).
  enum TrackedColour : unsigned { kTracksEmission = 1, kTracksAmbient = 2, kTracksDiffuse = 4, kTracksSpecular = 8 };
  // The scene colour reads emission, ambient and diffuse alpha.
  static constexpr unsigned kSceneColourBits = kTracksEmission | kTracksAmbient | kTracksDiffuse;
  // front() (back_face false) or back() of group_count (<= kMaxLaneGroups) groups of eight
  // vertices; only when vertexLanesAvailable().
  void lightLanes(bool back_face, const VertexLanes* groups, int group_count, FaceColorLanes* out) const;

 private:
  friend struct LightingLanesAccess;  // what the lanes kernel reads (lighting_simd.cpp)
  // Per-light constants derived once per draw (the helper lighting.cpp defines them).
  struct PreparedLight {
    bool positional = false;
    bool spot = false;
    bool distance_attenuated = false;  // positional and (k0,k1,k2) != (1,0,0)
    glm::vec3 position{0.0f};        // eye space (positional)
    glm::vec3 direction{0.0f};       // normalised VP for directional lights
    glm::vec3 half_infinite{0.0f};   // normalised (VP + (0,0,1)), directional & infinite viewer
    glm::vec3 spot_direction{0.0f};  // normalised
    float spot_exponent = 0.0f;
    float cos_cutoff = -1.0f;
    glm::vec3 attenuation{1.0f, 0.0f, 0.0f};
    // products with the material of each face: [0] front, [1] back
    std::array<glm::vec3, 2> ambient_product{};
    std::array<glm::vec3, 2> diffuse_product{};
    std::array<glm::vec3, 2> specular_product{};
    // The light's own colours (ambient, diffuse, specular), for the products colour
    // material forms per vertex.
    std::array<glm::vec3, 3> colour{};
  };
  // The unit vector from the vertex to the light and, for positional lights, the
  // reciprocal of the distance (the RSQ result Mesa reuses for attenuation).
  struct LightVector {
    glm::vec3 unit{0.0f};
    float inverse_distance = 0.0f;
  };
  FaceColors lightFace(int face, const glm::vec3& eye_position, const glm::vec3& normal,
                       const glm::vec4& vertex_color) const;
  // The scene colour (rgb, alpha) of a face whose scene colour reads the vertex colour.
  glm::vec4 trackedSceneColour(int face, const glm::vec4& vertex_color) const;
  static LightVector lightVector(const PreparedLight& light, const glm::vec3& eye_position);
  // False when the light has neither a spot cone nor distance attenuation (no factor).
  static bool attenuation(const PreparedLight& light, const LightVector& vp, float* factor);
  glm::vec3 halfVector(const PreparedLight& light, const LightVector& vp,
                       const glm::vec3& eye_direction) const;

  std::array<PreparedLight, kMaxLights> lights_{};
  int light_count_ = 0;
  std::array<glm::vec4, 2> scene_color_{};  // emission + ambient * light model ambient, alpha = diffuse alpha
  std::array<unsigned, 2> tracked_{};       // TrackedColour bits per face
  std::array<Material, 2> materials_{};     // front, back: what trackedSceneColour reads
  glm::vec3 model_ambient_{0.0f};
  std::array<float, 2> shininess_{};
  bool shininess_is_zero_ = true;  // front (and, two-sided, back) shininess both 0
  bool local_viewer_ = false;
  bool two_sided_ = false;
  bool separate_specular_ = false;
};

}  // namespace ffraster

#endif  // FFRASTER_RASTER_LIGHTING_H
