// Vertex stage: the programmable seam between vertex data and the fixed pipeline
// (GL 2.1 section 2.15 "Vertex Shaders", with fixed-function processing of 2.11 and 2.14
// as one implementation of it).
//
// Contract: a VertexShader turns vertex indices [first, first + count) into ShadedVertex
// records: clip coordinates, the lit colours of both faces, and the eye-space values that
// later stages and the AOVs need. It must be a pure function of the index (it is called
// from several threads and on overlapping ranges) so every path gives the same bits.
// positions() gives exactly the clip coordinates shade() gives for the same indices; the
// pipeline calls it first to cull, then shade() only for vertices of surviving triangles.
// FixedFunctionVertexProcessing::processBatch is process() for a run of vertices: eight
// at a time with the Highway lane kernels where the CPU's target has them (vertex_lanes.h),
// else the scalar process() per vertex; both give the same bits. shadeRaster() is shade()
// followed by toRasterVertices (the raster vertices the pipeline draws from); a shader
// may write them directly, with the same bits, as the fixed-function one does from its
// lanes (no ShadedVertex in between) for layouts without AOVs.
#ifndef FFRASTER_RASTER_VERTEX_STAGE_H
#define FFRASTER_RASTER_VERTEX_STAGE_H

#include <raster/lighting.h>
#include <raster/pipeline_state.h>
#include <raster/vertex_transform.h>

#include <glm/glm.hpp>

#include <cstddef>

namespace ffraster {

struct InterpolationLayout;  // triangle_setup.h
struct RasterVertex;         // raster_vertex.h
struct Viewport;             // viewport.h

// What the rasterizer receives for one vertex.
struct ShadedVertex {
  glm::vec4 clip{0.0f};
  FaceColors front{};
  FaceColors back{};           // equal to front unless two-sided lighting is on
  glm::vec3 eye_position{0.0f};
  glm::vec3 eye_normal{0.0f};  // as used for lighting (after normalize/rescale)
  glm::vec2 uv{0.0f};          // surface parameters, carried for the AOVs
  // (s, t, r, q) after the texture matrix (a textured draw interpolates it).
  glm::vec4 texcoord{0.0f, 0.0f, 0.0f, 1.0f};
};

class VertexShader {
 public:
  virtual ~VertexShader() = default;
  virtual std::size_t vertexCount() const = 0;
  virtual void shade(std::size_t first, std::size_t count, ShadedVertex* out) const = 0;
  // Clip coordinates only; the default shades and keeps the clip coordinates.
  virtual void positions(std::size_t first, std::size_t count, glm::vec4* clip) const;
  // toRasterVertices of shade(first, count): the default shades into a stack buffer.
  virtual void shadeRaster(std::size_t first, std::size_t count, const Viewport& viewport,
                           const InterpolationLayout& layout, RasterVertex* out) const;
  // Whether vertices may differ in colour with lighting off (a colour array). When not,
  // an unlit draw's triangles are filled with one colour, as interpolation would give.
  virtual bool unlitColorsVary() const { return false; }
};

// The raster vertices of shaded vertices (the window positions the pipeline's position
// pass computed: positions() and shade() give the same clip coordinates), with the
// varyings the layout's set-up reads: the front primary colour always, the secondary
// colours with separate specular, the back colours with two-sided lighting, the AOV values
// with AOVs. (The others keep what they held: nothing reads them.)
void toRasterVertices(const ShadedVertex* shaded, std::size_t count, const Viewport& viewport,
                      const InterpolationLayout& layout, RasterVertex* out);

// The fixed-function vertex built-ins a shader may call, as GLSL's ftransform(),
// gl_NormalMatrix and the built-in lighting state would let it: transform, then light.
class FixedFunctionVertexProcessing {
 public:
  explicit FixedFunctionVertexProcessing(const PipelineState& state);
  // color: the vertex's colour (a colour array's entry), or null for the current colour.
  // Unlit, the vertex has that colour; lit, colour material reads it. Vertex colours are
  // clamped to [0, 1] as lit ones are (2.14.6; llvmpipe clamps every vertex colour).
  // texcoord: the vertex's (s, t) (a texture coordinate array's entry), or null for the
  // current texture coordinate (0, 0); see textureCoordinate.
  ShadedVertex process(const glm::vec3& object_position, const glm::vec3& object_normal,
                       const glm::vec2& uv, const glm::vec4* color = nullptr,
                       const glm::vec2* texcoord = nullptr) const;
  // out[k] = process(positions[k], normals[k], uvs ? uvs[k] : (0, 0), colors ? &colors[k] :
  // null, texcoords ? &texcoords[k] : null) for k < count.
  void processBatch(const glm::vec3* positions, const glm::vec3* normals, const glm::vec2* uvs,
                    std::size_t count, ShadedVertex* out, const glm::vec4* colors = nullptr,
                    const glm::vec2* texcoords = nullptr) const;
  // toRasterVertices of processBatch(positions, normals, uvs, count, colors, texcoords).
  void processBatchRaster(const glm::vec3* positions, const glm::vec3* normals, const glm::vec2* uvs,
                          std::size_t count, const Viewport& viewport, const InterpolationLayout& layout,
                          RasterVertex* out, const glm::vec4* colors = nullptr,
                          const glm::vec2* texcoords = nullptr) const;
  // The texture coordinate output of Mesa's fixed-function program for (s, t, 0, 1): the
  // input itself with an identity texture matrix (the program then has no transform), else
  // the matrix applied as a MUL and three unfused MADs, column by column, as the MVP is.
  glm::vec4 textureCoordinate(const glm::vec2& st) const;
  // process(p, ...).clip, without lighting.
  glm::vec4 clipPosition(const glm::vec3& object_position) const {
    return transform_.clipPosition(object_position);
  }
  void clipPositions(const glm::vec3* object_positions, std::size_t count, glm::vec4* clip) const {
    transform_.clipPositions(object_positions, count, clip);
  }

