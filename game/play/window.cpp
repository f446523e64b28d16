#include "game/play/window.h"

#define GLFW_INCLUDE_ES3
#include <GLFW/glfw3.h>

#include <string>

namespace game::play {

namespace {

std::string& lastGlfwError() {
  static std::string error;
  return error;
}

void onGlfwError(int code, const char* what) {
  lastGlfwError() = std::string(what ? what : "unknown") + " (GLFW error " + std::to_string(code) + ")";
}

}  // namespace

GlfwWindow::GlfwWindow(const WindowSettings& settings) {
  glfwSetErrorCallback(onGlfwError);
  if (!glfwInit())
    throw render::RenderError("play: cannot open a window: " + lastGlfwError() +
                              " (is DISPLAY set? under no display: xvfb-run -a esplab play …)");
  glfwWindowHint(GLFW_CLIENT_API, GLFW_OPENGL_ES_API);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 0);
  glfwWindowHint(GLFW_DEPTH_BITS, 24);
  glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
  const char* api = "EGL";
  if (settings.native_context_first) {
    glfwWindowHint(GLFW_CONTEXT_CREATION_API, GLFW_NATIVE_CONTEXT_API);
    window_ = glfwCreateWindow(settings.width, settings.height, settings.title.c_str(), nullptr, nullptr);
    if (window_) api = "native";
  }
  if (!window_) {
    glfwWindowHint(GLFW_CONTEXT_CREATION_API, GLFW_EGL_CONTEXT_API);
    window_ = glfwCreateWindow(settings.width, settings.height, settings.title.c_str(), nullptr, nullptr);
  }
  if (!window_) {
    const std::string why = lastGlfwError();
    glfwTerminate();
    throw render::RenderError("play: cannot create a " + std::to_string(settings.width) + "x" +
                              std::to_string(settings.height) + " GLES 3 window through EGL: " + why);
  }
  glfwSetWindowUserPointer(window_, this);
  glfwSetKeyCallback(window_, keyCallback);
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(settings.swap_interval);
  const char* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const char* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  description_ = std::string(renderer ? renderer : "?") + ", " + (version ? version : "?") +
                 ", GLFW " + glfwGetVersionString() + " window (" + api + " context)";
}

GlfwWindow::~GlfwWindow() {
  if (window_) glfwDestroyWindow(window_);
  glfwTerminate();
}

void GlfwWindow::makeCurrent() { glfwMakeContextCurrent(window_); }

void GlfwWindow::bindFramebuffer() {
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, width(), height());
}

render::Image GlfwWindow::readPixels() {
  render::Image img;
  img.width = width();
  img.height = height();
  img.rgba.resize(size_t(img.width) * size_t(img.height) * 4);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, img.width, img.height, GL_RGBA, GL_UNSIGNED_BYTE, img.rgba.data());
  return img;
}

int GlfwWindow::width() const {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  return w;
}

int GlfwWindow::height() const {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  return h;
}

void GlfwWindow::pollEvents() { glfwPollEvents(); }
void GlfwWindow::swapBuffers() { glfwSwapBuffers(window_); }
bool GlfwWindow::closeRequested() const { return glfwWindowShouldClose(window_) != 0; }

void GlfwWindow::keyCallback(GLFWwindow* w, int key, int, int action, int) {
  auto* self = static_cast<GlfwWindow*>(glfwGetWindowUserPointer(w));
  if (!self || !self->key_handler_ || action == GLFW_REPEAT) return;
  self->key_handler_(key, action == GLFW_PRESS);
}

}  // namespace game::play
