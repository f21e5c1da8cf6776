// GL oracle implementation: one function per group of GL state, called in the order a
// classic fixed-function program sets it (see gl_oracle.h).
#include <tests/oracle/gl_oracle.h>

#include <tests/oracle/gl_context.h>

#include <GL/gl.h>
#include <GL/glu.h>

#include <cstdlib>
#include <stdexcept>
#include <string>

namespace ffraster::oracle {
namespace {

void setEnabled(GLenum cap, bool on) {
  if (on) {
    glEnable(cap);
  } else {
    glDisable(cap);
  }
}

void setViewport(const ImageSettings& image) {
  glViewport(0, 0, image.width, image.height);
  glDepthRange(0.0, 1.0);
}

void clearBuffers(const ImageSettings& image) {
  glClearColor(image.clear_color.x, image.clear_color.y, image.clear_color.z,
               image.clear_color.w);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
}

void loadProjection(const Scene& scene) {
  const Camera& c = scene.camera;
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  if (c.projection == Projection::kOrtho) {
    glOrtho(c.ortho.x, c.ortho.y, c.ortho.z, c.ortho.w, c.near_plane, c.far_plane);
  } else if (c.frustum) {
    const glm::vec4& f = *c.frustum;
    glFrustum(f.x, f.y, f.z, f.w, c.near_plane, c.far_plane);
  } else {
    const double aspect = double(scene.image.width) / double(scene.image.height);
    gluPerspective(c.fovy, aspect, c.near_plane, c.far_plane);
  }
}

void loadView(const Camera& c) {
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  gluLookAt(c.eye.x, c.eye.y, c.eye.z, c.center.x, c.center.y, c.center.z, c.up.x, c.up.y,
            c.up.z);
}

// All parameters of GL_LIGHTi, position and spot direction under the current modelview.
void setLightParameters(GLenum id, const SceneLight& l) {
  const float direction[4] = {l.spot_direction.x, l.spot_direction.y, l.spot_direction.z,
                              0.0f};
  glLightfv(id, GL_AMBIENT, &l.ambient.x);
  glLightfv(id, GL_DIFFUSE, &l.diffuse.x);
  glLightfv(id, GL_SPECULAR, &l.specular.x);
  glLightfv(id, GL_POSITION, &l.position.x);
  glLightfv(id, GL_SPOT_DIRECTION, direction);
  glLightf(id, GL_SPOT_EXPONENT, l.spot_exponent);
  glLightf(id, GL_SPOT_CUTOFF, l.spot_cutoff);
  glLightf(id, GL_CONSTANT_ATTENUATION, l.constant_attenuation);
  glLightf(id, GL_LINEAR_ATTENUATION, l.linear_attenuation);
  glLightf(id, GL_QUADRATIC_ATTENUATION, l.quadratic_attenuation);
  glEnable(id);
}

// Called with the view matrix on the modelview stack: "world" lights take it, "eye"
// lights are given under an identity modelview.
void setLights(const std::vector<SceneLight>& lights) {
  for (int i = 0; i < 8; ++i) glDisable(GLenum(GL_LIGHT0 + i));
  for (std::size_t i = 0; i < lights.size() && i < 8; ++i) {
    const GLenum id = GLenum(GL_LIGHT0 + i);
    if (lights[i].space == LightSpace::kEye) {
      glPushMatrix();
      glLoadIdentity();
      setLightParameters(id, lights[i]);
      glPopMatrix();
    } else {
      setLightParameters(id, lights[i]);
    }
  }
}

void applyModelTransform(const std::vector<TransformOp>& ops) {
  for (const TransformOp& op : ops) {
    const glm::vec4& v = op.values;
    switch (op.kind) {
      case TransformOp::Kind::kRotate: glRotatef(v.x, v.y, v.z, v.w); break;
      case TransformOp::Kind::kTranslate: glTranslatef(v.x, v.y, v.z); break;
      case TransformOp::Kind::kScale: glScalef(v.x, v.y, v.z); break;
    }
  }
}

void setMaterial(GLenum face, const Material& m) {
  glMaterialfv(face, GL_AMBIENT, &m.ambient.x);
  glMaterialfv(face, GL_DIFFUSE, &m.diffuse.x);
  glMaterialfv(face, GL_SPECULAR, &m.specular.x);
  glMaterialfv(face, GL_EMISSION, &m.emission.x);
  glMaterialf(face, GL_SHININESS, m.shininess);
}

void setLightModel(const LightModel& model) {
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, &model.ambient.x);
  glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, model.local_viewer ? GL_TRUE : GL_FALSE);
  glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, model.two_side ? GL_TRUE : GL_FALSE);
  glLightModeli(GL_LIGHT_MODEL_COLOR_CONTROL,
                model.color_control == ColorControl::kSeparateSpecularColor
                    ? GL_SEPARATE_SPECULAR_COLOR
                    : GL_SINGLE_COLOR);
}

