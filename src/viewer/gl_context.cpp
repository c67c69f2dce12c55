#include "gl_context.h"

#include <mlsurf/error.h>

#include <epoxy/gl.h>
#include <GLFW/glfw3.h>

namespace mlsurf::viewer {

namespace {
std::string last_glfw_error;
void remember_error(int, const char* description) { last_glfw_error = description ? description : "?"; }

void open_display() {
  glfwSetErrorCallback(remember_error);
  if (!glfwInit())
    throw Error("cannot open a display (" + last_glfw_error +
                "); set DISPLAY, or run without a screen under xvfb-run (Debian package xvfb)");
}

}  // namespace

void require_display() {
  open_display();
  glfwTerminate();
}

Gl_context::Gl_context(int width, int height, const std::string& title, bool visible) {
  open_display();
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_VISIBLE, visible ? GLFW_TRUE : GLFW_FALSE);
  glfwWindowHint(GLFW_SAMPLES, visible ? 4 : 0);
  window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (!window_) {
    glfwTerminate();
    throw Error("cannot create an OpenGL 3.3 context (" + last_glfw_error +
                "); install Mesa (libgl1-mesa-dri) or a newer driver");
  }
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(1);
}

Gl_context::~Gl_context() {
  glfwDestroyWindow(window_);
  glfwTerminate();
}

}  // namespace mlsurf::viewer
