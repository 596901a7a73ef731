#pragma once
// RAII around an OSMesa offscreen context and its RGBA colour buffer. No GL headers here.
#include <cstdint>
#include <vector>

namespace drs::sim {

/// An offscreen OpenGL (compatibility profile) context rendering into its own RGBA buffer,
/// rows top first. Not copyable. Throws std::runtime_error if OSMesa cannot make a context.
class GlContext {
 public:
  /// Creates a width x height context with a 24-bit depth buffer.
  GlContext(int width, int height);
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  /// Binds this context and its buffer to the calling thread (cheap if already bound).
  void makeCurrent();
  /// The colour buffer, width * height * 4 bytes, after glFinish().
  const std::uint8_t* rgba() const { return buffer_.data(); }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  int width_, height_;
  void* ctx_ = nullptr;  // OSMesaContext
  std::vector<std::uint8_t> buffer_;
};

}  // namespace drs::sim