void setLighting(const Scene& scene) {
  glDisable(GL_COLOR_MATERIAL);
  setLightModel(scene.light_model);
  setEnabled(GL_LIGHTING, scene.state.lighting);
}

// An object's own state: materials and the current colour (used with lighting off).
void setObjectMaterial(const SurfaceObject& object) {
  setMaterial(GL_FRONT, object.material);
  setMaterial(GL_BACK, object.back_material);
  glColor4fv(&object.color.x);
}

void setRasterState(const SceneState& s) {
  glShadeModel(s.shade_model == ShadeModel::kFlat ? GL_FLAT : GL_SMOOTH);
  glFrontFace(s.front_face == FrontFace::kCw ? GL_CW : GL_CCW);
  setEnabled(GL_CULL_FACE, s.cull_face != CullMode::kNone);
  switch (s.cull_face) {
    case CullMode::kNone: break;
    case CullMode::kBack: glCullFace(GL_BACK); break;
    case CullMode::kFront: glCullFace(GL_FRONT); break;
    case CullMode::kFrontAndBack: glCullFace(GL_FRONT_AND_BACK); break;
  }
  setEnabled(GL_DEPTH_TEST, s.depth_test);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  setEnabled(GL_NORMALIZE, s.normalize);
  setEnabled(GL_RESCALE_NORMAL, s.rescale_normal);
  // Everything else a GL 2.1 context may have on that would change a fragment: off.
  glDisable(GL_BLEND);
  glDisable(GL_DITHER);  // llvmpipe ignores dithering; keep it explicit
  glDisable(GL_ALPHA_TEST);
  glDisable(GL_FOG);
  glDisable(GL_TEXTURE_2D);
  glDisable(GL_POLYGON_SMOOTH);
  glDisable(GL_MULTISAMPLE);
  glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
}

GLenum glFace(MaterialFace face) {
  switch (face) {
    case MaterialFace::kFront: return GL_FRONT;
    case MaterialFace::kBack: return GL_BACK;
    case MaterialFace::kFrontAndBack: break;
  }
  return GL_FRONT_AND_BACK;
}

GLenum glColorMaterialMode(ColorMaterialMode mode) {
  switch (mode) {
    case ColorMaterialMode::kEmission: return GL_EMISSION;
    case ColorMaterialMode::kAmbient: return GL_AMBIENT;
    case ColorMaterialMode::kDiffuse: return GL_DIFFUSE;
    case ColorMaterialMode::kSpecular: return GL_SPECULAR;
    case ColorMaterialMode::kAmbientAndDiffuse: break;
  }
  return GL_AMBIENT_AND_DIFFUSE;
}

// glColorMaterial, enabled after the materials are set (it then overrides the tracked ones).
void setColorMaterial(const ColorMaterial& tracking) {
  glColorMaterial(glFace(tracking.face), glColorMaterialMode(tracking.mode));
  setEnabled(GL_COLOR_MATERIAL, tracking.enabled);
}

// The format's rule, restated here: the scene's state.color_material, else on with GL's
// defaults when the mesh has vertex colours.
ColorMaterial colorMaterialOf(const Scene& scene, const Mesh& mesh) {
  if (scene.state.color_material) return *scene.state.color_material;
  ColorMaterial tracking;
  tracking.enabled = !mesh.colors.empty();
  return tracking;
}

