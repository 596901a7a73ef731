#include "dr_strategy/sim/gl_context.hpp"

#include <GL/osmesa.h>

#include <cstdlib>
#include <stdexcept>
#include <string>

namespace drs::sim {

namespace {
thread_local void* g_current = nullptr;
}

GlContext::GlContext(int width, int height) : width_(width), height_(height) {
  if (width < 1 || height < 1 || width > 4096 || height > 4096)
    throw std::runtime_error("GlContext: bad size " + std::to_string(width) + "x" + std::to_string(height));
  // llvmpipe's worker threads cost more than they give at 64x64: render on the calling thread
  // unless the user chose otherwise. Must be set before the driver starts (first context).
  setenv("LP_NUM_THREADS", "0", 0);
  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 0,
                         OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_COMPAT_PROFILE, 0};
  ctx_ = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!ctx_) ctx_ = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  if (!ctx_) throw std::runtime_error("GlContext: OSMesa could not create a context");
  buffer_.assign(static_cast<size_t>(width) * height * 4, 0);
  makeCurrent();
  OSMesaPixelStore(OSMESA_Y_UP, 0);
}

GlContext::~GlContext() {
  if (g_current == ctx_) g_current = nullptr;
  if (ctx_) OSMesaDestroyContext(static_cast<OSMesaContext>(ctx_));
}

void GlContext::makeCurrent() {
  if (g_current == ctx_) return;
  if (!OSMesaMakeCurrent(static_cast<OSMesaContext>(ctx_), buffer_.data(), GL_UNSIGNED_BYTE, width_,
                         height_))
    throw std::runtime_error("GlContext: OSMesaMakeCurrent failed");
  g_current = ctx_;
}

}  // namespace drs::sim
