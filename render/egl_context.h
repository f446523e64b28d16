#pragma once
// GL contexts the renderer draws into. GlContext is the interface the drawing code needs (make
// current, bind the frame's target, read it back); HeadlessContext implements it with EGL and
// an off-screen multisampled framebuffer, so no X server or window is needed. A window context
// (GLFW/SDL2, for the player) implements the same interface around its default framebuffer.
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace render {

// No EGL display or context, a failed GL call, a missing font or an unwritable file. The CLI
// prints what() and exits 2.
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Pixels read back from GL: RGBA8, rows bottom-up as glReadPixels returns them.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgba;  // width * height * 4 bytes, row 0 is the bottom row

  // Pixel at column x, row y counted from the top [0, 255] x 4.
  const uint8_t* pixelFromTop(int x, int y) const {
    return rgba.data() + (size_t(height - 1 - y) * width + x) * 4;
  }
};

class GlContext {
 public:
  virtual ~GlContext() = default;
  virtual void makeCurrent() = 0;
  // Binds the framebuffer a frame is drawn into and sets the viewport to its size.
  virtual void bindFramebuffer() = 0;
  // Finishes the frame (resolves MSAA) and reads it back.
  virtual Image readPixels() = 0;
  virtual int width() const = 0;
  virtual int height() const = 0;
  // GL_RENDERER and GL_VERSION, the EGL platform and the sample count, for logs.
  virtual std::string description() const = 0;
};

struct HeadlessSettings {
  int width = 1280;  // framebuffer width [px]
  int height = 720;  // framebuffer height [px]
  int samples = 4;   // MSAA samples asked for; clamped to GL_MAX_SAMPLES, 0 or 1: none [-]
};

class HeadlessContext : public GlContext {
 public:
  // Opens an EGL display (surfaceless Mesa platform, else an EGL device, else the default
  // display), a GLES 3.0 context and the off-screen framebuffer. Throws RenderError naming
  // what was tried if none works.
  explicit HeadlessContext(const HeadlessSettings& settings = {});
  // Leaves no context current (make another one current before using GL again).
  ~HeadlessContext() override;
  HeadlessContext(const HeadlessContext&) = delete;
  HeadlessContext& operator=(const HeadlessContext&) = delete;

  void makeCurrent() override;
  void bindFramebuffer() override;
  Image readPixels() override;
  // Resolves the multisampled frame into the single-sampled one readPixels() reads (readPixels
  // does it too; once per frame either way). Public so a benchmark can time it alone.
  void resolve();
  int width() const override { return width_; }
  int height() const override { return height_; }
  std::string description() const override { return description_; }
  int samples() const { return samples_; }  // MSAA samples in use (0: none)

 private:
  struct Egl;
  std::unique_ptr<Egl> egl_;
  int width_ = 0, height_ = 0, samples_ = 0;
  unsigned msaa_fbo_ = 0, msaa_colour_ = 0, msaa_depth_ = 0;
  unsigned resolve_fbo_ = 0, resolve_colour_ = 0;
  bool resolved_ = false;  // the frame since bindFramebuffer() is resolved
  std::string description_;
};

}  // namespace render
