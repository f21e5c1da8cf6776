// Mesh: an indexed triangle list with per-vertex positions, normals and surface parameters,
// and what a model file defines for its look: vertex colours, texture coordinates and
// materials.
//
// Contract: triangles are counter-clockwise seen from the front (outside of the torus,
// +z of the plane); `indices` holds three entries per triangle. uv holds the surface
// parameters (u, v) in radians for the torus and in [0, 1] for the plane (the AOVs' uv).
// colors and texcoords are empty or hold one entry per vertex: colours are RGBA in [0, 1]
// (a file's 8-bit channels c as c / 255), texture coordinates (s, t) with GL's origin at the
// image's lower left (a glTF file's t is flipped to 1 - t when read). `draws` splits the
// triangles into the runs a GL program draws with one material each, in order, covering
// every index once; empty means one draw of every index with the scene's material.
#ifndef FFRASTER_SCENE_MESH_H
#define FFRASTER_SCENE_MESH_H

#include <raster/pipeline_state.h>

#include <glm/glm.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace ffraster {

// A base-colour texture a model file names (an MTL map_Kd, a glTF baseColorTexture).
struct FileTexture {
  std::string path;                   // the image file, joined to the model's directory; "" when embedded
  std::vector<std::uint8_t> encoded;  // the image's bytes when the file embeds them (data URI, GLB)
  std::string label;                  // names the image in messages: its path, or "<model>: image <i>"
  // The glTF sampler's values, as GL enums (0: the file gives none, GL's default applies).
  int mag_filter = 0;
  int min_filter = 0;
  int wrap_s = 0;
  int wrap_t = 0;
};

// A material of a model file, as the fixed-function material that draws it
// (docs/models.md: how MTL and glTF materials map to GL's).
struct FileMaterial {
  std::string name;
  Material material{};
  std::optional<FileTexture> base_color_texture;
};

// A run of triangles drawn with one material: one glDrawElements.
struct MeshDraw {
  std::size_t first_index = 0;  // into Mesh::indices, a multiple of 3
  std::size_t index_count = 0;  // a multiple of 3
  int material = -1;            // into Mesh::materials; -1: the scene's material
};

struct Mesh {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;
  std::vector<glm::vec2> uvs;
  std::vector<std::uint32_t> indices;
  std::vector<glm::vec4> colors;
  std::vector<glm::vec2> texcoords;
  std::vector<FileMaterial> materials;
  std::vector<MeshDraw> draws;

  std::size_t vertexCount() const { return positions.size(); }
  std::size_t triangleCount() const { return indices.size() / 3; }
};

}  // namespace ffraster

#endif  // FFRASTER_SCENE_MESH_H
