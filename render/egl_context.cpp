#include "render/egl_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GLES3/gl3.h>

#include <algorithm>
#include <sstream>

namespace render {

struct HeadlessContext::Egl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  std::string platform;
};

namespace {

// eglGetPlatformDisplay returns the same display for every caller. It stays initialised for the
// life of the process once opened: eglTerminate would unload Mesa's driver (dlclose), which costs
// the next context a driver load and leaves the driver's own long-lived allocations unreachable,
// so LeakSanitizer reports them with no module to name. Contexts are still destroyed one by one.
std::string eglErrorName(EGLint e) {
  std::ostringstream s;
  s << "EGL error 0x" << std::hex << e;
  return s.str();
}

bool hasExtension(const char* list, const std::string& name) {
  if (!list) return false;
  std::istringstream s(list);
  std::string w;
  while (s >> w)
    if (w == name) return true;
  return false;
}

// Initialises `display`; on failure terminates it and returns false.
bool initialise(EGLDisplay display) {
  if (display == EGL_NO_DISPLAY) return false;
  EGLint major = 0, minor = 0;
  if (eglInitialize(display, &major, &minor) == EGL_TRUE) return true;
  return false;
}

// Tries the platforms in turn; `tried` collects what failed for the error message.
EGLDisplay openDisplay(std::string& platform, std::string& tried) {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  // Surfaceless: Mesa's platform for rendering without any window system (llvmpipe or a GPU).
  if (hasExtension(client, "EGL_MESA_platform_surfaceless")) {
    EGLDisplay d =
        eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (initialise(d)) {
      platform = "surfaceless";
      return d;
    }
    tried += " surfaceless (" + eglErrorName(eglGetError()) + ");";
  } else {
    tried += " surfaceless (no EGL_MESA_platform_surfaceless);";
  }
  // Device platform: vendor EGL on a headless GPU machine.
  if (hasExtension(client, "EGL_EXT_platform_device")) {
    auto query =
        reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
    EGLDeviceEXT devices[8];
    EGLint n = 0;
    if (query && query(8, devices, &n) == EGL_TRUE) {
      for (EGLint i = 0; i < n; ++i) {
        EGLDisplay d = eglGetPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
        if (initialise(d)) {
          platform = "device " + std::to_string(i);
          return d;
        }
      }
    }
    tried += " device (" + std::to_string(n) + " devices, none initialised);";
  } else {
    tried += " device (no EGL_EXT_platform_device);";
  }
  EGLDisplay d = eglGetDisplay(EGL_DEFAULT_DISPLAY);
  if (initialise(d)) {
    platform = "default display";
    return d;
  }
  tried += " default display (" + eglErrorName(eglGetError()) + ")";
  return EGL_NO_DISPLAY;
}

void checkFramebuffer(const char* what) {
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    std::ostringstream s;
    s << "render: " << what << " framebuffer incomplete (status 0x" << std::hex << status << ")";
    throw RenderError(s.str());
  }
}

}  // namespace