// A draw's file material on both faces, or the object's own materials.
void setDrawMaterial(const SurfaceObject& object, const Mesh& mesh, const MeshDraw& draw) {
  if (draw.material < 0) {
    setMaterial(GL_FRONT, object.material);
    setMaterial(GL_BACK, object.back_material);
  } else {
    setMaterial(GL_FRONT_AND_BACK, mesh.materials.at(std::size_t(draw.material)).material);
  }
}

GLint glMinFilter(MinFilter f) {
  switch (f) {
    case MinFilter::Nearest: return GL_NEAREST;
    case MinFilter::Linear: return GL_LINEAR;
    case MinFilter::NearestMipmapNearest: return GL_NEAREST_MIPMAP_NEAREST;
    case MinFilter::LinearMipmapNearest: return GL_LINEAR_MIPMAP_NEAREST;
    case MinFilter::NearestMipmapLinear: return GL_NEAREST_MIPMAP_LINEAR;
    case MinFilter::LinearMipmapLinear: return GL_LINEAR_MIPMAP_LINEAR;
  }
  return GL_NEAREST;
}

GLint glWrap(TextureWrap w) {
  switch (w) {
    case TextureWrap::Repeat: return GL_REPEAT;
    case TextureWrap::ClampToEdge: return GL_CLAMP_TO_EDGE;
    case TextureWrap::MirroredRepeat: return 0x8370;  // GL_MIRRORED_REPEAT
  }
  return GL_REPEAT;
}

GLint glEnvMode(TextureEnvMode m) {
  switch (m) {
    case TextureEnvMode::Modulate: return GL_MODULATE;
    case TextureEnvMode::Replace: return GL_REPLACE;
    case TextureEnvMode::Decal: return GL_DECAL;
  }
  return GL_REPLACE;
}

// Texture unit 0 for a draw: the texture, its matrix and the mesh's coordinate array.
void setTexturing(const TextureState& texture, const Mesh& mesh) {
  if (mesh.texcoords.size() != mesh.positions.size()) {
    throw std::runtime_error("renderWithOpenGL: a textured mesh needs one texture coordinate per position");
  }
  uploadTexture(*texture.object, texture.sampler, texture.env_mode);
  glMatrixMode(GL_TEXTURE);
  glLoadMatrixf(&texture.matrix[0][0]);
  glMatrixMode(GL_MODELVIEW);
  glEnableClientState(GL_TEXTURE_COORD_ARRAY);
  glTexCoordPointer(2, GL_FLOAT, sizeof(glm::vec2), mesh.texcoords.data());
}

// One glDrawElements per draw of the mesh (one for all its triangles when it has none),
// each after its materials; the colour array where the mesh has vertex colours; the
// texture where there is one.
void drawMesh(const Scene& scene, const SurfaceObject& object, const Mesh& mesh, const TextureState* texture,
              const std::vector<TextureState>* draw_textures) {
  if (mesh.indices.empty()) return;
  if (mesh.normals.size() != mesh.positions.size()) {
    throw std::runtime_error("renderWithOpenGL: mesh needs one normal per position");
  }
  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_NORMAL_ARRAY);
  glVertexPointer(3, GL_FLOAT, sizeof(glm::vec3), mesh.positions.data());
  glNormalPointer(GL_FLOAT, sizeof(glm::vec3), mesh.normals.data());
  if (!mesh.colors.empty()) {
    glEnableClientState(GL_COLOR_ARRAY);
    glColorPointer(4, GL_FLOAT, sizeof(glm::vec4), mesh.colors.data());
  }
  if (texture) setTexturing(*texture, mesh);
  std::vector<MeshDraw> draws = mesh.draws;
  if (draws.empty()) draws.push_back(MeshDraw{0, mesh.indices.size(), -1});
  for (std::size_t k = 0; k < draws.size(); ++k) {
    const MeshDraw& draw = draws[k];
    if (draw_textures && k < draw_textures->size()) {
      const TextureState& own = (*draw_textures)[k];
      if (own.enabled && own.object) {
        setTexturing(own, mesh);
      } else {
        glDisable(GL_TEXTURE_2D);
        glDisableClientState(GL_TEXTURE_COORD_ARRAY);
      }
    }
    glDisable(GL_COLOR_MATERIAL);
    setDrawMaterial(object, mesh, draw);
    glColor4fv(&object.color.x);
    setColorMaterial(colorMaterialOf(scene, mesh));
    glDrawElements(GL_TRIANGLES, GLsizei(draw.index_count), GL_UNSIGNED_INT, mesh.indices.data() + draw.first_index);
  }
  glDisable(GL_COLOR_MATERIAL);
  glDisable(GL_TEXTURE_2D);
  glDisableClientState(GL_TEXTURE_COORD_ARRAY);
  glDisableClientState(GL_COLOR_ARRAY);
  glDisableClientState(GL_NORMAL_ARRAY);
  glDisableClientState(GL_VERTEX_ARRAY);
}

