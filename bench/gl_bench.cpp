// GL bench renderer (see gl_bench.h). The state set-up repeats gl_oracle.cpp's on purpose:
// the oracle draws once and tears its context down, the benchmark must keep the context
// and the uploaded mesh across frames so a frame times only clear + draw + finish.
#define GL_GLEXT_PROTOTYPES 1
#include <bench/gl_bench.h>

#include <tests/oracle/gl_context.h>

#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/glu.h>

#include <stdexcept>

namespace ffraster::bench {

namespace {

void setEnabled(GLenum cap, bool on) { on ? glEnable(cap) : glDisable(cap); }

void setCamera(const Scene& scene) {
  const Camera& c = scene.camera;
  glViewport(0, 0, scene.image.width, scene.image.height);
  glDepthRange(0.0, 1.0);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  if (c.projection == Projection::kOrtho) {
    glOrtho(c.ortho.x, c.ortho.y, c.ortho.z, c.ortho.w, c.near_plane, c.far_plane);
  } else {
    gluPerspective(c.fovy, double(scene.image.width) / double(scene.image.height), c.near_plane,
                   c.far_plane);
  }
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  gluLookAt(c.eye.x, c.eye.y, c.eye.z, c.center.x, c.center.y, c.center.z, c.up.x, c.up.y, c.up.z);
}

void setLight(GLenum id, const SceneLight& l) {
  const float direction[4] = {l.spot_direction.x, l.spot_direction.y, l.spot_direction.z, 0.0f};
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

void setLights(const std::vector<SceneLight>& lights) {
  for (int i = 0; i < 8; ++i) glDisable(GLenum(GL_LIGHT0 + i));
  for (std::size_t i = 0; i < lights.size() && i < 8; ++i) {
    const GLenum id = GLenum(GL_LIGHT0 + i);
    if (lights[i].space == LightSpace::kEye) {
      glPushMatrix();
      glLoadIdentity();
      setLight(id, lights[i]);
      glPopMatrix();
    } else {
      setLight(id, lights[i]);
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

void setLighting(const Scene& scene) {
  glDisable(GL_COLOR_MATERIAL);
  setMaterial(GL_FRONT, scene.material);
  setMaterial(GL_BACK, scene.back_material);
  const LightModel& model = scene.light_model;
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, &model.ambient.x);
  glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, model.local_viewer ? GL_TRUE : GL_FALSE);
  glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, model.two_side ? GL_TRUE : GL_FALSE);
  glLightModeli(GL_LIGHT_MODEL_COLOR_CONTROL, model.color_control == ColorControl::kSeparateSpecularColor
                                                  ? GL_SEPARATE_SPECULAR_COLOR
                                                  : GL_SINGLE_COLOR);
  setEnabled(GL_LIGHTING, scene.state.lighting);
  glColor4fv(&scene.object.color.x);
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
  glDisable(GL_BLEND);
  glDisable(GL_DITHER);
  glDisable(GL_ALPHA_TEST);
  glDisable(GL_FOG);
  glDisable(GL_TEXTURE_2D);
}

}  // namespace

struct GlBenchRenderer::Impl {
  oracle::GlContext context;
  GLuint buffers[3] = {0, 0, 0};  // positions, normals, indices
  GLsizei index_count = 0;
  glm::vec4 clear_color;
  Impl(int w, int h) : context(w, h) {}
};

GlBenchRenderer::GlBenchRenderer(const Scene& scene, const Mesh& mesh)
    : impl_(std::make_unique<Impl>(scene.image.width, scene.image.height)) {
  impl_->clear_color = scene.image.clear_color;
  impl_->index_count = GLsizei(mesh.indices.size());
  setCamera(scene);
  setLights(scene.lights);
  applyModelTransform(scene.object.transform);
  setLighting(scene);
  setRasterState(scene.state);
  // Upload once: a real application keeps its mesh on the "GPU".
  glGenBuffers(3, impl_->buffers);
  glBindBuffer(GL_ARRAY_BUFFER, impl_->buffers[0]);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(mesh.positions.size() * sizeof(glm::vec3)),
               mesh.positions.data(), GL_STATIC_DRAW);
  glVertexPointer(3, GL_FLOAT, 0, nullptr);
  glBindBuffer(GL_ARRAY_BUFFER, impl_->buffers[1]);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(mesh.normals.size() * sizeof(glm::vec3)),
               mesh.normals.data(), GL_STATIC_DRAW);
  glNormalPointer(GL_FLOAT, 0, nullptr);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, impl_->buffers[2]);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(mesh.indices.size() * sizeof(std::uint32_t)),
               mesh.indices.data(), GL_STATIC_DRAW);
  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_NORMAL_ARRAY);
  if (glGetError() != GL_NO_ERROR) throw std::runtime_error("GlBenchRenderer: GL error in set-up");
}

GlBenchRenderer::~GlBenchRenderer() { glDeleteBuffers(3, impl_->buffers); }

void GlBenchRenderer::frame() {
  const glm::vec4& c = impl_->clear_color;
  glClearColor(c.x, c.y, c.z, c.w);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glDrawElements(GL_TRIANGLES, impl_->index_count, GL_UNSIGNED_INT, nullptr);
  glFinish();
}

std::vector<std::uint8_t> GlBenchRenderer::readPixels() const { return impl_->context.readPixels(); }

std::string GlBenchRenderer::renderer() const { return impl_->context.rendererString(); }

}  // namespace ffraster::bench
