// GL oracle: a Scene and its Mesh drawn by real OpenGL 2.1 fixed-function calls on Mesa's
// llvmpipe, the reference ffraster's images are compared with.
//
// Contract: renderWithOpenGL reads the Scene on its own, independently of ffraster's
// scene/scene_setup code, and issues what a classic GL 2.1 program would: viewport = whole
// image, clear (colour, depth to 1), gluPerspective or glOrtho, gluLookAt, "world" lights
// right after the lookAt and "eye" lights under an identity modelview, the object's
// light model, shading/culling/depth/normalize state, then for each object, in order,
// under glPushMatrix: its transform ops as glRotatef/glTranslatef/glScalef in list order,
// its materials and colour, its vertex and normal arrays drawn with one
// glDrawElements(GL_TRIANGLES, ..., GL_UNSIGNED_INT), glPopMatrix. The meshes are drawn as
// given (the caller builds them, e.g. with buildMesh or PreparedScene, so both renderers
// see the same vertices). The
// result is RGBA8 with row 0 the top row. Creates and destroys its own GL context (see
// gl_context.h); not thread-safe.
#ifndef FFRASTER_TESTS_ORACLE_GL_ORACLE_H
#define FFRASTER_TESTS_ORACLE_GL_ORACLE_H

#include <raster/pipeline_state.h>
#include <scene/mesh.h>
#include <scene/scene.h>

#include <cstdint>
#include <string>
#include <vector>

namespace ffraster::oracle {

struct OracleImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4, row 0 = top
  std::string renderer;            // glGetString(GL_RENDERER) of the context that drew it
};

struct OracleOptions {
  bool verbose = false;  // print the GL renderer strings
  // Texture unit 0 for every draw (null: untextured): GL_TEXTURE_2D enabled, every level
  // of the object uploaded with glTexImage2D, its filters and wraps, glTexEnv's mode, the
  // matrix loaded under glMatrixMode(GL_TEXTURE), and each mesh's texcoords as a
  // glTexCoordPointer(2, GL_FLOAT) array. The context is then made with
  // LP_PERF=no_rast_linear (llvmpipe's linear rasterizer allows a 1-bit error).
  const TextureState* texture = nullptr;
  // Or per object and draw (mesh.draws' order; one entry for a mesh without draws), as the
  // scene's draws have them (PreparedScene::drawTexture); a disabled entry draws untextured.
  std::vector<std::vector<TextureState>> draw_textures;
};

// The first object of the scene, drawn from `mesh`.
OracleImage renderWithOpenGL(const Scene& scene, const Mesh& mesh,
                             const OracleOptions& options = {});
// Objects 0 .. meshes.size() - 1 of the scene, one draw each.
OracleImage renderObjectsWithOpenGL(const Scene& scene, const std::vector<const Mesh*>& meshes,
                                    const OracleOptions& options = {});

// The texture object's levels, sampler and environment mode on the current context's
// GL_TEXTURE_2D of unit 0, which it enables.
void uploadTexture(const TextureObject& texture, const SamplerState& sampler, TextureEnvMode env_mode);

// The state part of renderWithOpenGL for the current context: viewport, projection,
// view, lights, the first object's model transform and materials, light model and raster
// state; no clear, no draw. The benchmark harness uses it to set up a context it keeps across frames.
void setFixedFunctionState(const Scene& scene);

}  // namespace ffraster::oracle

#endif  // FFRASTER_TESTS_ORACLE_GL_ORACLE_H
