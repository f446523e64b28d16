#pragma once
// The player's window: GLFW for the window, its GLES 3 context (the window system's own API,
// GLX on X11, else EGL, the API the headless renderer uses) and the keyboard. It implements render::GlContext around the
// window's default framebuffer, so render/ draws into it unchanged and never sees GLFW.
#include <functional>
#include <string>

#include "render/egl_context.h"

struct GLFWwindow;

namespace game::play {

struct WindowSettings {
  int width = 1280;        // framebuffer width asked for [px]
  int height = 720;        // [px]
  std::string title = "esplab play";
  int swap_interval = 1;   // buffer swaps per display refresh (1: draw at the display rate, 0: free)
  // The GLES context through the window system's own API (GLX on X11) first, EGL if that fails.
  // With Mesa's software renderer GLX hands each frame to the X server in shared memory; EGL's
  // X11 path sends it through the socket, which cost as much CPU as drawing it (Xvfb, 1280x720).
  bool native_context_first = true;
};

class GlfwWindow : public render::GlContext {
 public:
  // Opens the window and makes its context current. Throws render::RenderError with GLFW's
  // reason (no display, no EGL/GLES 3) if it cannot.
  explicit GlfwWindow(const WindowSettings& settings);
  // Destroys the window and its context, then terminates GLFW: destroy every GL object first.
  ~GlfwWindow() override;
  GlfwWindow(const GlfwWindow&) = delete;
  GlfwWindow& operator=(const GlfwWindow&) = delete;

  void makeCurrent() override;
  void bindFramebuffer() override;  // the default framebuffer, viewport to its size
  render::Image readPixels() override;  // the back buffer as drawn (call before swapBuffers)
  int width() const override;
  int height() const override;
  std::string description() const override { return description_; }

  // Key events (GLFW key code, down or up; auto-repeat is not an event), during pollEvents.
  void setKeyHandler(std::function<void(int key, bool down)> handler) { key_handler_ = std::move(handler); }
  void pollEvents();
  void swapBuffers();
  bool closeRequested() const;  // the window's close button (or the window manager) asked

 private:
  static void keyCallback(GLFWwindow* w, int key, int scancode, int action, int mods);
  GLFWwindow* window_ = nullptr;
  std::function<void(int, bool)> key_handler_;
  std::string description_;
};

}  // namespace game::play