void throwOnGlError(const char* where) {
  const GLenum error = glGetError();
  if (error != GL_NO_ERROR) {
    throw std::runtime_error(std::string("renderWithOpenGL: GL error ") +
                             std::to_string(error) + " after " + where);
  }
}

}  // namespace

void uploadTexture(const TextureObject& texture, const SamplerState& sampler, TextureEnvMode env_mode) {
  glEnable(GL_TEXTURE_2D);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  for (int k = 0; k < texture.levelCount(); ++k) {
    const TextureLevel& l = texture.level(k);
    glTexImage2D(GL_TEXTURE_2D, k, GL_RGBA8, l.width, l.height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                 texture.texels().data() + l.first_texel * 4);
  }
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_BASE_LEVEL, 0);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, texture.levelCount() - 1);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, glMinFilter(sampler.min_filter));
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER,
                  sampler.mag_filter == MagFilter::Linear ? GL_LINEAR : GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, glWrap(sampler.wrap_s));
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, glWrap(sampler.wrap_t));
  glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, glEnvMode(env_mode));
}

void setFixedFunctionState(const Scene& scene) {
  setViewport(scene.image);
  loadProjection(scene);
  loadView(scene.camera);
  setLights(scene.lights);
  applyModelTransform(scene.objects.front().transform);
  setLighting(scene);
  setObjectMaterial(scene.objects.front());
  setRasterState(scene.state);
  throwOnGlError("state set-up");
}

OracleImage renderWithOpenGL(const Scene& scene, const Mesh& mesh,
                             const OracleOptions& options) {
  return renderObjectsWithOpenGL(scene, std::vector<const Mesh*>{&mesh}, options);
}

OracleImage renderObjectsWithOpenGL(const Scene& scene, const std::vector<const Mesh*>& meshes,
                                    const OracleOptions& options) {
  if (meshes.size() > scene.objects.size()) throw std::runtime_error("renderWithOpenGL: more meshes than objects");
  // llvmpipe reads LP_PERF when its screen is made: before the first context.
  bool textured = options.texture != nullptr;
  for (const std::vector<TextureState>& draws : options.draw_textures) {
    for (const TextureState& t : draws) textured = textured || (t.enabled && t.object);
  }
  if (textured) setenv("LP_PERF", "no_rast_linear", 1);
  GlContext context(scene.image.width, scene.image.height, options.verbose);
  clearBuffers(scene.image);
  setViewport(scene.image);
  loadProjection(scene);
  loadView(scene.camera);
  setLights(scene.lights);
  setLighting(scene);
  setRasterState(scene.state);
  throwOnGlError("state set-up");
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    glPushMatrix();  // the view
    applyModelTransform(scene.objects[i].transform);
    drawMesh(scene, scene.objects[i], *meshes[i], options.texture,
             i < options.draw_textures.size() ? &options.draw_textures[i] : nullptr);
    glPopMatrix();
    throwOnGlError("glDrawElements");
  }
  OracleImage image;
  image.width = scene.image.width;
  image.height = scene.image.height;
  image.rgba = context.readPixels();
  image.renderer = context.rendererString();
  return image;
}

}  // namespace ffraster::oracle
