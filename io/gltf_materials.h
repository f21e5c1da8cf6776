// glTF materials as fixed-function materials, from Assimp's import of a .gltf or .glb file.
//
// Contract: gltfMaterials gives one FileMaterial per material of the file (`file_materials`
// of them, as the file's JSON counts them), in the file's order (Assimp's material i is the
// file's materials[i]; the default material Assimp adds after them is not one: primitives
// that use it draw with the scene's material). Each maps
// metallic-roughness to GL's material (docs/models.md says what and why):
//   ambient = diffuse = baseColorFactor (its alpha in diffuse alpha);
//   specular = mix(0.04, base colour, metallic) * (1 - roughness), alpha 1;
//   shininess = 2 / roughness^4 - 2 (the Blinn-Phong exponent of GGX with alpha =
//     roughness^2), clamped to GL's [0, 128];
//   emission = emissiveFactor, alpha 1.
// The base-colour texture (texCoord 0) becomes FileTexture: an external uri as a path,
// percent-decoded and joined to the model's directory; an embedded image (data: URI or
// GLB buffer view: Assimp's "*N" textures) as its encoded bytes; the sampler's filters and
// wraps as GL enums (0 where the file gives none). What a material holds and is not drawn
// (normal, occlusion, metallic-roughness, emissive and other maps; a base-colour texture on
// a second UV set; alphaMode BLEND or MASK; doubleSided) is appended to `not_drawn`, once
// per kind. Refused with MeshFileError: a
// "*N" texture that names no embedded image, or one Assimp decoded to texels (glTF images
// stay encoded), or a factor too large for a float. embeddedImageBytes is what the embedded images take (for the memory limit).
#ifndef FFRASTER_IO_GLTF_MATERIALS_H
#define FFRASTER_IO_GLTF_MATERIALS_H

#include <scene/mesh.h>

#include <cstdint>
#include <string>
#include <vector>

struct aiScene;

namespace ffraster {

std::vector<FileMaterial> gltfMaterials(const std::string& path, const aiScene& scene, std::size_t file_materials,
                                        std::vector<std::string>& not_drawn);
std::uint64_t embeddedImageBytes(const aiScene& scene);
// "%20" -> " ": a glTF uri is a URI reference; Assimp 5.2.5 passes it on undecoded.
std::string percentDecoded(const std::string& uri);

}  // namespace ffraster

#endif  // FFRASTER_IO_GLTF_MATERIALS_H
