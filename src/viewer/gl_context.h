// mlsurf viewer: a GLFW window with an OpenGL 3.3 core context, visible
// (the interactive viewer) or hidden (offscreen pictures).
#pragma once
#include <string>

struct GLFWwindow;

namespace mlsurf::viewer {

/// Throws the Error Gl_context would when there is no display: for callers
/// that check before long work whose result they could not show.
void require_display();

class Gl_context {
 public:
  /// \throws Error when there is no display or no OpenGL 3.3, saying how to
  ///   get one (xvfb-run, Mesa).
  Gl_context(int width, int height, const std::string& title, bool visible);
  ~Gl_context();
  Gl_context(const Gl_context&) = delete;
  Gl_context& operator=(const Gl_context&) = delete;

  GLFWwindow* window() const { return window_; }

 private:
  GLFWwindow* window_ = nullptr;
};

}  // namespace mlsurf::viewer
