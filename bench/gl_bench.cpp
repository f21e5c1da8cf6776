// GL bench renderer (see gl_bench.h): the oracle's fixed-function state set-up
// (oracle::setFixedFunctionState) on a context and an uploaded mesh kept across frames, so a
// frame times only clear + draw + finish.
#define GL_GLEXT_PROTOTYPES 1
#include <bench/gl_bench.h>

#include <tests/oracle/gl_context.h>
#include <tests/oracle/gl_oracle.h>

#include <GL/gl.h>
#include <GL/glext.h>

#include <malloc.h>

#include <stdexcept>

namespace ffraster::bench {

struct GlBenchRenderer::Impl {
  oracle::GlContext context;
  GLuint buffers[3] = {0, 0, 0};  // positions, normals, indices
  GLsizei index_count = 0;
  glm::vec4 clear_color;
  Impl(int w, int h) : context(w, h) {}
};

void keepFreedMemoryInProcess() {
  if (mallopt(M_MMAP_THRESHOLD, 1 << 30) != 1 || mallopt(M_TRIM_THRESHOLD, 1 << 30) != 1) {
    throw std::runtime_error("mallopt refused the 1 GiB mmap / trim thresholds");
  }
}

GlBenchRenderer::GlBenchRenderer(const Scene& scene, const Mesh& mesh)
    : impl_(std::make_unique<Impl>(scene.image.width, scene.image.height)) {
  impl_->clear_color = scene.image.clear_color;
  impl_->index_count = GLsizei(mesh.indices.size());
  oracle::setFixedFunctionState(scene);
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