HeadlessContext::HeadlessContext(const HeadlessSettings& settings)
    : egl_(std::make_unique<Egl>()), width_(settings.width), height_(settings.height) {
  if (width_ <= 0 || height_ <= 0)
    throw RenderError("render: framebuffer size " + std::to_string(width_) + "x" +
                      std::to_string(height_) + " is not positive");
  std::string tried;
  egl_->display = openDisplay(egl_->platform, tried);
  if (egl_->display == EGL_NO_DISPLAY)
    throw RenderError("render: no EGL display could be opened; tried:" + tried +
                      ". Install Mesa's EGL (libegl-mesa0, libgl1-mesa-dri) or a vendor EGL.");
  if (eglBindAPI(EGL_OPENGL_ES_API) != EGL_TRUE) {
    throw RenderError("render: EGL on " + egl_->platform + " has no OpenGL ES API");
  }
  // Surface type 0: any config, since the context draws only into its own framebuffer objects
  // (the default asks for window configs, which the surfaceless platform has none of).
  const EGLint config_attribs[] = {EGL_SURFACE_TYPE, 0, EGL_RENDERABLE_TYPE, EGL_OPENGL_ES3_BIT,
                                   EGL_RED_SIZE,     8, EGL_GREEN_SIZE,      8,
                                   EGL_BLUE_SIZE,    8, EGL_ALPHA_SIZE,      8,
                                   EGL_NONE};
  EGLConfig config = nullptr;
  EGLint count = 0;
  if (eglChooseConfig(egl_->display, config_attribs, &config, 1, &count) != EGL_TRUE || count < 1) {
    throw RenderError("render: EGL on " + egl_->platform + " has no RGBA8 GLES 3 config");
  }
  const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 0,
                                    EGL_NONE};
  egl_->context = eglCreateContext(egl_->display, config, EGL_NO_CONTEXT, context_attribs);
  if (egl_->context == EGL_NO_CONTEXT) {
    const EGLint e = eglGetError();
    throw RenderError("render: could not create a GLES 3.0 context on EGL " + egl_->platform +
                      " (" + eglErrorName(e) + ")");
  }
  makeCurrent();

  GLint max_samples = 0;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  samples_ = settings.samples > 1 ? std::min(settings.samples, int(max_samples)) : 0;
  if (samples_ < 2) samples_ = 0;

  // Resolve target (what glReadPixels reads) and, with MSAA, the multisampled draw target.
  glGenFramebuffers(1, &resolve_fbo_);
  glGenRenderbuffers(1, &resolve_colour_);
  glBindRenderbuffer(GL_RENDERBUFFER, resolve_colour_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width_, height_);
  glBindFramebuffer(GL_FRAMEBUFFER, resolve_fbo_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolve_colour_);
  if (samples_ == 0) {
    glGenRenderbuffers(1, &msaa_depth_);
    glBindRenderbuffer(GL_RENDERBUFFER, msaa_depth_);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width_, height_);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, msaa_depth_);
  }
  checkFramebuffer("resolve");
  if (samples_ > 0) {
    glGenFramebuffers(1, &msaa_fbo_);
    glGenRenderbuffers(1, &msaa_colour_);
    glGenRenderbuffers(1, &msaa_depth_);
    glBindRenderbuffer(GL_RENDERBUFFER, msaa_colour_);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples_, GL_RGBA8, width_, height_);
    glBindRenderbuffer(GL_RENDERBUFFER, msaa_depth_);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples_, GL_DEPTH_COMPONENT24, width_,
                                     height_);
    glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo_);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, msaa_colour_);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, msaa_depth_);
    checkFramebuffer("multisampled");
  }
  const GLenum err = glGetError();
  if (err != GL_NO_ERROR)
    throw RenderError("render: GL error " + std::to_string(err) + " creating the framebuffer");

  std::ostringstream d;
  d << reinterpret_cast<const char*>(glGetString(GL_RENDERER)) << ", "
    << reinterpret_cast<const char*>(glGetString(GL_VERSION)) << ", EGL " << egl_->platform << ", "
    << width_ << "x" << height_ << ", MSAA " << samples_;
  description_ = d.str();
}

HeadlessContext::~HeadlessContext() {
  if (!egl_ || egl_->display == EGL_NO_DISPLAY) return;
  makeCurrent();
  glDeleteFramebuffers(1, &msaa_fbo_);
  glDeleteFramebuffers(1, &resolve_fbo_);
  glDeleteRenderbuffers(1, &msaa_colour_);
  glDeleteRenderbuffers(1, &msaa_depth_);
  glDeleteRenderbuffers(1, &resolve_colour_);
  eglMakeCurrent(egl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(egl_->display, egl_->context);
}

void HeadlessContext::makeCurrent() {
  // No surface at all: EGL_KHR_surfaceless_context, which Mesa offers on every platform.
  if (eglMakeCurrent(egl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, egl_->context) != EGL_TRUE)
    throw RenderError("render: eglMakeCurrent without a surface failed on EGL " + egl_->platform +
                      " (" + eglErrorName(eglGetError()) + ")");
}

void HeadlessContext::bindFramebuffer() {
  glBindFramebuffer(GL_FRAMEBUFFER, samples_ > 0 ? msaa_fbo_ : resolve_fbo_);
  glViewport(0, 0, width_, height_);
  resolved_ = false;
}

void HeadlessContext::resolve() {
  if (samples_ > 0 && !resolved_) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, msaa_fbo_);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo_);
    glBlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT,
                      GL_NEAREST);
  }
  resolved_ = true;
}

Image HeadlessContext::readPixels() {
  resolve();
  glBindFramebuffer(GL_READ_FRAMEBUFFER, resolve_fbo_);
  Image img;
  img.width = width_;
  img.height = height_;
  img.rgba.resize(size_t(width_) * height_ * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, img.rgba.data());
  const GLenum err = glGetError();
  if (err != GL_NO_ERROR)
    throw RenderError("render: glReadPixels failed, GL error " + std::to_string(err));
  return img;
}

}  // namespace render
