// GlContext implementation on OSMesa (see gl_context.h for the contract and for the move
// to EGL surfaceless once OSMesa is gone).
#include <tests/oracle/gl_context.h>

#include <GL/osmesa.h>
#include <GL/gl.h>

#include <cstdlib>
#include <cstring>
#include <iostream>
#include <stdexcept>

namespace ffraster::oracle {

struct GlContext::Impl {
  OSMesaContext context = nullptr;
  // OSMesa renders into caller-owned memory; we keep it here but never read it directly
  // (readPixels goes through glReadPixels, which an FBO-based EGL version keeps as is).
  std::vector<std::uint8_t> buffer;
};

namespace {

// llvmpipe is the rasterizer ffraster reproduces; softpipe would give other coverage.
void selectLlvmpipe() {
  if (std::getenv("GALLIUM_DRIVER") == nullptr) setenv("GALLIUM_DRIVER", "llvmpipe", 0);
}

const char* glString(GLenum name) {
  const GLubyte* s = glGetString(name);
  return s ? reinterpret_cast<const char*>(s) : "(null)";
}

}  // namespace

GlContext::GlContext(int width, int height, bool verbose)
    : impl_(std::make_unique<Impl>()), width_(width), height_(height) {
  if (width <= 0 || height <= 0) throw std::runtime_error("GlContext: empty buffer size");
  selectLlvmpipe();
  impl_->context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  if (impl_->context == nullptr) throw std::runtime_error("OSMesaCreateContextExt failed");
  impl_->buffer.assign(std::size_t(width) * height * 4, 0);
  if (!OSMesaMakeCurrent(impl_->context, impl_->buffer.data(), GL_UNSIGNED_BYTE, width,
                         height)) {
    OSMesaDestroyContext(impl_->context);
    throw std::runtime_error("OSMesaMakeCurrent failed");
  }
  if (verbose) {
    std::cerr << "oracle GL_RENDERER: " << glString(GL_RENDERER)
              << "\noracle GL_VERSION:  " << glString(GL_VERSION)
              << "\noracle GL_VENDOR:   " << glString(GL_VENDOR) << "\n";
  }
}

GlContext::~GlContext() {
  OSMesaMakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
  OSMesaDestroyContext(impl_->context);
}

std::string GlContext::rendererString() const { return glString(GL_RENDERER); }

std::vector<std::uint8_t> GlContext::readPixels() const {
  glFinish();
  const std::size_t row_bytes = std::size_t(width_) * 4;
  std::vector<std::uint8_t> bottom_first(row_bytes * height_);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, bottom_first.data());
  // GL's row 0 is the bottom row; ffraster's is the top row.
  std::vector<std::uint8_t> top_first(bottom_first.size());
  for (int y = 0; y < height_; ++y) {
    std::memcpy(top_first.data() + std::size_t(y) * row_bytes,
                bottom_first.data() + std::size_t(height_ - 1 - y) * row_bytes, row_bytes);
  }
  return top_first;
}

bool isLlvmpipe(const std::string& renderer) {
  return renderer.find("llvmpipe") != std::string::npos;
}

}  // namespace ffraster::oracle