 private:
  // The lanes of each group of eight (of `count`, from vertex 0) to store(group's first
  // vertex, real vertices in it, transform lanes, front colours, back colours).
  template <class Store>
  void processLanes(const glm::vec3* positions, const glm::vec3* normals, const glm::vec4* colors,
                    std::size_t count, Store&& store) const;

  VertexTransform transform_;
  VertexLighting lighting_;
  bool lighting_enabled_;
  glm::vec4 current_color_;
  glm::mat4 texture_matrix_;
  bool texture_matrix_identity_;
};

// Vertex arrays, as glVertexPointer / glNormalPointer / glTexCoordPointer would give them.
struct VertexArrays {
  const glm::vec3* positions = nullptr;
  const glm::vec3* normals = nullptr;
  const glm::vec2* uvs = nullptr;  // optional
  std::size_t count = 0;
  const glm::vec4* colors = nullptr;  // optional (glColorPointer); else the current colour
  // optional (glTexCoordPointer, two floats); else the current texture coordinate (0, 0)
  const glm::vec2* texcoords = nullptr;
};

// Fixed-function vertex processing of vertex arrays.
class FixedFunctionVertexShader final : public VertexShader {
 public:
  FixedFunctionVertexShader(const PipelineState& state, const VertexArrays& arrays);
  std::size_t vertexCount() const override { return arrays_.count; }
  void shade(std::size_t first, std::size_t count, ShadedVertex* out) const override;
  void positions(std::size_t first, std::size_t count, glm::vec4* clip) const override;
  void shadeRaster(std::size_t first, std::size_t count, const Viewport& viewport,
                   const InterpolationLayout& layout, RasterVertex* out) const override;
  bool unlitColorsVary() const override { return arrays_.colors != nullptr; }

 private:
  FixedFunctionVertexProcessing processing_;
  VertexArrays arrays_;
};

}  // namespace ffraster

#endif  // FFRASTER_RASTER_VERTEX_STAGE_H
