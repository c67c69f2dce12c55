// mlsurf viewer: OpenGL 3.3 core drawing of one pane: points, segments and a
// shaded mesh. Needs a current context (GLFW window, visible or not).
#pragma once
#include "camera.h"
#include "scene.h"

#include <memory>

namespace mlsurf::viewer {

struct Draw_settings {
  float point_size = 3;
  bool wireframe = false;
};

/// \brief GPU buffers and shaders for one pane. upload() replaces the
/// content; draw() renders it into the current viewport.
class Pane_renderer {
 public:
  Pane_renderer();
  ~Pane_renderer();
  Pane_renderer(const Pane_renderer&) = delete;
  Pane_renderer& operator=(const Pane_renderer&) = delete;

  void upload(const Pane_content& content);
  void draw(const Orbit_camera& camera, int width, int height, const Draw_settings& settings) const;

 private:
  struct Gpu;
  std::unique_ptr<Gpu> gpu_;
};

/// Clears the framebuffer to the background colour.
void clear_frame(int width, int height);

}  // namespace mlsurf::viewer
