// GlContext: the one place the conformance oracle creates an OpenGL context.
//
// Contract: a GlContext is an OSMesa compatibility-profile context (RGBA, 8 bits a channel,
// 24 depth bits, no stencil, no accumulation buffer) made current on a width x height
// colour buffer it owns. The driver is llvmpipe: GALLIUM_DRIVER is set to "llvmpipe"
// before the context is created unless the caller's environment already names a driver
// (rendererString() tells which one was used). readPixels() returns the colour buffer as
// RGBA8 with row 0 the TOP row, the layout of ffraster's Framebuffer. Only one GlContext
// may be current at a time on a thread; the constructor makes it current, the destructor
// releases it. Test-only: the ffraster product never links Mesa.
//
// Moving off OSMesa: upstream Mesa removed OSMesa in 25.1 (Debian 12 ships 22.3, which
// still has it). The replacement keeps this interface and changes only gl_context.cpp:
//   1. eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, NULL)
//      (extension EGL_MESA_platform_surfaceless), eglInitialize;
//   2. eglBindAPI(EGL_OPENGL_API); eglChooseConfig with EGL_RENDERABLE_TYPE =
//      EGL_OPENGL_BIT and EGL_SURFACE_TYPE = 0 (pbuffer-free);
//   3. eglCreateContext with EGL_CONTEXT_OPENGL_PROFILE_MASK =
//      EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT (fixed function needs compatibility),
//      then eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)
//      (EGL_KHR_surfaceless_context);
//   4. render into a framebuffer object with a GL_RGBA8 colour renderbuffer and a
//      GL_DEPTH_COMPONENT24 depth renderbuffer of width x height; readPixels stays as is.
// Caveat for that move: llvmpipe's edge rule for y depends on whether the target is a
// window-system buffer (y flipped by the state tracker) or an FBO; the fill-rule tests in
// conformance_test.cpp would catch a change of convention, so run them after the move.
#ifndef FFRASTER_TESTS_ORACLE_GL_CONTEXT_H
#define FFRASTER_TESTS_ORACLE_GL_CONTEXT_H

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace ffraster::oracle {

class GlContext {
 public:
  // Creates the context and makes it current on a width x height buffer. Throws
  // std::runtime_error when OSMesa cannot create or bind it. verbose: print the
  // GL_RENDERER, GL_VERSION and GL_VENDOR strings to stderr.
  GlContext(int width, int height, bool verbose = false);
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }
  // glGetString(GL_RENDERER), e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  std::string rendererString() const;
  // The colour buffer after glFinish, RGBA8, row 0 = top, width * height * 4 bytes.
  std::vector<std::uint8_t> readPixels() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int width_;
  int height_;
};

// True when rendererString() names llvmpipe (the driver the oracle is meant to run on).
bool isLlvmpipe(const std::string& renderer);

}  // namespace ffraster::oracle

#endif  // FFRASTER_TESTS_ORACLE_GL_CONTEXT_H
